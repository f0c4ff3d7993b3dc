"""The chunk statistics in one compiled pass (wrdyn.timedomain.onepass, kernel_pass) against the
stored-array route they replace on the assess path: the recursion, low-pass, candidates, tails and
sum of squares of wrdyn.timedomain.kernel over the stored samples, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.signal

import wrdyn.assess.chunks as chunks
from wrdyn.assess import Vehicle, assess_section, run_plan, synthetic_section
from wrdyn.assess.chunks import Section
from wrdyn.excitations.reconstruct import PolyInput, segment_polynomials
from wrdyn.timedomain import kernel
from wrdyn.timedomain.grid import grid_statistics, lowpass
from wrdyn.timedomain.hold import _discrete
from wrdyn.timedomain.kernel_pass import modal_states, statistics_pass
from wrdyn.timedomain.onepass import _scratch
from wrdyn.timedomain.recursion import ORDER, kept_modes, modal_recursion

RNG = np.random.default_rng(41)
MODELS = ["wheel_track", "primary_suspension", "wheel_rail_contact"]


def _profile(kind: str, n: int) -> np.ndarray:
    x = 0.25 * np.arange(n)
    if kind == "random":
        return 1e-3 * np.cumsum(RNG.normal(size=n))
    if kind == "periodic":  # many equal peaks
        return 2e-3 * np.sin(2 * np.pi * x / 5.0)
    return np.full(n, 1e-3)  # flat: every sample ties


def _pass_inputs(model: str, kind: str, kmh: float = 120.0):
    """The arguments of kernel.hold_pass for the force of ``model`` on a profile, and the filter."""
    vehicle = Vehicle(model, model=model)
    ss, plan = vehicle.state_space(), run_plan(vehicle, kmh / 3.6, 0.25)
    inp = PolyInput(segment_polynomials(_profile(kind, 300), 0.25, "cubic"), 0.25, plan.substeps, kmh / 3.6)
    A, B = np.ascontiguousarray(ss.A), np.ascontiguousarray(ss.B)
    _, G, eig = _discrete(A.tobytes(), B.tobytes(), A.shape[0], plan.dt_s)
    i = ss.output_index(ss.force_output)
    row = np.array([[*ss.C[i], ss.D[i], ss.E[i], ss.F[i], 0.0]]).reshape(1, ss.n_states + ORDER)
    x0 = np.linalg.solve(ss.A, -ss.B * inp.coef[0, 0])
    rec = modal_recursion(G, eig, kept_modes(eig[0]), x0, row)
    sos = lowpass(plan.dt_s)
    return inp.kernel_form(rec.weights), rec, sos, scipy.signal.sosfilt_zi(sos), plan.substeps


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("kind", ["random", "periodic", "flat"])
def test_statistics_pass_is_the_stored_passes(model, kind):
    form, rec, sos, zi, m = _pass_inputs(model, kind)
    q, y = kernel.hold_pass(*form, rec.lam, rec.q0, rec.cw)
    y = y[0]
    filt = kernel.sos_filter(sos, y, zi * y[0])
    n = y.size
    for lo, hi, t0, t1, margin, tails in (
        (0, n - 1, 0, n, 0.06, (30, 31)),
        (17, n - 2, 17, n - 1, 0.2, (1, 2)),
        (n - 9, n - 1, n - 9, n, 0.06, (50, 60)),  # tails longer than the range: all of it
        (5, 400, 5, 400, 1.5, (0, 3)),  # margin > 1: no early floor
        (100, 100, 100, 101, 0.0, (1, 1)),
    ):
        qs, sum_sq, kp, vp, km, vm, top, bottom = statistics_pass(
            *form, rec.lam, rec.q0, rec.cw, sos, zi, lo, hi, t0, t1, margin, *tails, _scratch(q.size)
        )
        assert np.array_equal(qs, q[:, ::m])
        for sign, k, v in ((1.0, kp, vp), (-1.0, km, vm)):
            ref_k, ref_v = kernel.candidates(y, y, False, sign, lo, hi, margin)
            assert np.array_equal(k, ref_k) and np.array_equal(v, ref_v)
        ref_top, ref_bottom = kernel.tails(filt[t0:t1], *tails)
        assert np.array_equal(top, ref_top) and np.array_equal(bottom, ref_bottom)
        assert sum_sq == kernel.sum_squares(y[t0:t1])


@pytest.mark.parametrize("model", MODELS)
def test_modal_states_are_the_stored_states(model):
    form, rec, sos, zi, m = _pass_inputs(model, "random")
    q, y = kernel.hold_pass(*form, rec.lam, rec.q0, rec.cw)
    n = y.shape[1]
    qs = statistics_pass(
        *form, rec.lam, rec.q0, rec.cw, sos, zi, 0, n - 1, 0, n, 0.1, 1, 1, _scratch(q.size)
    )[0]
    ks = np.concatenate(([0, n - 1, m, m - 1], RNG.integers(0, n, size=40))).astype(np.int64)
    assert np.array_equal(modal_states(ks, qs, form[0], form[1], rec.lam, m), q[:, ks])


def _stats(section, plans, chunk, one_pass: bool, monkeypatch):
    if not one_pass:
        monkeypatch.setattr(chunks, "_one_pass", lambda *a, **k: None)
    out = assess_section(section, plans, chunk)
    monkeypatch.undo()
    return out


@pytest.mark.parametrize("model", [*MODELS, "layered_track"])
def test_assess_in_one_pass_is_the_stored_array_route(model, monkeypatch):
    """Every statistic of ``assess_section``, whole and chunked, on a random and a periodic
    section: the same numbers."""
    x = 0.25 * np.arange(4001)
    sections = [
        synthetic_section(3, 1000.0, 0.25),
        Section("periodic", "periodic", 0.0, 0.25, 2e-3 * np.sin(2 * np.pi * x / 20.0)),
    ]
    plans = [run_plan(Vehicle(model, model=model), v / 3.6, 0.25) for v in (80.0, 160.0)]
    for section in sections:
        for chunk in (4000, 700):
            got = _stats(section, plans, chunk, True, monkeypatch)
            ref = _stats(section, plans, chunk, False, monkeypatch)
            for a, b in zip(got, ref, strict=True):
                for name in a.__dataclass_fields__:
                    assert getattr(a, name) == getattr(b, name), (model, section.section, chunk, name)


def test_one_pass_applies_where_stated():
    """The paper's model on the default reconstruction runs in one pass; a linear reconstruction
    (a force that jumps at the grid points) does not, and gets None (the stored-array route)."""
    vehicle = Vehicle("wheel_track", model="wheel_track")
    ss, plan = vehicle.state_space(), run_plan(vehicle, 100 / 3.6, 0.25)
    v = _profile("random", 200)
    kw = dict(
        step_m=0.25, speed_m_s=100 / 3.6, substeps=plan.substeps, sos=plan.sos, span=(0, 50, 50), tails=(2, 2)
    )
    assert grid_statistics(ss, v, 0, v.size, 0, v.size - 1, reconstruction="cubic", **kw) is not None
    assert grid_statistics(ss, v, 0, v.size, 0, v.size - 1, reconstruction="linear", **kw) is None


def test_a_value_that_is_not_finite_is_refused():
    vehicle = Vehicle("wheel_track", model="wheel_track")
    ss, plan = vehicle.state_space(), run_plan(vehicle, 100 / 3.6, 0.25)
    v = _profile("random", 200)
    v[120] = np.nan
    kw = dict(
        step_m=0.25, speed_m_s=100 / 3.6, substeps=plan.substeps, sos=plan.sos, span=(0, 50, 50), tails=(2, 2)
    )
    with pytest.raises(ValueError, match="must be finite"):
        grid_statistics(ss, v, 0, v.size, 0, v.size - 1, reconstruction="cubic", **kw)
