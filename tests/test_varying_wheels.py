"""A varying line speed under a model with several wheels (issue 14 §1): ``profile`` and ``assess``.

Reference: the numpy assembly of ``tests/reference_vehicle.py`` integrated by ``solve_ivp``
(DOP853, rtol 1e-10) on scipy's not-a-knot spline of the grid values, each wheel at ``x(t) +
a_i``, with the reference point's speed changing where the route changes it (one solve per run of
one speed: ``eta'`` jumps there).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate
import scipy.interpolate

import wrdyn
from derive.vehicle import vertical_vehicle
from tests import reference_vehicle as ref
from wrdyn.cli import main
from wrdyn.scenarios.measured import sampled_response
from wrdyn.timedomain.grid import quantised_speeds

DESCRIPTION = vertical_vehicle()
STEP = 0.1  # m: the default wheel positions (+-10, +-7.5 m) are whole grid steps (0.2 m: 37.5)
OUTPUTS = ["dq_1", "dq_4", "a_car_front"]


def _values(seed: int) -> dict[str, float]:
    """Random parameters, the wheel positions (l_b, l_c) kept on the grid."""
    rng = np.random.default_rng(seed)
    out = {p.name: p.default * math.exp(rng.uniform(-0.3, 0.3)) for p in DESCRIPTION.parameters}
    return out | {p.name: p.default for p in DESCRIPTION.parameters if p.name in ("l_b", "l_c")}


def _profile(seed: int, length: float, step: float = STEP) -> tuple[np.ndarray, np.ndarray]:
    """A smooth random profile [m], level (0) over its first and last 10 m."""
    rng = np.random.default_rng(seed)
    x = np.arange(0.0, length + step / 2, step)
    v = sum(
        rng.uniform(0.2, 1.0) * 1e-3 * np.sin(2 * np.pi * x / w + rng.uniform(0, 2 * np.pi))
        for w in rng.uniform(1.5, 25.0, 12)
    )
    inner = np.clip((x - 5.0) / 8.0, 0.0, 1.0) * np.clip((length - 5.0 - x) / 8.0, 0.0, 1.0)
    return x, v * np.sin(np.pi / 2 * inner) ** 4


def _reference(asm, values_at, slope_at, runs, positions_out):
    """Outputs at the reference positions ``positions_out`` [m] (right limits), from rest at
    ``runs[0][0]``; ``runs``: ``(from [m], to [m], speed [m/s])`` in order, the speed constant on each."""
    n = asm.n
    minv = np.linalg.inv(asm.M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ asm.K, -minv @ asm.C]])
    bk, bc = minv @ asm.B_k, minv @ asm.B_c
    max_step = 2 * np.pi / np.max(np.abs(np.linalg.eigvals(A))) / 10
    rows = [ref._rows(asm, name) for name in OUTPUTS]
    positions_out, inverse = np.unique(positions_out, return_inverse=True)
    out = np.full((positions_out.size, len(OUTPUTS)), np.nan)
    state = np.zeros(2 * n)
    for p0, p1, V in runs:

        def inputs(t, p0=p0, V=V):
            x = p0 + V * t + asm.positions
            return values_at(x), V * slope_at(x)

        def rhs(t, s, inputs=inputs):
            u, du = inputs(t)
            d = A @ s
            d[n:] += bk @ u + bc @ du
            return d

        here = np.flatnonzero((positions_out >= p0) & (positions_out < p1))
        t_eval = np.append((positions_out[here] - p0) / V, (p1 - p0) / V)
        sol = scipy.integrate.solve_ivp(
            rhs,
            (0.0, t_eval[-1]),
            state,
            method="DOP853",
            rtol=1e-10,
            atol=1e-14,
            max_step=max_step,
            t_eval=t_eval,
        )
        assert sol.success, sol.message
        for j, k in enumerate(here):
            s, (u, du) = sol.y[:, j], inputs(t_eval[j])
            acc = (A @ s)[n:] + bk @ u + bc @ du
            for i, (q, v, a, ur, dur, _) in enumerate(rows):
                out[k, i] = q @ s[:n] + v @ s[n:] + a @ acc + ur @ u + dur @ du
        state = sol.y[:, -1]
    return out[inverse]


@pytest.mark.parametrize("step", [STEP, 2 * STEP])
def test_every_wheel_at_its_position_at_a_speed_that_varies(step):
    """History and located extremes against solve_ivp: 160, then 100, then 140 km/h. On the 0.2 m
    grid the wheels at +-7.5 m are half a grid step off it: their knots fall inside the reference
    point's grid steps (the substeps raised to an even number)."""
    values = _values(3)
    model = wrdyn.Model("vertical_vehicle", **values)
    x, v = _profile(3, 40.0, step)
    kmh = np.where(x < 15.0 - 1e-9, 160.0, np.where(x < 25.0 - 1e-9, 100.0, 140.0))
    resp, _, start = sampled_response(model, 0.0, step, v, kmh / 3.6, lead_in="level", tail_s=0.1)
    hist = resp.history
    steps = quantised_speeds(kmh[:-1] / 3.6)  # the route's rule: each grid step at its first point's
    assert start == -10.0  # counted from where the front wheel reaches the profile, all at rest
    mid = steps[round(20.0 / step)]
    runs = [(start, 15.0, steps[0]), (15.0, 25.0, mid), (25.0, hist.distance[-1] + 1e-9, steps[-1])]
    pick = np.linspace(0, hist.distance.size - 1, 240).astype(int)
    where = np.concatenate((hist.distance[pick], [resp.position_of_max, resp.position_of_min]))
    spline = scipy.interpolate.CubicSpline(x, v, bc_type="not-a-knot")
    expected = _reference(ref.assemble(DESCRIPTION, values), spline, spline.derivative(), runs, where)
    for i, name in enumerate(OUTPUTS):
        scale = np.max(np.abs(expected[:-2, i]))
        assert np.max(np.abs(hist.outputs[name][pick] - expected[:-2, i])) <= 1e-7 * scale, name
    scale = max(resp.max_force, -resp.min_force)
    assert expected[-2:, 0] == pytest.approx([resp.max_force, resp.min_force], abs=1e-7 * scale)
    # the speed is followed: the history's times are those of the reference point's runs
    t_end = sum((b - a) / V for a, b, V in runs[:2])
    k = np.searchsorted(hist.distance, 25.0)
    assert hist.t[k] - hist.t[0] == pytest.approx(t_end, rel=1e-12)


@pytest.mark.parametrize("reconstruction", ["cubic", "linear"])
def test_a_constant_speed_through_the_varying_route_is_the_one_speed_route(reconstruction):
    """Wheels half a grid step off (0.2 m grid): the cut polynomials and both limits at the wheels'
    knots (a linear reconstruction's slope jumps there) against the one-speed several-wheel route,
    which shifts each wheel's own run by a fraction of a step instead."""
    from wrdyn.timedomain.grid import grid_steps, lowpass
    from wrdyn.timedomain.hold_wheels import wheel_extent, wheel_systems, wheels_grid_response
    from wrdyn.timedomain.varying_wheels import varying_wheels_response, wheel_substeps

    positions, systems = wheel_systems(wrdyn.Model("vertical_vehicle"))
    step, V = 0.2, 100 / 3.6
    x, v = _profile(5, 120.0, step)
    v = np.concatenate((np.zeros(150), v))  # 30 m level: every wheel of both routes starts at rest
    m = wheel_substeps(positions, step, grid_steps(systems[0], V, step)[0])
    assert m % 2 == 0 and np.any(np.abs(positions / step - np.round(positions / step)) > 0.4)
    rear, front = wheel_extent(positions, step)
    args = (systems, positions, v, 0, v.size, rear, v.size - 1 - front)
    kw = dict(step_m=step, substeps=m, reconstruction=reconstruction)
    one = wheels_grid_response(*args, speed_m_s=V, sos=lowpass(step / (m * V)), **kw)
    var = varying_wheels_response(*args, step_speeds_m_s=np.full(v.size - 1 - front - rear, V), **kw)
    scale = np.max(np.abs(one[2]))
    assert np.max(np.abs(var[2] - one[2])) <= 1e-11 * scale
    assert np.max(np.abs(var[0].y_left[var[1]] - one[0].y_left[one[1]])) <= 1e-11 * scale
    assert np.max(np.abs(var[3] - one[3])) <= 1e-11 * scale
    n = one[2].size
    for sign in (1.0, -1.0):
        assert var[0].extreme(var[1], sign, 0, n - 1)[0] == pytest.approx(
            one[0].extreme(one[1], sign, 0, n - 1)[0], rel=1e-11
        )


def _speeds(n: int) -> np.ndarray:
    return (70.0 + 20.0 * np.arange(n) / (n - 1)) / 3.6  # a ramp, 70 -> 90 km/h


def test_assess_in_chunks_is_the_profile_run_of_the_section():
    """assess whole and in chunks (joined at seams) = profile with the section lead-in, varying speed."""
    from wrdyn.assess.chunks import Section, assess_section, lead_in_points
    from wrdyn.assess.plan import speed_profile_plan
    from wrdyn.assess.vehicles import Vehicle

    rng = np.random.default_rng(1)
    x = np.arange(0.0, 560.0 + 0.125, 0.25)
    v = 1e-3 * sum(
        rng.uniform(0.2, 1) * np.sin(2 * np.pi * x / w + rng.uniform(0, 6.3)) for w in rng.uniform(3, 60, 12)
    )
    vehicle = Vehicle("coach", "vertical_vehicle", (("c_s", 2e5), ("c_p", 1e5)))
    sp = _speeds(x.size)
    plan = speed_profile_plan(vehicle, sp[:-1], 0.25)
    section = Section("s", "test", 0.0, 0.25, v, speed_m_s=sp)
    whole, chunked = (assess_section(section, [plan], n)[0] for n in (10**6, 400))
    resp, lead_m, start = sampled_response(
        vehicle.to_model(), 0.0, 0.25, v, sp, lead_in="section", tail_s=0.0
    )
    assert lead_in_points([plan]) * 0.25 == lead_m == start == 10.0 + plan.warmup_m
    assert whole.samples == chunked.samples == resp.history.dq.size
    for st in (whole, chunked):
        for key, want in (("max_force_N", resp.max_force), ("min_force_N", resp.min_force)):
            assert getattr(st, key) == pytest.approx(want, rel=1e-9), key
        assert st.rms_force_N == pytest.approx(resp.rms_force, rel=1e-9)
        assert st.position_of_max_m == pytest.approx(resp.position_of_max, abs=1e-6)
        assert st.position_of_min_m == pytest.approx(resp.position_of_min, abs=1e-6)
    for key in ("q9985_force_N", "q0015_force_N"):
        assert getattr(chunked, key) == pytest.approx(getattr(whole, key), rel=1e-9)


def _recording(path: Path, length_m: float) -> Path:
    rng = np.random.default_rng(4)
    x = np.arange(0.0, length_m + 0.125, 0.25)
    v = sum(
        rng.uniform(0.2, 1.0) * np.sin(2 * np.pi * x / w + rng.uniform(0, 6.3))
        for w in rng.uniform(3, 60, 20)
    )
    kmh = 3.6 * _speeds(x.size)
    np.savetxt(
        path,
        np.column_stack([x, v, kmh]),
        delimiter=",",
        header="position_m,irregularity_mm,speed_kmh",
        comments="",
    )
    return path


def test_cli_profile_and_assess_follow_the_speed_column_with_several_wheels(tmp_path, capsys):
    rec = _recording(tmp_path / "line.csv", 480.0)
    argv = ["profile", str(rec), "--model", "vertical_vehicle", "--tail-s", "0", "--json"]
    assert main(argv) == 0
    prof = json.loads(capsys.readouterr().out)["cases"][0]
    assert prof["speed_min_kmh"] == pytest.approx(70.0, abs=0.05)
    assert prof["speed_max_kmh"] == pytest.approx(90.0, abs=0.05)
    assert prof["varying_speed"].startswith("each grid step")
    assert prof["max_force_N"] == prof["max_dq_1_N"] and prof["max_dq_4_N"] > 0
    vehicles = tmp_path / "vehicles.toml"
    vehicles.write_text('[[vehicles]]\nname = "coach"\nmodel = "vertical_vehicle"\n')
    assert (
        main(["assess", str(rec), "--vehicles", str(vehicles), "--json", "--quiet", "--chunk-m", "100"]) == 0
    )
    (row,) = json.loads(capsys.readouterr().out)["cases"]
    for key in ("max_force_N", "min_force_N", "speed_min_kmh", "speed_max_kmh"):
        assert row[key] == pytest.approx(prof[key], rel=1e-9), key
    assert row["position_of_max_m"] == pytest.approx(prof["position_of_max_m"], abs=1e-6)
    # a wheel that no computation step fits is refused in one line (exit 2)
    assert main([*argv, "--l-b", "1.2345"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "whole number of computation steps" in err and "--speed-kmh" in err
