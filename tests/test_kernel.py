"""The compiled loops of the measured route (wrdyn.timedomain.kernel) against their numpy/scipy
references at random inputs: the route they replaced (kept here only, as the reference) or a
plain sequential loop. Exact where the operations are the same, 1e-12 relative otherwise."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg.lapack
import scipy.signal

from wrdyn.assess import PAPER_VEHICLE, Vehicle, chunk_tasks, run_plan, synthetic_section
from wrdyn.assess.chunks import assess_chunk
from wrdyn.excitations.reconstruct import PolyInput, segment_polynomials
from wrdyn.timedomain import kernel, kernel_eval
from wrdyn.timedomain.hold import ORDER, _modal_of, _phi, simulate_hold

RNG = np.random.default_rng(14)


def _spline_reference(v: np.ndarray, h: float) -> np.ndarray:
    """The numpy route the kernel replaced: LAPACK's dgtsv on the interior rows, then the coefficients."""
    n = v.size
    r = (v[:-2] - 2.0 * v[1:-1] + v[2:]) / (h * h)
    M = np.empty(n)
    M[1], M[n - 2] = r[0], r[-1]
    if n > 5:
        rhs = 6.0 * r[1:-1]
        rhs[0] -= M[1]
        rhs[-1] -= M[n - 2]
        ones = np.ones(n - 5)
        *_, x, info = scipy.linalg.lapack.dgtsv(ones, np.full(n - 4, 4.0), ones.copy(), rhs, 1, 1, 1, 1)
        assert info == 0
        M[2 : n - 2] = x
    elif n == 5:
        M[2] = (6.0 * r[1] - M[1] - M[3]) / 4.0
    M[0] = 2.0 * M[1] - M[2]
    M[n - 1] = 2.0 * M[n - 2] - M[n - 3]
    coef = np.zeros((n - 1, 4))
    coef[:, 0] = v[:-1]
    coef[:, 1] = np.diff(v) / h - h * (2.0 * M[:-1] + M[1:]) / 6.0
    coef[:, 2] = M[:-1] / 2.0
    coef[:, 3] = np.diff(M) / (6.0 * h)
    return coef


@pytest.mark.parametrize("n", [4, 5, 6, 7, 50, 4001])
def test_spline_is_the_lapack_route_bit_for_bit(n):
    v = 1e-3 * RNG.normal(size=n)
    assert np.array_equal(segment_polynomials(v, 0.25, "cubic"), _spline_reference(v, 0.25))


def _hold_reference(coef, kern, last_coef, last_kern, lam, q0, cw):
    """The same recursion as a plain loop over the samples (Python complex arithmetic)."""
    K = lam.size
    v = np.concatenate(
        (np.einsum("sp,rpj->rsj", coef, kern).reshape(kern.shape[0], -1), (last_kern @ last_coef)[:, None]),
        axis=1,
    )
    N = v.shape[1]
    q = np.empty((K, N), dtype=complex)
    cur = q0.astype(complex).copy()
    for k in range(N):
        q[:, k] = cur
        cur = (v[0 : 2 * K : 2, k] + 1j * v[1 : 2 * K : 2, k]) + lam * cur
    y = v[2 * K :] + (cw @ q).real
    return q, y


def test_hold_pass_is_the_sequential_recursion():
    S, m, K, n_out = 300, 3, 2, 2
    coef = RNG.normal(size=(S, 4))
    kern = RNG.normal(size=(2 * K + n_out, 4, m))
    last_coef, last_kern = RNG.normal(size=4), RNG.normal(size=(2 * K + n_out, 4))
    lam = 0.95 * np.exp(1j * RNG.uniform(0.1, 0.5, K))
    q0, cw = (
        RNG.normal(size=K) + 1j * RNG.normal(size=K),
        RNG.normal(size=(n_out, K)) + 1j * RNG.normal(size=(n_out, K)),
    )
    q, y = kernel.hold_pass(coef, kern, last_coef, last_kern, lam, q0, cw)
    qr, yr = _hold_reference(coef, kern, last_coef, last_kern, lam, q0, cw)
    assert q.shape == (K, S * m + 1) and y.shape == (n_out, S * m + 1)
    assert np.max(np.abs(q - qr)) <= 1e-12 * np.max(np.abs(qr))
    assert np.max(np.abs(y - yr)) <= 1e-12 * np.max(np.abs(yr))


def _lfilter_outputs(ss, dt, inp, outputs):
    """The route the kernel replaced: one scipy lfilter per mode on the modal input products."""
    from wrdyn.timedomain.hold import _discrete

    A, B = np.ascontiguousarray(ss.A), np.ascontiguousarray(ss.B)
    Phi, G, (lam, W, Winv) = _discrete(A.tobytes(), B.tobytes(), A.shape[0], dt)
    tol = 1e-12 * max(1.0, float(np.max(np.abs(lam))))
    upper, real = lam.imag > tol, np.abs(lam.imag) <= tol
    keep = np.flatnonzero(real | upper)
    Wk = W[:, keep] * np.where(upper[keep], 2.0, 1.0)[None, :]
    gm, x0 = (Winv @ G)[keep], np.linalg.solve(ss.A, -ss.B * inp.at([0])[0, 0])
    q0 = (Winv @ x0)[keep]
    q = np.empty((keep.size, inp.n), dtype=complex)
    for r, i in enumerate(keep):
        w = inp.combine(gm[r].real) + (0.0 if real[i] else 1j * inp.combine(gm[r].imag))
        a = lam[i].real if real[i] else lam[i]
        q[r] = scipy.signal.lfilter([0.0, 1.0], [1.0, -a], w, zi=[q0[r].real if real[i] else q0[r]])[0]
    curv = ss.has_curvature_term
    return {
        o: ((ss.C[o] @ Wk) @ q).real
        + inp.combine(np.array([ss.D[o], ss.E[o], ss.F[o] if curv else 0.0, 0.0]))
        for o in outputs
    }


@pytest.mark.parametrize("model", ["wheel_track", "primary_suspension", "wheel_rail_contact"])
def test_simulate_hold_is_the_lfilter_route(model):
    ss = Vehicle(model, model=model).state_space()
    plan = run_plan(Vehicle(model, model=model), 120 / 3.6, 0.25)
    coef = segment_polynomials(1e-3 * np.cumsum(RNG.normal(size=200)), 0.25, "cubic")
    inp = PolyInput(coef, 0.25, plan.substeps, 120 / 3.6)
    outputs = tuple(range(ss.C.shape[0]))
    resp = simulate_hold(ss, plan.dt_s, inp, outputs=outputs, continuous=True)
    ref = _lfilter_outputs(ss, plan.dt_s, inp, outputs)
    for o in outputs:
        scale = np.max(np.abs(ref[o]))
        assert np.max(np.abs(resp.y[o] - ref[o])) <= 1e-12 * scale, (model, ss.output_names[o])


@pytest.mark.parametrize("order", [2, 4, 6])
def test_sos_filter_is_scipy_sosfilt_bit_for_bit(order):
    sos = scipy.signal.butter(order, 20.0, fs=800.0, output="sos")
    x = RNG.normal(size=5001)
    zi = scipy.signal.sosfilt_zi(sos) * x[0]
    assert np.array_equal(kernel.sos_filter(sos, x, zi), scipy.signal.sosfilt(sos, x, zi=zi)[0])


@pytest.mark.parametrize(("n", "k_top", "k_bottom"), [(20000, 31, 32), (50, 1, 3), (7, 7, 9), (9, 0, 2)])
def test_tails_are_the_partition_values(n, k_top, k_bottom):
    a = RNG.normal(size=n)
    a[::5] = a[2]  # ties
    top, bottom = kernel.tails(a, k_top, k_bottom)
    kt, kb = min(k_top, n), min(k_bottom, n)
    assert np.array_equal(top, np.sort(a)[n - kt :])
    assert np.array_equal(bottom, np.sort(a)[:kb])


def _candidates_reference(y, y_left, sign, c0, c1, margin):
    """The numpy route the kernel replaced (before the cut to the largest 64)."""
    full = sign * y if y_left is y else np.maximum(sign * y, sign * y_left)
    core = full[c0 : max(c0, c1 - 1) + 2]
    best = float(core.max())
    k = c0 + np.flatnonzero(core >= best - margin * abs(best))
    left = np.where(k > 0, full[np.maximum(k - 1, 0)], -np.inf)
    right = np.where(k < full.size - 1, full[np.minimum(k + 1, full.size - 1)], -np.inf)
    keep = (full[k] >= left) & (full[k] >= right)
    return k[keep] if keep.any() else np.array([c0 + int(np.argmax(core))])


@pytest.mark.parametrize("left", [False, True])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_candidates_are_the_numpy_route(left, sign):
    y = np.round(np.cumsum(RNG.normal(size=3000)), 1)  # rounded: plateaus and ties
    y_left = y + RNG.normal(size=y.size) * 0.05 if left else y
    for c0, c1, margin in (
        (0, 3000, 0.05),
        (17, 2500, 0.2),
        (100, 101, 0.0),
        (2990, 2999, 0.5),
        (5, 900, 1.5),
    ):
        hi = min(max(c0, c1 - 1) + 1, y.size - 1)
        k, f = kernel.candidates(y, y_left, left, sign, c0, hi, margin)
        ref = _candidates_reference(y, y_left, sign, c0, c1, margin)
        assert np.array_equal(k, ref)
        full = sign * y if not left else np.maximum(sign * y, sign * y_left)
        assert np.array_equal(f, full[k])


def _local_reference(resp, k, output, tau):
    """The numpy evaluator the kernel replaced (hold.HoldResponse._local before issue 14 §7)."""
    m = resp.model
    lam, W, Winv, beta = resp._modal
    d = resp.inputs.at(k)[:, :, None]
    xq = (resp.states(k) @ Winv.T)[:, None, :]
    z = lam * tau[..., None]
    phis = _phi(z)
    q = np.exp(z) * xq
    for j in range(ORDER):
        q = q + (tau[..., None] ** (j + 1) * phis[j] * beta) * d[j][..., None]
    t2 = tau * tau
    eta = d[0] + tau * d[1] + t2 / 2 * d[2] + t2 * tau / 6 * d[3]
    deta = d[1] + tau * d[2] + t2 / 2 * d[3]
    x = (q @ W.T).real @ m.C[output]
    return x + m.D[output] * eta + m.E[output] * deta + m.F[output] * (d[2] + tau * d[3])


@pytest.mark.parametrize("model", ["wheel_track", "primary_suspension", "wheel_rail_contact"])
def test_local_output_is_the_numpy_evaluator(model):
    vehicle = Vehicle(model, model=model)
    ss, plan = vehicle.state_space(), run_plan(vehicle, 100 / 3.6, 0.25)
    coef = segment_polynomials(1e-3 * np.cumsum(RNG.normal(size=120)), 0.25, "cubic")
    resp = simulate_hold(ss, plan.dt_s, PolyInput(coef, 0.25, plan.substeps, 100 / 3.6), continuous=True)
    assert resp._modal is not None and _modal_of is not None
    k = RNG.integers(0, resp.n_samples - 1, size=7)
    i = ss.output_index(ss.force_output)
    tau_shared = np.linspace(0.0, plan.dt_s, 33)
    tau_each = RNG.uniform(0.0, plan.dt_s, size=(7, 5))
    for tau in (tau_shared, tau_each):
        got = resp._local(k, i, tau.shape[-1])(tau)
        ref = _local_reference(resp, k, i, np.broadcast_to(tau, (7, tau.shape[-1])))
        assert np.max(np.abs(got - ref)) <= 1e-12 * np.max(np.abs(ref))
    # output_at is the same evaluator, one point per step
    assert np.array_equal(resp.output_at(k, tau_each[:, 0], i), resp._local(k, i, 1)(tau_each[:, :1])[:, 0])


def test_plans_of_a_chunk_task_share_the_spline_bit_for_bit():
    """The slice's spline computed once per task gives each plan the numbers of its own run."""
    section = synthetic_section(5, 600.0, 0.25)
    plans = [run_plan(PAPER_VEHICLE, v / 3.6, 0.25) for v in (80.0, 160.0)]
    for task in chunk_tasks(section, plans, 800):
        shared = task()
        args = (task.values, task.first, task.n_points, task.core, task.x0_m)
        alone = [assess_chunk(*args, p, task.lead, task.window_points, task.grid_points) for p in plans]
        for a, b in zip(shared, alone, strict=True):
            assert (a.max_value, a.max_position, a.min_value, a.min_position, a.sum_sq) == (
                b.max_value,
                b.max_position,
                b.min_value,
                b.min_position,
                b.sum_sq,
            )
            assert np.array_equal(a.top, b.top) and np.array_equal(a.bottom, b.bottom)


@pytest.mark.parametrize("model", ["wheel_track", "primary_suspension", "wheel_rail_contact"])
@pytest.mark.parametrize("profile", ["random", "periodic"])
def test_compiled_search_is_the_python_passes_bit_for_bit(monkeypatch, model, profile):
    """The peak search after its candidates (scan, choice of the best steps, zoom, final pick),
    compiled on the modal evaluator, gives the Python loop's result on the same evaluator: random
    and periodic profiles (many equal peaks), both signs, a range, and steps of varying length."""
    from wrdyn.timedomain.hold import HoldResponse
    from wrdyn.timedomain.peaks import extreme

    vehicle = Vehicle(model, model=model)
    ss, plan = vehicle.state_space(), run_plan(vehicle, 120 / 3.6, 0.25)
    x = 0.25 * np.arange(400)
    v = 1e-3 * np.cumsum(RNG.normal(size=400)) if profile == "random" else 1e-3 * np.sin(2 * np.pi * x / 5.0)
    coef = segment_polynomials(v, 0.25, "cubic")
    resp = simulate_hold(ss, plan.dt_s, PolyInput(coef, 0.25, plan.substeps, 120 / 3.6), continuous=True)
    i = ss.output_index(ss.force_output)
    n = resp.n_samples
    dt_steps = plan.dt_s * (1.0 + 0.3 * RNG.uniform(size=n - 1))
    cases = [(s, 10, n - 1, None) for s in (1.0, -1.0)] + [(1.0, 300, 700, None), (-1.0, 5, n - 1, dt_steps)]

    def run():
        return [extreme(resp, i, s, c0, c1, dt) for s, c0, c1, dt in cases]

    compiled = run()
    local = HoldResponse._local

    def without_search(self, k, output, points):
        f = local(self, k, output, points)
        return lambda tau: f(tau)

    monkeypatch.setattr(HoldResponse, "_local", without_search)
    assert run() == compiled


def test_sum_squares_is_the_sequential_sum():
    a = RNG.normal(size=1001)
    ref = 0.0
    for v in a.tolist():
        ref += v * v
    assert kernel.sum_squares(a) == ref
    assert kernel.sum_squares(a[:0]) == 0.0


def test_derivatives_at_are_the_numpy_expressions():
    """PolyInput.at (compiled) is the numpy expression it replaced, bit for bit, beyond the last
    step too (the last sample)."""
    coef = segment_polynomials(1e-3 * np.cumsum(RNG.normal(size=60)), 0.25, "cubic")
    inp = PolyInput(coef, 0.25, 3, 120 / 3.6)
    k = np.concatenate(([0, inp.n - 1], RNG.integers(0, inp.n, size=50)))
    i = np.minimum(k // 3, coef.shape[0] - 1)
    u = (k - i * 3) * (0.25 / 3)
    c0, c1, c2, c3 = coef[i].T
    V = 120 / 3.6
    ref = np.stack(
        [
            c0 + u * (c1 + u * (c2 + u * c3)),
            V * (c1 + u * (2.0 * c2 + 3.0 * u * c3)),
            V * V * (2.0 * c2 + 6.0 * u * c3),
            V * V * V * 6.0 * c3,
        ]
    )
    assert np.array_equal(inp.at(k), ref)


@pytest.mark.parametrize("dtype", [complex, float])
def test_factors_in_lockstep_are_the_one_point_factors(dtype):
    """The evaluator's factors four at a time (the series in lockstep) are those of one point at
    a time, bit for bit: small and large ``lam ta`` (the series and expm1 branches), real modes,
    conjugate pairs (whose second mode takes the first's factors conjugated)."""
    lam = np.array([-40.0 + 220.0j, -40.0 - 220.0j, -3.0 + 0.5j, -900.0, -7.0 + 310.0j, -7.0 - 310.0j])
    beta = np.array([0.3 - 0.1j, 0.3 + 0.1j, 2.0 + 1.0j, -0.7, 1e-3 + 4e-4j, 2e-3 - 1e-4j])
    if dtype is float:  # real modes (np.linalg.eig gives a real array then)
        lam, beta = lam.real.copy(), beta.real.copy()
    taus = np.concatenate((np.linspace(0.0, 2.5e-3, 33), RNG.uniform(0.0, 5e-3, size=18)))
    ez, fac = kernel_eval.shared_factors(lam, beta, taus)
    for t, ta in enumerate(taus):
        e1, f1 = np.empty(lam.size, dtype=complex), np.empty((lam.size, 4), dtype=complex)
        kernel_eval._factors(lam, beta, ta, e1, f1)
        assert np.array_equal(ez[t], e1) and np.array_equal(fac[t], f1)
