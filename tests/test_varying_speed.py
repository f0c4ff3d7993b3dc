"""A line speed that varies along a section (issue 14 §1): followed grid step by grid step."""

import json

import numpy as np
import pytest
import scipy.integrate
import scipy.interpolate
import scipy.signal

from wrdyn.assess import PAPER_VEHICLE, Section, Vehicle, assess_section, run_plan
from wrdyn.assess.chunks import force_history
from wrdyn.assess.plan import speed_profile_plan
from wrdyn.cli import main
from wrdyn.cli.assess import SPEED_RULE
from wrdyn.excitations.reconstruct import segment_polynomials
from wrdyn.timedomain.grid import SPEED_RESOLUTION_KMH, lowpass, quantised_speeds, varying_grid_response
from wrdyn.timedomain.runs import _lowpass_run, _prototype, runs_grid_response
from wrdyn.timedomain.varying import linear_recursion

STEP = 0.25


def _values(n: int, seed: int = 5) -> np.ndarray:
    x = STEP * np.arange(n)
    rng = np.random.default_rng(seed)
    return 1e-3 * (np.sin(2 * np.pi * x / 7.0) + 0.5 * np.sin(2 * np.pi * x / 1.9)) + 2e-4 * rng.normal(
        size=n
    )


def test_the_low_pass_is_the_digital_butterworth_and_carries_its_state():
    dt = 1e-3
    u = np.random.default_rng(1).normal(size=3000)
    sos = lowpass(dt)
    want = scipy.signal.sosfilt(sos, u, zi=scipy.signal.sosfilt_zi(sos) * u[0])[0]
    An, Bn, _ = _prototype()
    x0 = np.linalg.solve(An, -Bn * u[0])
    whole, _ = _lowpass_run(u, dt, x0)
    first, x1 = _lowpass_run(u[:1201], dt, x0)  # two runs, the state carried across sample 1200
    second, _ = _lowpass_run(u[1200:], dt, x1)
    scale = np.max(np.abs(want))
    assert np.max(np.abs(whole - want)) <= 1e-12 * scale
    assert np.max(np.abs(np.concatenate((first[:-1], second)) - want)) <= 1e-12 * scale


def test_a_constant_speed_through_the_varying_route_is_the_one_speed_route():
    sec = Section("s", "test", 0.0, STEP, _values(1601))
    V = quantised_speeds(np.array([100 / 3.6]))[0]
    (one,) = assess_section(sec, [run_plan(PAPER_VEHICLE, V, STEP)], 10**9)
    (var,) = assess_section(sec, [speed_profile_plan(PAPER_VEHICLE, np.full(1600, V), STEP)], 10**9)
    for key in ("max_force_N", "min_force_N", "position_of_max_m", "position_of_min_m", "rms_force_N"):
        assert getattr(var, key) == getattr(one, key)  # the same run, bit for bit
    for key in ("q9985_force_N", "q0015_force_N"):  # the low-pass by its analog state: rounding
        assert getattr(var, key) == pytest.approx(getattr(one, key), rel=1e-12)
    assert var.samples == one.samples


def test_two_speeds_follow_the_time_varying_mapping():
    """Against solve_ivp (DOP853, rtol 1e-12) of x(t) with the speed halved at 15 m, on scipy's spline."""
    n = 121  # 30 m
    v = _values(n, seed=2)
    speeds = np.where(np.arange(n - 1) < 60, 100 / 3.6, 50 / 3.6)
    plan = speed_profile_plan(PAPER_VEHICLE, speeds, STEP)
    x, dq, _ = force_history(Section("two", "test", 0.0, STEP, v), plan)
    ss = PAPER_VEHICLE.state_space()
    i = ss.output_index("dq")
    V = plan.step_speeds_m_s
    t_grid = np.concatenate(([0.0], np.cumsum(STEP / V)))  # time at each grid point
    spline = scipy.interpolate.CubicSpline(STEP * np.arange(n), v)  # not-a-knot, as ours
    slope = spline.derivative()

    def pos(t):  # x(t): piecewise linear in t, speed V[k] on grid step k
        k = np.clip(np.searchsorted(t_grid, t, side="right") - 1, 0, n - 2)
        return STEP * k + V[k] * (t - t_grid[k]), k

    x0 = np.linalg.solve(ss.A, -ss.B * v[0])
    per = plan.substeps
    ref = np.empty((n - 1) * per + 1)
    for k in range(n - 1):  # one solve per grid step: the speed (and eta') jumps only at grid points
        te = t_grid[k] + (STEP / (per * V[k])) * np.arange(per)
        sol = scipy.integrate.solve_ivp(
            lambda t, s: ss.A @ s + ss.B * spline(pos(t)[0]),
            (t_grid[k], t_grid[k + 1]),
            x0,
            method="DOP853",
            rtol=1e-12,
            atol=1e-16,
            t_eval=np.append(te, t_grid[k + 1]),
        )
        xe = pos(te)[0]
        ref[k * per : (k + 1) * per] = (
            ss.C[i] @ sol.y[:, :-1] + ss.D[i] * spline(xe) + ss.E[i] * V[k] * slope(xe)
        )
        x0 = sol.y[:, -1]
    xe = STEP * (n - 1)
    ref[-1] = ss.C[i] @ x0 + ss.D[i] * spline(xe) + ss.E[i] * V[-1] * slope(xe)  # left limit at the end
    assert np.allclose(x, STEP / per * np.arange(ref.size))  # samples uniform in chainage
    assert np.max(np.abs(dq - ref)) <= 1e-8 * np.max(np.abs(ref))


def test_chunks_of_a_varying_speed_join_as_the_whole_section():
    n = 2001
    speeds = 80 / 3.6 + (20 / 3.6) * np.arange(n - 1) / (n - 2)  # a ramp, 80 -> 100 km/h over 500 m
    plan = speed_profile_plan(PAPER_VEHICLE, speeds, STEP)
    sec = Section("ramp", "test", 0.0, STEP, _values(n))
    (whole,) = assess_section(sec, [plan], 10**9)
    (chunked,) = assess_section(sec, [plan], 500)
    for key in ("max_force_N", "min_force_N", "rms_force_N", "q9985_force_N", "q0015_force_N"):
        assert getattr(chunked, key) == pytest.approx(getattr(whole, key), rel=1e-9)
    assert chunked.samples == whole.samples


def test_the_speed_resolution_moves_the_forces_little():
    """The measured effect of rounding the speeds to SPEED_RESOLUTION_KMH (docs/assess.md): a ramp
    80 -> 90 km/h over 100 m, against 10x finer rounding (every grid step its own speed)."""
    n = 401
    speeds = 80 / 3.6 + (10 / 3.6) * np.arange(n - 1) / (n - 2)
    sec = Section("ramp", "test", 0.0, STEP, _values(n))
    coarse = speed_profile_plan(PAPER_VEHICLE, speeds, STEP)
    fine = speed_profile_plan(PAPER_VEHICLE, speeds, STEP, resolution_kmh=SPEED_RESOLUTION_KMH / 10)
    assert len(np.unique(coarse.step_speeds_m_s)) == 101
    assert len(np.unique(fine.step_speeds_m_s)) == n - 1
    (a,), (b,) = assess_section(sec, [coarse], 10**9), assess_section(sec, [fine], 10**9)
    for key in ("max_force_N", "min_force_N", "rms_force_N", "q9985_force_N", "q0015_force_N"):
        assert abs(getattr(a, key) / getattr(b, key) - 1.0) < 5e-4, key


def _speed_file(tmp_path, speed_column) -> str:
    x = STEP * np.arange(1601)
    mm = 1e3 * _values(x.size)
    lines = ["position_m,irregularity_mm,speed_kmh"]
    lines += [
        f"{a!r},{b!r},{c!r}"
        for a, b, c in zip(x.tolist(), mm.tolist(), speed_column(x).tolist(), strict=True)
    ]
    path = tmp_path / "speed.csv"
    path.write_text("\n".join(lines) + "\n")
    return str(path)


def test_cli_follows_a_varying_speed_column_and_says_the_range(tmp_path, capsys):
    path = _speed_file(tmp_path, lambda x: np.where(x < 200.0, 120.0, 60.0))
    out = tmp_path / "rows.csv"
    assert main(["assess", path, "--quiet", "--out", str(out)]) == 0
    capsys.readouterr()
    assert main(["assess", path, "--quiet", "--json"]) == 0
    (case,) = json.loads(capsys.readouterr().out)["cases"]
    assert (case["speed_min_kmh"], case["speed_max_kmh"]) == (pytest.approx(60.0), pytest.approx(120.0))
    assert case["speed_kmh"] == pytest.approx(400.0 / (200 / 120 + 200 / 60))  # length / running time
    text = out.read_text()
    assert f"rounded to {SPEED_RESOLUTION_KMH:g} km/h" in text  # the metadata line varying_speed
    assert "{resolution} km/h" in SPEED_RULE
    # --speed-kmh overrides the column, and says so
    assert main(["assess", path, "--speed-kmh", "90", "--json"]) == 0
    cap = capsys.readouterr()
    (case,) = json.loads(cap.out)["cases"]
    assert case["speed_min_kmh"] == case["speed_max_kmh"] == 90.0
    assert "its speed column (60 to 120 km/h) is overridden by --speed-kmh" in cap.err


def test_cli_constant_speed_column_is_the_given_speed(tmp_path, capsys):
    path = _speed_file(tmp_path, lambda x: np.full(x.size, 90.0))
    assert main(["assess", path, "--quiet", "--json"]) == 0
    column = json.loads(capsys.readouterr().out)["cases"]
    assert main(["assess", path, "--quiet", "--json", "--speed-kmh", "90"]) == 0
    given = json.loads(capsys.readouterr().out)["cases"]
    assert column == given


def test_plot_section_of_a_varying_speed(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    path = _speed_file(tmp_path, lambda x: 80.0 + 0.02 * x)
    png = tmp_path / "s.png"
    assert main(["assess", path, "--quiet", "--plot-section", str(png)]) == 0
    assert png.stat().st_size > 0


def test_cli_speed_resolution(tmp_path, capsys):
    path = _speed_file(tmp_path, lambda x: 80.26 + 0.01 * x)
    assert main(["assess", path, "--quiet", "--json", "--speed-resolution-kmh", "1"]) == 0
    (case,) = json.loads(capsys.readouterr().out)["cases"]
    assert (case["speed_min_kmh"], case["speed_max_kmh"]) == (pytest.approx(80.0), pytest.approx(84.0))
    assert main(["assess", path, "--quiet", "--speed-resolution-kmh", "0"]) == 2
    assert "--speed-resolution-kmh" in capsys.readouterr().err


def test_several_wheels_off_the_grid_and_a_varying_speed_are_refused(tmp_path, capsys):
    # A varying speed with several wheels is followed (tests/test_varying_wheels.py) where every
    # wheel is a whole number of computation steps from the reference point (the substeps raised
    # up to 8x for it); l_b = 1.2345 m puts a wheel at 39.938 grid steps of 0.25 m: no fit.
    from wrdyn.assess import Vehicle

    car = Vehicle("car", model="vertical_vehicle", values=(("l_b", 1.2345),))
    with pytest.raises(
        ValueError, match="vehicle car: a speed that varies along the section needs every wheel"
    ):
        speed_profile_plan(car, np.full(10, 30.0), STEP)
    vehicles = tmp_path / "car.toml"
    vehicles.write_text('[[vehicles]]\nname = "car"\nmodel = "vertical_vehicle"\nl_b_m = 1.2345\n')
    path = _speed_file(tmp_path, lambda x: np.where(x < 200.0, 120.0, 60.0))
    assert main(["assess", path, "--quiet", "--vehicles", str(vehicles)]) == 1  # the file rejected, one line
    err = capsys.readouterr().err
    assert "whole number of computation steps" in err and "give --speed-kmh" in err and "Traceback" not in err


def test_linear_recursion_is_the_sequential_loop():
    rng = np.random.default_rng(4)
    K = 5000
    a = np.exp((-0.05 + 0.7j) * rng.uniform(0.2, 1.0, K))
    u = rng.normal(size=K) + 1j * rng.normal(size=K)
    want = np.empty(K + 1, dtype=complex)
    want[0] = s = 0.3 - 0.2j
    for k in range(K):
        s = a[k] * s + u[k]
        want[k + 1] = s
    got = linear_recursion(a, u, want[0])
    assert np.array_equal(got, want)  # one compiled pass in sample order: the same operations


@pytest.mark.parametrize(
    ("model", "reconstruction"),
    [("wheel_track", "cubic"), ("wheel_track", "linear"), ("primary_suspension", "cubic")],
)
def test_the_time_varying_recursion_is_the_run_by_run_route(model, reconstruction):
    """The one recursion over all grid steps (varying.py) against the runs of one speed each, every
    run by the one-speed solver (runs.py): 200 m, a new speed every 1.25 m (160 runs)."""
    n = 801
    v = _values(n, seed=7)
    x = STEP * np.arange(n - 1)
    veh = Vehicle(model, model=model)
    plan = speed_profile_plan(veh, (120 + 40 * np.sin(2 * np.pi * x / 150.0)) / 3.6, STEP)
    speeds = plan.step_speeds_m_s
    ss = veh.wheel_systems()[1][0]
    kw = dict(step_m=STEP, step_speeds_m_s=speeds, substeps=plan.substeps, reconstruction=reconstruction)
    fast, i, dq, filt = varying_grid_response(ss, v, 0, n, 0, n - 1, **kw)
    coef = segment_polynomials(v, STEP, reconstruction)
    runs, _, dq_runs, filt_runs = runs_grid_response(ss, coef, **kw)
    assert len(runs.runs) > 100 and type(fast) is not type(runs)
    scale = np.max(np.abs(dq_runs))
    assert np.max(np.abs(dq - dq_runs)) <= 1e-12 * scale
    assert np.max(np.abs(filt - filt_runs)) <= 1e-12 * np.max(np.abs(filt_runs))
    for sign in (1.0, -1.0):
        value, step, tau = fast.extreme(i, sign, 0, dq.size - 1)
        want, want_step, want_tau = runs.extreme(i, sign, 0, dq.size - 1)
        assert value == pytest.approx(want, rel=1e-12)
        # the position: a flat extreme's offset is ill-conditioned (sqrt of the rounding)
        assert step + tau / fast.dt_steps[step] == pytest.approx(
            want_step + want_tau / fast.dt_steps[want_step], abs=1e-5
        )
