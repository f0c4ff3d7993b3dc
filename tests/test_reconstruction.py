"""Measured profiles: the force is the model's force of the reconstructed profile, the default
reconstruction converges on the paper's dip, and no statistic depends on starting at rest (issue 14)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.integrate
import scipy.interpolate

from wrdyn.assess import PAPER_VEHICLE, Section, assess_section, chunk_tasks, run_plan
from wrdyn.excitations.reconstruct import hold_samples, segment_polynomials
from wrdyn.scenarios.isolated import isolated_profile
from wrdyn.timedomain.hold import simulate_hold


def _reference_force(ss, eta, deta, t_grid, t_eval):
    """solve_ivp (DOP853, rtol 1e-12) step by step between grid times, force ``C x + D eta + E eta'``."""
    i = ss.output_index("dq")
    x = np.linalg.solve(ss.A, -ss.B * eta(t_grid[0]))
    out = np.empty(t_eval.size)
    for a, b in zip(t_grid[:-1], t_grid[1:], strict=True):
        inside = (t_eval >= a) & (t_eval < b)
        sol = scipy.integrate.solve_ivp(
            lambda t, x: ss.A @ x + ss.B * eta(t),
            (a, b),
            x,
            method="DOP853",
            rtol=1e-12,
            atol=1e-16,
            t_eval=np.append(t_eval[inside], b),
        )
        xs = sol.y[:, :-1]
        ti = t_eval[inside]
        out[inside] = ss.C[i] @ xs + ss.D[i] * eta(ti) + ss.E[i] * deta(ti, a)
        x = sol.y[:, -1]
    return out


@pytest.mark.parametrize("kind", ["cubic", "linear"])
def test_force_is_the_models_force_of_the_reconstructed_profile(kind):
    """Against an independent fine-step solution on the same reconstruction (scipy's spline)."""
    rng = np.random.default_rng(3)
    step, V, m = 0.25, 120 / 3.6, 3
    v = 1e-3 * np.cumsum(rng.normal(size=61))
    ss = PAPER_VEHICLE.state_space()
    x = step * np.arange(v.size)
    if kind == "cubic":
        sp = scipy.interpolate.CubicSpline(x, v, bc_type="not-a-knot")

        def eta(t):
            return sp(V * t)

        def deta(t, a):
            return V * sp(V * t, 1)
    else:

        def eta(t):
            return np.interp(V * t, x, v)

        def deta(t, a):  # the slope of the step that starts at a (right limit at a grid point)
            j = min(int(round(V * a / step)), v.size - 2)
            return V * (v[j + 1] - v[j]) / step + 0.0 * t

    dt = step / (m * V)
    d = hold_samples(segment_polynomials(v, step, kind), step, m, V)
    resp = simulate_hold(ss, dt, d)
    i = ss.output_index("dq")
    rng_t = np.sort(rng.uniform(0, (v.size - 1) * m - 1e-9, 400))
    k = np.floor(rng_t).astype(int)
    tau = (rng_t - k) * dt
    ours = resp.output_at(k, tau, i)
    ref = _reference_force(ss, eta, deta, dt * m * np.arange(v.size), dt * rng_t)
    scale = np.max(np.abs(ref))
    assert np.max(np.abs(ours - ref)) <= 1e-8 * scale  # measured: about 1e-11
    # and at the samples (right limits)
    ref_s = _reference_force(ss, eta, deta, dt * m * np.arange(v.size), dt * np.arange(d.shape[1] - 1))
    assert np.max(np.abs(resp.y[i][:-1] - ref_s)) <= 1e-8 * scale


DIP_ANALYTIC = {}


def _dip_max(step, kmh, kind):
    """Max force over the Table 2 dip (9 mm x 9 m) sampled at ``step``, with 120 m level each side."""
    prof = isolated_profile("sin2", 0.009, 9.0)
    pad = 120.0
    x = np.arange(-pad, 9.0 + pad + step / 2, step)
    x = np.round(x / step) * step
    sec = Section("dip", "test", float(x[0]), step, prof.eta(x))
    plan = run_plan(PAPER_VEHICLE, kmh / 3.6, step, reconstruction=kind)
    return assess_section(sec, [plan], 10**9)[0].max_force_N


def _analytic(kmh):
    from wrdyn.scenarios.isolated import isolated_response

    return isolated_response(PAPER_VEHICLE.to_model(), kmh / 3.6, 0.009, 9.0).max_force


@pytest.mark.parametrize("kmh", [100.0, 200.0])
@pytest.mark.parametrize(("step", "tol"), [(0.1, 0.01), (0.05, 0.005)])
def test_default_reconstruction_converges_on_the_table2_dip(kmh, step, tol):
    """The issue's criterion for the default: within 1 % at 0.1 m, 0.5 % at 0.05 m."""
    rel = _dip_max(step, kmh, "cubic") / _analytic(kmh) - 1.0
    assert abs(rel) <= tol


def test_linear_reconstruction_misses_the_dip_at_0_1_m():
    """Why linear is not the default: at 100 km/h and 0.1 m it is off by about 1 %."""
    rel = _dip_max(0.1, 100.0, "linear") / _analytic(100.0) - 1.0
    assert abs(rel) > 0.005


def test_no_start_up_artefact_on_a_long_periodic_profile():
    """2 mm, 20 m sine at 120 km/h: every section and every chunk gives the steady-state maximum.

    From rest the issue measured 8230 N at x = 0.19 m against a steady 450 N. The spline's slope
    differs from the sine's by about (k h)^3 / 24 = 2e-5 at 0.25 m, hence the 1e-4 against the
    analytic amplitude; every section and chunk agrees with every other to 1e-5 (measured 1.8e-6:
    the grid falls at another phase of the wave in each section).
    """
    step, V, lam, amp = 0.25, 120 / 3.6, 20.0, 2e-3
    model = PAPER_VEHICLE.to_model()
    steady = amp * abs(model.h("dq", 2 * math.pi * V / lam))
    plan = run_plan(PAPER_VEHICLE, V, step)
    maxima, minima = [], []
    for start in (0.0, 3.3, 400.0):  # sections starting anywhere in the wave
        x = start + step * np.arange(1601)
        sec = Section("s", "test", x[0], step, amp * np.sin(2 * np.pi * x / lam))
        whole = assess_section(sec, [plan], 10**9)[0]
        maxima.append(whole.max_force_N)
        minima.append(-whole.min_force_N)
        for task in chunk_tasks(sec, [plan], 400):
            (part,) = task()
            maxima.append(part.max_value)
            minima.append(-part.min_value)
            assert part.max_position >= sec.x0_m + plan.warmup_m
    values = np.array(maxima + minima)
    assert np.max(np.abs(values / steady - 1)) < 1e-4
    assert np.ptp(values) < 1e-5 * steady  # the knots fall at another phase in each section


def test_window_statistics_are_those_of_the_window():
    """Windows of chainage: each is numpy's statistics of its own samples; together the section's."""
    from wrdyn.assess import Q_HIGH, force_history, merge_partials, synthetic_section

    sec = synthetic_section(2, 600.0)
    plan = run_plan(PAPER_VEHICLE, 120 / 3.6, sec.step_m)
    tasks = chunk_tasks(sec, [plan], 300, window_points=160)  # chunks round up to 2 windows
    parts = [task()[0] for task in tasks]
    whole = merge_partials(parts, plan)
    windows = [w for p in parts for w in p.windows]
    _, dq, filt = force_history(sec, plan)
    m, lead = plan.substeps, plan.warmup_points
    assert windows[0][0] == sec.x0_m + lead * sec.step_m and windows[-1][1] == sec.x0_m + sec.length_m
    assert sum(w.samples for _, _, w in windows) == whole.samples
    assert max(w.max_value for _, _, w in windows) == whole.max_force_N
    for start, end, w in windows:
        a = round((start - sec.x0_m) / sec.step_m) * m
        b = round((end - sec.x0_m) / sec.step_m) * m + (1 if end == sec.x0_m + sec.length_m else 0)
        st = merge_partials([w], plan)
        # chunks are separate runs joined at TRANSIENT_TOL (the seam moves the force by at most 1e-10
        # of the mismatch's force scale), so not bit for bit: measured 1.1e-12 on the RMS
        assert st.q9985_force_N == pytest.approx(np.percentile(filt[a:b], 100 * Q_HIGH), rel=1e-9)
        assert st.rms_force_N == pytest.approx(np.sqrt(np.mean(dq[a:b] ** 2)), rel=1e-9)
        assert st.max_force_N >= dq[a:b].max()


def test_waveband_filters_before_the_simulation(tmp_path, capsys):
    """A 10 m wave is in D1 (3-25 m) and passes; a 100 m wave is not and is removed."""
    import json

    from wrdyn.cli import main
    from wrdyn.excitations.waveband import filter_waveband, parse_waveband

    x = 0.25 * np.arange(8001)
    inside, outside = np.sin(2 * np.pi * x / 10.0), np.sin(2 * np.pi * x / 100.0)
    assert (
        np.max(
            np.abs(
                filter_waveband(inside + outside, 0.25, parse_waveband("D1"))[2000:-2000] - inside[2000:-2000]
            )
        )
        < 1e-3
    )
    path = tmp_path / "w.csv"
    path.write_text(
        "position_m,irregularity_mm\n" + "".join(f"{a},{b:.6f}\n" for a, b in zip(x, outside, strict=True))
    )
    assert main(["profile", str(path), "--unit", "mm", "--waveband", "D1", "--json"]) == 0
    (case,) = json.loads(capsys.readouterr().out)["cases"]
    assert main(["profile", str(path), "--unit", "mm", "--json"]) == 0
    (full,) = json.loads(capsys.readouterr().out)["cases"]
    assert case["waveband_m"] == "3:25" and full["waveband_m"] == "none"
    assert abs(case["max_force_N"]) < 1e-2 * full["max_force_N"]  # the 100 m wave is removed
    assert main(["assess", str(path), "--speed-kmh", "120", "--waveband", "0.3:2", "--quiet"]) == 1
    assert "shortest wavelength must exceed 2 grid steps" in capsys.readouterr().err
    assert main(["profile", str(path), "--waveband", "25:3"]) == 2
    assert "--waveband" in capsys.readouterr().err


def test_a_flat_section_scans_a_bounded_number_of_candidates(monkeypatch):
    """Flat track (force exactly 0 everywhere): every sample is a candidate peak. Scanning them all
    cost 13-15 s and 2.1 GB on 10 km (issue 14); at most MAX_CANDIDATES are scanned."""
    from wrdyn.timedomain import hold

    seen = []
    original = hold.HoldResponse._local  # the evaluator of the scan and the refinement

    def counting(self, k, output, points):
        f = original(self, k, output, points)

        def evaluated(tau):
            out = f(tau)
            seen.append(out.size)
            return out

        return evaluated

    monkeypatch.setattr(hold.HoldResponse, "_local", counting)
    sec = Section("flat", "test", 0.0, 0.25, np.zeros(4001))
    (st,) = assess_section(sec, [run_plan(PAPER_VEHICLE, 120 / 3.6, 0.25)], 10**9)
    assert st.max_force_N == 0.0 and st.min_force_N == 0.0
    assert seen and max(seen) <= 2 * hold.MAX_CANDIDATES * hold._SCAN


def test_plot_section_and_window_rows(tmp_path, capsys):
    """--window-m adds window rows after their section's; --plot-section draws the worst section."""
    import csv

    from wrdyn.cli import main

    out, png = tmp_path / "t.csv", tmp_path / "s.png"
    argv = ["assess", "examples/measured_profile.csv", "--unit", "mm", "--speed-kmh", "120", "--quiet"]
    assert main([*argv, "--window-m", "100", "--out", str(out), "--plot-section", str(png)]) == 0
    rows = list(csv.DictReader(line for line in out.open() if not line.startswith("#")))
    assert [r["row"] for r in rows] == ["section"] + ["window"] * 5
    names = list(rows[0])
    i = names.index("row")
    assert names[i : i + 5] == ["row", "reconstruction", "waveband_m", "lead_in_m", "assessed_from_m"]
    assert float(rows[1]["start_m"]) == float(rows[0]["assessed_from_m"]) == 35.5
    assert max(float(r["max_force_N"]) for r in rows[1:]) == float(rows[0]["max_force_N"])
    assert png.stat().st_size > 10_000


def test_docs_examples_run(tmp_path, monkeypatch, capsys):
    """The examples block of docs/assess.md (after "Examples (each is run by ...") runs, exit 0."""
    import shlex
    import shutil
    from pathlib import Path

    from wrdyn.cli import main

    root = Path(__file__).resolve().parents[1]
    text = (root / "docs" / "assess.md").read_text(encoding="utf-8")
    block = text.split("Examples (each is run by", 1)[1].split("```", 2)[1]
    lines = [line for line in block.splitlines() if line.startswith("wrdyn ")]
    assert len(lines) >= 5
    shutil.copytree(root / "examples", tmp_path / "examples")
    monkeypatch.chdir(tmp_path)
    for line in lines:
        assert main(shlex.split(line)[1:]) == 0, line
    assert (tmp_path / "table.csv").exists() and (tmp_path / "worst.png").exists()


@pytest.mark.parametrize("kind", ["cubic", "linear"])
def test_poly_input_is_hold_samples(kind):
    """The matrix form used by the runs gives the per-sample derivatives of hold_samples."""
    from wrdyn.excitations.reconstruct import PolyInput

    v = 1e-3 * np.cumsum(np.random.default_rng(5).normal(size=40))
    coef = segment_polynomials(v, 0.25, kind)
    inp, d = PolyInput(coef, 0.25, 3, 30.0), hold_samples(coef, 0.25, 3, 30.0)
    w = np.array([1.0, -2e-2, 3e-4, 5e-6])
    np.testing.assert_allclose(inp.combine(w), w @ d, rtol=1e-12, atol=1e-12 * np.max(np.abs(w @ d)))
    k = np.array([0, 1, 2, 3, 50, d.shape[1] - 1])
    np.testing.assert_allclose(inp.at(k), d[:, k], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(inp.full(), d)
