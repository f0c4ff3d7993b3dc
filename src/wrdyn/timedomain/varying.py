"""A line speed that varies from grid step to grid step: one time-varying modal recursion.

Grid step ``j`` runs at ``V_j`` (``dt_j = h / (m V_j)``, ``m`` substeps). In the modal form of
``A`` (``A = W diag(lam) W^-1``, the same for every ``dt``) each mode obeys exactly::

    q_{k+1} = exp(lam dt_j) q_k + dt_j sum_r (h / m)^r phi_(r+1)(lam dt_j) beta s_kr

(``beta = W^-1 B``, ``s_kr`` the r-th spatial derivative of the reconstruction at sample ``k``:
``d^r eta / dt^r = V^r s_r``), the step of :mod:`wrdyn.timedomain.hold` at that step's ``dt``.
Poles and input kernels are built once per distinct ``dt`` and gathered per step; the
first-order recursion is solved by :func:`linear_recursion` (one compiled pass). The 20 Hz
low-pass is the same: the bilinear rule at each step's ``dt`` on the analog prototype (scaled by
its prewarped cut-off) is diagonal in the prototype's modes, so it is one more such recursion.
Numbers: the run-by-run route of :func:`wrdyn.timedomain.runs.runs_grid_response` to rounding
(tests/test_varying_speed.py states the tolerance).
"""

from __future__ import annotations

import math

import numpy as np

from ..excitations.reconstruct import _FALLING
from .grid import LOWPASS_HZ
from .hold import ORDER, HoldResponse, _modal_of, _phi
from .peaks import extreme
from .runs import _prototype
from .statespace import StateSpace

__all__ = ["VaryingResponse", "linear_recursion", "varying_lowpass", "varying_response"]


def linear_recursion(a: np.ndarray, u: np.ndarray, x0: complex) -> np.ndarray:
    """``x_{k+1} = a_k x_k + u_k`` for ``k = 0 .. K-1``: shape (K + 1,), ``x_0 = x0``.

    One compiled pass in sample order (:func:`wrdyn.timedomain.kernel_varying.first_order_pass`): one
    multiply-add per sample, the rounding of the sequential loop. The result is complex unless
    ``a``, ``u`` and ``x0`` are all real.
    """
    from .kernel_varying import first_order_pass  # numba: only on the routes that run it

    dtype = np.result_type(a, u, x0)
    a = np.ascontiguousarray(a, dtype=np.complex128)
    u = np.ascontiguousarray(u, dtype=np.complex128).reshape(-1)
    if a.shape != u.shape:
        raise ValueError(f"a and u must have the same length, got {a.shape} and {u.shape}")
    out = first_order_pass(a, u, complex(x0))
    return out if np.issubdtype(dtype, np.complexfloating) else out.real.copy()


class _SteppedInput:
    """The reconstruction's polynomials run at a speed per grid step (the interface of
    :class:`wrdyn.excitations.reconstruct.PolyInput` that the peak search uses: ``at``).

    ``shift`` (0 <= shift < substeps): sample ``k`` reads the polynomials ``shift`` substeps further
    on (a wheel ahead of the reference point by a fraction of a grid step; ``coef`` then has one
    row more than ``speeds``), at the speed of the reference point's grid step ``k // substeps``.
    """

    def __init__(self, coef: np.ndarray, step: float, substeps: int, speeds: np.ndarray, shift: int = 0):
        self.coef, self.step, self.m, self.V = coef, float(step), int(substeps), speeds
        self.shift = int(shift)
        self.n = (speeds.size if self.shift else coef.shape[0]) * self.m + 1

    def spatial(self, k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(s, V)``: the spatial derivatives (4, len(k)) [m/m^r] at samples ``k`` (right limits;
        the last sample its left limit) and their steps' speeds [m/s]."""
        k = np.asarray(k, dtype=int)
        K = k + self.shift
        i = np.minimum(K // self.m, self.coef.shape[0] - 1)
        u = (K - i * self.m) * (self.step / self.m)
        c0, c1, c2, c3 = self.coef[i].T
        s = np.stack([c0 + u * (c1 + u * (c2 + u * c3)), c1 + u * (2.0 * c2 + 3.0 * u * c3)])
        s = np.concatenate((s, np.stack([2.0 * c2 + 6.0 * u * c3, 6.0 * c3])))
        return s, (self.V[np.minimum(k // self.m, self.V.size - 1)] if self.shift else self.V[i])

    def at(self, k: np.ndarray) -> np.ndarray:
        """The time derivatives ``(eta, eta', eta'', eta''')`` at the samples ``k``, (4, len(k))."""
        s, V = self.spatial(k)
        return s * V[None, :] ** np.arange(ORDER)[:, None]


def _spatial_samples(coef: np.ndarray, step: float, m: int) -> np.ndarray:
    """Spatial derivatives ``s_r`` [m/m^r] at the substeps of every grid step, shape (4, S, m)."""
    u = (step / m) * np.arange(m)
    P = np.zeros((ORDER, ORDER, m))  # P[q, r, p]: the factor of c_q in s_r at offset u_p
    for q in range(ORDER):
        for r in range(q + 1):
            P[q, r] = _FALLING[q][r] * u ** (q - r)
    return np.stack([coef @ P[:, r, :] for r in range(ORDER)])


class VaryingResponse:
    """The exact response with a step ``dt`` per grid step (module docstring).

    Attributes: ``model``, ``inputs`` (``at``), ``y`` / ``y_left`` (outputs at the samples by
    index, right and left limits; the last sample its left limit), ``dt_steps`` (the step [s] of
    every computation step), ``n_samples``; ``states(k)``, ``extreme`` as
    :class:`wrdyn.timedomain.hold.HoldResponse`.
    """

    _local = HoldResponse._local  # the peak search's evaluator, on this response's steps

    def __init__(self, model, inputs, q, Wk, modal, y, y_left, dts, index):
        self.model, self.inputs, self._q, self._Wk, self._modal = model, inputs, q, Wk, modal
        self.y, self.y_left = y, y_left
        self.dts, self.dt_index = dts, index  # the distinct steps [s], and which one at each step
        self.dt_steps = dts[index]
        self.dt = float(np.max(dts))

    @property
    def n_samples(self) -> int:
        """Number of samples N."""
        return int(self.inputs.n)

    def states(self, k: np.ndarray) -> np.ndarray:
        """Exact states at the samples ``k``, shape (len(k), n)."""
        return (self._q[:, np.asarray(k, dtype=int)].T @ self._Wk.T).real

    def sampled(self, outputs) -> tuple[np.ndarray, dict[int, np.ndarray]]:
        """``(d, y)`` at every sample: the input's time derivatives (4, N) and the ``outputs`` by index."""
        return self.inputs.at(np.arange(self.n_samples)), {i: self.y[i] for i in outputs}

    def extreme(self, output: int, sign: float, c0: int, c1: int) -> tuple[float, int, float]:
        """Largest ``sign * output`` on the steps ``c0 .. c1 - 1`` (:func:`wrdyn.timedomain.peaks.extreme`
        with this response's steps): ``(value, step, offset [s])``."""
        return extreme(self, output, sign, c0, c1, dt_steps=self.dt_steps)


def _kept_modes(lam: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """Indices of the real modes and upper halves of pairs, and their weights (1 or 2), or None."""
    tol = 1e-12 * max(1.0, float(np.max(np.abs(lam))))
    upper, real = lam.imag > tol, np.abs(lam.imag) <= tol
    if 2 * upper.sum() + real.sum() != lam.size:
        return None
    keep = np.flatnonzero(real | upper)
    return keep, np.where(upper[keep], 2.0, 1.0)


def varying_response(
    ss: StateSpace,
    coef: np.ndarray,
    step_m: float,
    substeps: int,
    speeds: np.ndarray,
    outputs: tuple[int, ...] | None,
    shift: int = 0,
) -> VaryingResponse | None:
    """The response to the polynomials ``coef`` (S, 4), grid step ``j`` at ``speeds[j]`` [m/s],
    from equilibrium at the first value; None where ``A`` has no safe modal form.

    ``shift`` > 0: the input is read ``shift`` computation steps further on (``coef`` (S + 1, 4);
    :class:`_SteppedInput`): a wheel whose knots fall on computation steps inside the grid steps.
    """
    from .kernel_varying import mode_passes  # numba: only on the routes that run it

    A, B = np.ascontiguousarray(ss.A, dtype=float), np.ascontiguousarray(ss.B, dtype=float)
    modal = _modal_of(A.tobytes(), B.tobytes(), A.shape[0])
    kept = None if modal is None else _kept_modes(modal[0])
    if kept is None:
        return None
    lam, W, Winv, beta = modal
    keep, weight = kept
    m, h = int(substeps), float(step_m)
    dts, inv = np.unique(h / (m * speeds), return_inverse=True)  # per grid step
    z = dts[:, None] * lam[None, keep]  # (distinct dt, modes)
    phis = _phi(z)
    kern = np.stack([dts[:, None] * (h / m) ** r * phis[r] * beta[keep] for r in range(ORDER)])
    kern = np.ascontiguousarray(kern, dtype=complex)  # (4, distinct dt, modes)
    s = _spatial_samples(coef, h, m)  # (4, S, m)
    first = coef[0, 0]
    if shift:  # every computation step still inside one polynomial: the substeps from `shift` on
        s = s.reshape(ORDER, -1)[:, shift : shift + speeds.size * m].reshape(ORDER, speeds.size, m)
        first = s[0, 0, 0]
    x0 = Winv @ np.linalg.solve(A, -B * first)
    # one time-varying first-order recursion per mode kept, the kernels gathered per grid step
    s = np.ascontiguousarray(s, dtype=float)
    q = mode_passes(s, kern, inv.astype(np.int64), np.exp(z), np.ascontiguousarray(x0[keep], dtype=complex))
    inp = _SteppedInput(coef, h, m, speeds, shift)
    Wk = W[:, keep] * weight[None, :]
    y, y_left = _outputs(ss, q, Wk, inp, s, outputs)
    index = np.repeat(inv, m)  # the distinct dt of every computation step
    return VaryingResponse(ss, inp, q, Wk, modal, y, y_left, dts, index)


def _outputs(ss, q, Wk, inp: _SteppedInput, s: np.ndarray, outputs):
    """The outputs at the samples, right and left limits (the speed and the linear
    reconstruction's slope jump at grid points)."""
    from .kernel_varying import output_pass  # numba: only on the routes that run it

    S, m = s.shape[1], inp.m
    last, V_last = inp.spatial([inp.n - 1])
    inner = s[1:3, 1:, 0]  # the slope and curvature at the inner grid points, right limits (a view)
    grid, Vl, left = _left_limits(inp, inner, m * np.arange(1, S))
    # the right limits where the input jumps: at the grid points, and (a shift) at the knots too
    s_grid = inner if not inp.shift else np.ascontiguousarray(s[1:3]).reshape(2, -1)[:, grid]
    V_grid = inp.V[grid // m]
    curv = ss.has_curvature_term
    speeds = (np.ascontiguousarray(inp.V, dtype=float), float(V_last[0]))
    last = np.ascontiguousarray(last[:, 0], dtype=float)
    y, y_left = {}, {}
    for i in range(ss.C.shape[0]) if outputs is None else outputs:
        cw = np.ascontiguousarray(ss.C[i] @ Wk, dtype=complex)
        F = float(ss.F[i]) if curv else 0.0
        yi = output_pass(cw, q, s, last, *speeds, float(ss.D[i]), float(ss.E[i]), F, bool(curv))
        yl = yi.copy()
        jump = ss.E[i] * (Vl * left[0] - V_grid * s_grid[0])
        if curv:
            jump = jump + ss.F[i] * (Vl * Vl * left[1] - V_grid**2 * s_grid[1])
        yl[grid] += jump
        y[i], y_left[i] = yi, yl
    return y, y_left


def _left_limits(inp: _SteppedInput, s_grid: np.ndarray, grid: np.ndarray):
    """``(samples, speeds [m/s], (s1, s2) [m/m^r])``: where the input jumps, and its left limits.

    The speed changes at the inner grid points ``grid`` of the reference point (``s_grid``: the
    spatial slope and curvature there, right limits, (2, len(grid))). Without a shift the
    polynomial changes there too: the left limit is the previous one at its end. With a shift the
    input is smooth there (only the speed jumps), and its polynomials change at the samples
    ``m g - shift`` (one speed on both sides).
    """
    hs = inp.step

    def end_of(c):  # the spatial slope and curvature of polynomials at their ends
        return np.stack(
            [c[:, 1] + hs * (2.0 * c[:, 2] + 3.0 * hs * c[:, 3]), 2.0 * c[:, 2] + 6.0 * hs * c[:, 3]]
        )

    if not inp.shift:
        return grid, inp.V[:-1], end_of(inp.coef[:-1])
    knots = inp.m * np.arange(1, inp.coef.shape[0]) - inp.shift
    V_knots = inp.V[knots // inp.m]
    samples = np.concatenate((grid, knots))
    speeds = np.concatenate((inp.V[:-1], V_knots))
    return samples, speeds, np.concatenate((s_grid, end_of(inp.coef[:-1])), axis=1)


def varying_lowpass(
    u: np.ndarray, dts: np.ndarray, index: np.ndarray, u_end: np.ndarray | None = None
) -> np.ndarray:
    """The 20 Hz low-pass (:data:`wrdyn.timedomain.grid.LOWPASS_HZ`) of the samples ``u``, the step
    ``dts[index[k]]`` [s] between samples ``k`` and ``k + 1``: at each step the bilinear rule
    prewarped at that step (:func:`scipy.signal.butter` at ``fs = 1/dt``), the analog state carried
    in time scaled by the cut-off, from the steady state of ``u[0]``. ``u_end[k]`` is the value
    at the end of step ``k`` (default ``u[k + 1]``; the left limit where the input jumps)."""
    from .kernel_varying import filter_passes  # numba: only on the routes that run it

    An, Bn, cn = _prototype()
    lam, V = np.linalg.eig(An)
    Vinv = np.linalg.inv(V)
    keep, weight = _kept_modes(lam)
    bn, cm = (Vinv @ Bn)[keep], (cn @ V)[keep] * weight
    w = 2.0 / dts * np.tan(math.pi * LOWPASS_HZ * dts)  # prewarped: the digital cut-off is 20 Hz
    aw = (dts / 2.0 * w)[:, None]
    den = 1.0 - aw * lam[None, keep]
    mu, nu = (1.0 + aw * lam[None, keep]) / den, aw * bn[None, :] / den
    xi0 = Vinv @ np.linalg.solve(An, -Bn * u[0])
    total = u[:-1] + (u[1:] if u_end is None else u_end)
    # one recursion per pole kept (a pair adds 2 Re), the factors gathered per step
    mu, nu, xi0k, cm = (np.ascontiguousarray(a, dtype=complex) for a in (mu, nu, xi0[keep], cm))
    index = np.asarray(index, dtype=np.int64)
    return filter_passes(mu, nu, index, np.ascontiguousarray(total, dtype=float), xi0k, cm)
