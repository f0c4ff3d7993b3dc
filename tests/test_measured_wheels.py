"""Measured profiles under a model with several wheels (issue 13 §5, issue 14 §2): ``profile``, ``assess``.

The reference is ``tests/reference_vehicle.py``: a numpy assembly of the description (no derive
code but its data classes) integrated by ``solve_ivp`` (DOP853, rtol 1e-10) with each wheel reading
the SAME reconstructed profile -- scipy's not-a-knot ``CubicSpline`` of the grid values,
independent of wrdyn's spline coefficients -- at its own position ``x + a_i``. The profile is
level (0) for its first and last 10 m, so the reference starts from rest with every wheel on level
track, as the route's level lead-in does.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.interpolate

import wrdyn
from derive.vehicle import vertical_vehicle
from tests import reference_vehicle as ref
from wrdyn.cli import main
from wrdyn.models import registry
from wrdyn.scenarios.measured import sampled_response
from wrdyn.timedomain.hold_wheels import wheel_extent, wheel_systems, wheels_grid_response

ROOT = Path(__file__).resolve().parent.parent
DESCRIPTION = vertical_vehicle()
STEP = 0.1  # m
OUTPUTS = ["dq_1", "dq_3", "a_car_front"]


def _grid_profile(seed: int = 5, length: float = 40.0) -> tuple[np.ndarray, np.ndarray]:
    """A smooth random profile [m] on a 0.1 m grid, level (0) over its first and last 10 m."""
    rng = np.random.default_rng(seed)
    x = np.arange(0.0, length + STEP / 2, STEP)
    wavelengths = rng.uniform(1.5, 25.0, 12)
    v = sum(
        rng.uniform(0.2, 1.0) * 1e-3 * np.sin(2 * np.pi * x / w + rng.uniform(0, 2 * np.pi))
        for w in wavelengths
    )
    inner = np.clip((x - 5.0) / 8.0, 0.0, 1.0) * np.clip((length - 5.0 - x) / 8.0, 0.0, 1.0)
    return x, v * np.sin(np.pi / 2 * inner) ** 4


def _spline(x, v):
    """Scipy's spline and its slope. The values are 0 over the first and last 5 m, so the spline's
    extrapolation beyond them is 0 to (2 - sqrt 3)^50 ~ 1e-29 of the profile: the level track."""
    spline = scipy.interpolate.CubicSpline(x, v, bc_type="not-a-knot")
    return spline, spline.derivative()


def _values(seed):
    rng = np.random.default_rng(seed)
    return {p.name: p.default * math.exp(rng.uniform(-0.3, 0.3)) for p in DESCRIPTION.parameters}


def test_every_output_is_the_model_response_with_each_wheel_at_its_position():
    """History, located extremes and ``output_at`` against ONE solve_ivp run on the same spline.

    Random parameters put the wheels at positions that are no multiple of the computation step,
    so every wheel's samples are offset from the vehicle's (the tau_i > 0 branch). The reference
    starts from rest where the route's level lead-in ends (the front wheel still on level track),
    in the same state (0), so both are the same trajectory from that point on.
    """
    values, V = _values(11), 160.0 / 3.6
    model = wrdyn.Model("vertical_vehicle", **values)
    positions, systems = wheel_systems(model)
    assert np.any(np.abs(positions / STEP - np.round(positions / STEP)) > 1e-3)
    x, v = _grid_profile(11)
    resp, _, start = sampled_response(model, 0.0, STEP, v, V, lead_in="level", tail_s=0.1)
    hist = resp.history
    x_ref0 = start  # counted from before the front wheel reaches the profile
    assert start + positions.max() <= 0.0
    keep = np.flatnonzero(hist.distance >= x_ref0)
    pick = keep[np.linspace(0, keep.size - 1, 200).astype(int)]
    # output_at of the summed response at random offsets, from a run started at x_ref0 (at rest)
    rear, front = wheel_extent(positions, STEP)
    pad = math.ceil(-x_ref0 / STEP) + rear + 2
    vv = np.concatenate((np.zeros(pad), v, np.zeros(pad)))
    j0 = pad + round(x_ref0 / STEP)
    direct, i_dq, dq, _ = wheels_grid_response(
        systems,
        positions,
        vv,
        0,
        vv.size,
        j0,
        vv.size - 1 - front,
        step_m=STEP,
        speed_m_s=V,
        substeps=3,
        reconstruction="cubic",
    )
    rng = np.random.default_rng(0)
    k = rng.integers(1, dq.size - 1, 100)
    tau = rng.uniform(0.0, direct.dt, k.size)
    at_random = direct.output_at(k, tau, i_dq)
    random_x = (j0 - pad) * STEP + (k + tau / direct.dt) * STEP / 3
    peaks = np.array([resp.position_of_max, resp.position_of_min])
    fine = np.concatenate([p + np.linspace(-0.05, 0.05, 21) for p in peaks])
    where = np.concatenate((hist.distance[pick], peaks, fine, random_x))
    unique, inverse = np.unique(where, return_inverse=True)
    profile, dprofile = _spline(x, v)
    asm = ref.assemble(DESCRIPTION, values)
    expected = ref.simulate(asm, OUTPUTS, profile, dprofile, V, (unique - x_ref0) / V, x0_m=x_ref0)[inverse]
    n1, n2, n3 = pick.size, pick.size + 2, pick.size + 2 + fine.size
    for i, name in enumerate(OUTPUTS):  # the history at the samples
        scale = np.max(np.abs(expected[:n1, i]))
        assert np.max(np.abs(hist.outputs[name][pick] - expected[:n1, i])) <= 1e-7 * scale, name
    scale = max(resp.max_force, -resp.min_force)
    assert expected[n1:n2, 0] == pytest.approx([resp.max_force, resp.min_force], abs=1e-7 * scale)
    near = expected[n2:n3, 0]  # nothing on a 5 mm grid about the peaks beyond them
    assert np.max(near) <= resp.max_force + 1e-7 * scale and np.min(near) >= resp.min_force - 1e-7 * scale
    assert np.max(np.abs(at_random - expected[n3:, 0])) <= 1e-7 * np.max(np.abs(dq))
    assert direct.output_at(k, np.zeros(k.size), i_dq) == pytest.approx(dq[k], abs=1e-9 * np.max(np.abs(dq)))


def test_linear_reconstruction_with_every_wheel_off_the_grid():
    """``--reconstruction linear``: the force jumps where each wheel crosses a grid point (its
    slope does); with the wheels off the computation grid these jumps fall between the vehicle's
    samples. History and extremes against solve_ivp on ``np.interp`` of the same values."""
    values, V = _values(11), 160.0 / 3.6
    model = wrdyn.Model("vertical_vehicle", **values)
    x, v = _grid_profile(11, length=14.0)
    resp, _, start = sampled_response(
        model, 0.0, STEP, v, V, lead_in="level", tail_s=0.1, reconstruction="linear"
    )
    slopes = np.diff(v) / STEP

    def profile(p):
        return np.interp(p, x, v, left=0.0, right=0.0)

    def dprofile(p):
        i = np.clip(np.searchsorted(x, p, side="right") - 1, 0, slopes.size - 1)
        return np.where((p >= x[0]) & (p < x[-1]), slopes[i], 0.0)

    hist = resp.history
    pick = np.linspace(0, hist.distance.size - 1, 120).astype(int)
    where = np.concatenate((hist.distance[pick], [resp.position_of_max, resp.position_of_min]))
    unique, inverse = np.unique(where, return_inverse=True)
    asm = ref.assemble(DESCRIPTION, values)
    expected = ref.simulate(asm, ["dq_1"], profile, dprofile, V, (unique - start) / V, x0_m=start)[inverse, 0]
    scale = max(resp.max_force, -resp.min_force)
    assert np.max(np.abs(hist.dq[pick] - expected[:-2])) <= 1e-7 * scale
    assert expected[-2:] == pytest.approx([resp.max_force, resp.min_force], abs=1e-7 * scale)


def test_one_wheel_models_keep_their_route():
    """A one-input model has one system at 0 and its extents are (0, 0): the single-input route."""
    positions, systems = wheel_systems(wrdyn.Model("wheel_track"))
    assert positions.tolist() == [0.0] and len(systems) == 1
    assert wheel_extent(positions, 0.25) == (0, 0)
    assert wheel_extent(np.array([10.0, 7.5, -7.5, -10.0]), 0.25) == (40, 40)
    assert wheel_extent(np.array([1.0 + 1e-12, -0.3]), 0.25) == (2, 4)


def _recording(path: Path, length_m: float, seed: int = 1) -> Path:
    rng = np.random.default_rng(seed)
    x = np.arange(0.0, length_m + 0.125, 0.25)
    v = sum(
        rng.uniform(0.2, 1.0) * np.sin(2 * np.pi * x / w + rng.uniform(0, 6.3))
        for w in rng.uniform(3, 60, 20)
    )
    np.savetxt(path, np.column_stack([x, v]), delimiter=",", header="position_m,irregularity_mm", comments="")
    return path


def test_assess_in_chunks_is_the_profile_run_of_the_section():
    """assess (whole section, and chunks joined at seams) = profile with the section lead-in.

    The counted stretch is the reference point's: from the rear-most wheel's overhang plus the
    lead-in to where the front-most wheel reaches the section's last point.
    """
    from wrdyn.assess.chunks import Section, assess_section, lead_in_points
    from wrdyn.assess.plan import run_plan
    from wrdyn.assess.vehicles import Vehicle

    rng = np.random.default_rng(1)
    x = np.arange(0.0, 700.0 + 0.125, 0.25)
    v = 1e-3 * sum(
        rng.uniform(0.2, 1) * np.sin(2 * np.pi * x / w + rng.uniform(0, 6.3)) for w in rng.uniform(3, 60, 12)
    )
    vehicle = Vehicle("coach", "vertical_vehicle", (("c_s", 2e5), ("c_p", 1e5)))  # a 163.5 m lead-in
    V = 80.0 / 3.6
    plan = run_plan(vehicle, V, 0.25)
    section = Section("s", "test", 0.0, 0.25, v)
    whole, chunked = (assess_section(section, [plan], n)[0] for n in (10**6, 400))
    resp, lead_m, start = sampled_response(vehicle.to_model(), 0.0, 0.25, v, V, lead_in="section", tail_s=0.0)
    assert lead_in_points([plan]) * 0.25 == lead_m == start == 10.0 + plan.warmup_m
    assert (
        whole.samples
        == chunked.samples
        == resp.history.dq.size
        == (700.0 - 10.0 - start) / 0.25 * plan.substeps + 1
    )
    for st in (whole, chunked):
        assert st.max_force_N == pytest.approx(resp.max_force, rel=1e-9)
        assert st.min_force_N == pytest.approx(resp.min_force, rel=1e-9)
        assert st.rms_force_N == pytest.approx(resp.rms_force, rel=1e-9)
        assert st.position_of_max_m == pytest.approx(resp.position_of_max, abs=1e-6)


def test_cli_profile_and_assess_take_models_with_several_wheels(tmp_path, capsys, monkeypatch):
    """profile: vertical_vehicle at 120 km/h (each output's extremes, the vehicle's highest resonance
    in the coarse-sampling warning); assess: a vehicle file naming vertical_vehicle, and a TOML
    model with [[wheels]] (examples/bogie_pair.toml) through --model-path."""
    from derive.build import model_sources
    from derive.toml_description import read_description

    argv = ["profile", str(ROOT / "examples" / "measured_profile.csv"), "--model", "vertical_vehicle"]
    argv += ["--speed-kmh", "120", "--json"]
    assert main(argv) == 2  # 500 m is shorter than the section lead-in (the car body's slow decay)
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "lead-in 510 m" in err and "--lead-in level" in err
    assert main([*argv, "--lead-in", "level"]) == 0
    captured = capsys.readouterr()
    case = json.loads(captured.out)["cases"][0]
    for name in ("dq_1", "dq_2", "dq_3", "dq_4"):
        assert case[f"max_{name}_N"] > 0 and case[f"min_{name}_N"] < 0 and f"position_of_max_{name}_m" in case
    assert case["max_a_car_m_per_s2"] > 0
    assert case["max_force_N"] == case["max_dq_1_N"]  # the model's wheel-rail force keeps the force keys
    A = wrdyn.Model("vertical_vehicle").state_space()[0]
    f = np.max(np.abs(np.linalg.eigvals(A))) / (2 * np.pi)
    assert f"f = {f:.3g} Hz" in captured.err
    # --model-path and the loaded models are process-wide: later tests must not see bogie_pair
    monkeypatch.setattr(registry, "_LOADED", dict(registry._LOADED))
    models = tmp_path / "models"
    models.mkdir()
    for name, text in model_sources(read_description(ROOT / "examples" / "bogie_pair.toml")).items():
        (models / name).write_text(text)
    vehicles = tmp_path / "vehicles.toml"
    coach, bogie = 'name = "coach"\nmodel = "vertical_vehicle"', 'name = "bogie"\nmodel = "bogie_pair"'
    vehicles.write_text(f"[[vehicles]]\n{coach}\n\n[[vehicles]]\n{bogie}\n")
    rec = _recording(tmp_path / "line.csv", 700.0)
    argv = ["assess", str(rec), "--vehicles", str(vehicles), "--model-path", str(models), "--speed-kmh", "40"]
    try:
        assert main([*argv, "--out", str(tmp_path / "t.csv"), "--quiet"]) == 0
    finally:
        registry.set_model_path(None)
    import csv

    rows = list(csv.DictReader(line for line in (tmp_path / "t.csv").open() if not line.startswith("#")))
    assert [r["model"] for r in rows] == ["vertical_vehicle", "bogie_pair"]
    assert all(float(r["max_force_N"]) > 0 for r in rows)
    # both rows of the section count from the same chainage: the coach's rear overhang + lead-in
    assert rows[0]["assessed_from_m"] == rows[1]["assessed_from_m"]
    assert float(rows[0]["assessed_from_m"]) > 10.0


def test_too_short_or_too_large_is_one_clear_error(monkeypatch):
    """A profile not longer than the lead-in plus both overhangs; a run over the work budget."""
    from wrdyn.validation import WorkTooLarge

    model = wrdyn.Model("vertical_vehicle")
    v = np.zeros(int(530.0 / 0.25) + 1)  # the lead-in at 120 km/h, 510 m, + 2 x 10 m
    with pytest.raises(ValueError, match="lead-in 510 m and the wheels' overhangs 20 m"):
        sampled_response(model, 0.0, 0.25, v, 120 / 3.6, tail_s=0.0)
    monkeypatch.setenv("WRDYN_MAX_SAMPLES", "10000")
    with pytest.raises(WorkTooLarge):
        sampled_response(model, 0.0, 0.25, v[:100], 120 / 3.6, lead_in="level")
