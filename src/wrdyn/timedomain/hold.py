"""The exact response of a :class:`StateSpace` to a piecewise-cubic input (a reconstructed profile).

On a uniform grid ``t_k = k dt`` the input is a cubic on every step, given by its time derivatives
at the step start, ``d_k = (eta, eta', eta'', eta''')`` (right limits). The state obeys exactly::

    x_{k+1} = Phi x_k + G d_k,   Phi = exp(A dt),   G[:, j] = int_0^dt exp(A (dt - r)) B r^j / j! dr

with ``Phi`` and ``G`` from ONE matrix exponential of the generator of ``[x, eta, eta', eta'',
eta''']`` (a chain of integrators ending in ``eta'''' = 0``). Between samples the state is
``x(t_k + tau) = exp(A tau) x_k + sum_j tau^(j+1) phi_(j+1)(A tau) B d_kj``, and every output is
``C x + D eta + E eta' + F eta''`` of that same input, so the force is the model's force of the
trajectory the solver computes, at any time, with no interpolated slope. A piecewise-linear
input is the case ``eta'' = eta''' = 0``; its force then jumps at the grid points, and a sample
there holds the right limit (``y``) and the left limit (``y_left``).

The recursion runs mode by mode (``Phi = W diag(lam) W^-1``, one first-order recursion per real
mode or conjugate pair, with the modal inputs and the outputs, in one compiled pass:
:func:`wrdyn.timedomain.kernel.hold_pass`), or by a doubling scan when ``Phi`` is not safely
diagonalisable.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
import scipy.linalg

from .evaluator import local_evaluator
from .peaks import _SCAN, MAX_CANDIDATES, _by_output_at, extreme  # noqa: F401  (_SCAN, _by_output_at: re-exported)
from .recursion import ORDER, kept_modes, modal_recursion
from .statespace import StateSpace
from .steps import COND_MAX, modes

__all__ = ["MAX_CANDIDATES", "HoldResponse", "hold_blocks", "simulate_hold"]


def _generator(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    n = A.shape[0]
    F = np.zeros((n + ORDER, n + ORDER))
    F[:n, :n], F[:n, n] = A, B
    for j in range(ORDER - 1):
        F[n + j, n + j + 1] = 1.0
    return F


def hold_blocks(A: np.ndarray, B: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """``(Phi, G)`` of the exact step over ``dt`` [s] for a cubic input (module docstring)."""
    n = A.shape[0]
    X = scipy.linalg.expm(_generator(A, B) * dt)
    return X[:n, :n], X[:n, n:].copy()


@lru_cache(maxsize=4096)
def _discrete(a: bytes, b: bytes, n: int, dt: float):
    """``(Phi, G, modes of Phi or None)``, cached: every chunk of a plan has the same (A, B, dt), and
    a varying speed one (A, B, dt) per distinct speed."""
    A = np.frombuffer(a).reshape(n, n)
    Phi, G = hold_blocks(A, np.frombuffer(b), dt)
    try:
        return Phi, G, modes(Phi, what="Phi", cond_max=COND_MAX)
    except ValueError:
        return Phi, G, None


_SERIES = tuple(1.0 / math.factorial(i + ORDER) for i in range(18))  # phi_4's Taylor coefficients


def _phi(z: np.ndarray) -> list[np.ndarray]:
    """``phi_1..phi_4(z)``, ``phi_j(z) = sum_i z^i / (i + j)!`` (``phi_j = 1/j! + z phi_(j+1)``).

    |z| < 1: phi_4 by its series (18 terms: the rest is below 1e-20 of it), then upwards;
    otherwise from ``expm1`` downwards.
    """
    small = np.abs(z) < 1.0
    if small.all():
        p4 = np.full_like(z, _SERIES[-1])
        for c in _SERIES[-2::-1]:
            p4 = p4 * z + c
        p3 = 1.0 / 6.0 + z * p4
        p2 = 0.5 + z * p3
        return [1.0 + z * p2, p2, p3, p4]
    zs = np.where(small, 1.0, z)
    out = [np.expm1(zs) / zs]
    for j in range(2, ORDER + 1):
        out.append((out[-1] - 1.0 / math.factorial(j - 1)) / zs)
    if small.any():
        ser = _phi(np.where(small, z, 0.0))
        out = [np.where(small, a, b) for a, b in zip(ser, out, strict=True)]
    return out


class _ArrayInput:
    """An input given as its derivatives at every sample, shape (4, N) (the interface of
    :class:`wrdyn.excitations.reconstruct.PolyInput`)."""

    def __init__(self, d: np.ndarray, dt: float):
        self.d, self.dt, self.n = d, dt, d.shape[1]

    def combine(self, w: np.ndarray) -> np.ndarray:
        return np.asarray(w, dtype=float) @ self.d

    def at(self, k: np.ndarray) -> np.ndarray:
        return self.d[:, np.asarray(k, dtype=int)]

    def jumps(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        d, dt = self.d, self.dt
        jump1 = d[1, :-2] + dt * d[2, :-2] + dt * dt / 2 * d[3, :-2] - d[1, 1:-1]
        jump2 = d[2, :-2] + dt * d[3, :-2] - d[2, 1:-1]
        return np.arange(1, self.n - 1), jump1, jump2

    def full(self) -> np.ndarray:
        return self.d

    def kernel_form(self, weights: np.ndarray):
        """The sums ``weights @ d`` at every sample as :func:`wrdyn.timedomain.kernel.hold_pass`
        takes them: one "step" per sample, its kernel the weights."""
        w = np.ascontiguousarray(weights, dtype=float)
        return np.ascontiguousarray(self.d[:, :-1].T), w[:, :, None].copy(), self.d[:, -1].copy(), w


class _Modes:
    """The sampled states, kept modally: ``x_k = sum_i w_i Re(W[:, i] q_ik)`` (``w_i`` 1 or 2).

    One first-order recursion per real mode and per conjugate pair (the pair's other half is
    the conjugate, so it adds ``2 Re``); ``q`` has one row per mode kept. With no safe modal form
    (``Phi`` defective or ill conditioned) the states ``x`` are kept instead (``q`` is None).
    """

    def __init__(self, Phi: np.ndarray, G: np.ndarray, eig, inp, x0: np.ndarray, rows: np.ndarray):
        """``rows`` (O, n + 4): each output's row of ``C`` and its direct weights of the four input
        derivatives; the outputs at the samples are ``self.y`` (O, N), in the same pass."""
        self.q = self.x = None
        kept = None if eig is None else kept_modes(eig[0])
        if kept is None:
            self.x = _scan(Phi, G @ inp.full(), x0)
            n = Phi.shape[0]
            self.y = np.stack(
                [c @ self.x + inp.combine(w) for c, w in zip(rows[:, :n], rows[:, n:], strict=True)]
            )
            return
        from .kernel import hold_pass  # numba: only on the routes that run it

        rec = modal_recursion(G, eig, kept, x0, rows)
        self.W = rec.W
        self.q, self.y = hold_pass(*inp.kernel_form(rec.weights), rec.lam, rec.q0, rec.cw)

    def states(self, k: np.ndarray) -> np.ndarray:
        """States at the samples ``k``, shape (m, n)."""
        if self.q is None:
            return self.x[:, k].T
        return (self.q[:, k].T @ self.W.T).real


def _scan(Phi: np.ndarray, u: np.ndarray, x0: np.ndarray) -> np.ndarray:
    """``x_{k+1} = Phi x_k + u_k`` (``u`` is (n, N)) by a vectorised doubling scan: (n, N)."""
    N = u.shape[1]
    acc = np.empty((Phi.shape[0], N))
    acc[:, 0], acc[:, 1:] = x0, u[:, :-1]
    P, shift = Phi.copy(), 1
    while shift < N:
        acc[:, shift:] = acc[:, shift:] + P @ acc[:, :-shift]
        P, shift = P @ P, shift * 2
    return acc


@dataclass(frozen=True, eq=False)  # holds arrays: compared by identity
class HoldResponse:
    """Exact response to a piecewise-cubic input on a uniform grid.

    Attributes
    ----------
    model : StateSpace
    dt : float
        Step [s].
    inputs : PolyInput or array input
        The input: its derivatives at the samples (right limits) [m, m/s, m/s^2, m/s^3].
    y : dict of int to ndarray
        The outputs computed (by output index), shape (N,) each: right limits at the samples
        (the last sample: its left limit).
    y_left : dict of int to ndarray
        Their left limits (the first sample: its right limit); equal to ``y`` for a C2 input.
    """

    model: StateSpace
    dt: float
    inputs: object
    y: dict
    y_left: dict
    _sampled: _Modes

    @property
    def n_samples(self) -> int:
        """Number of samples N."""
        return int(self.inputs.n)

    @cached_property
    def d(self) -> np.ndarray:
        """The input derivatives at every sample (right limits), shape (4, N) [m, m/s, m/s^2, m/s^3]."""
        return self.inputs.full()

    def states(self, k: np.ndarray) -> np.ndarray:
        """Exact states at the samples ``k``, shape (m, n)."""
        return self._sampled.states(np.asarray(k, dtype=int))

    @cached_property
    def _modal(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
        A, B = (
            np.ascontiguousarray(self.model.A, dtype=float),
            np.ascontiguousarray(self.model.B, dtype=float),
        )
        return _modal_of(A.tobytes(), B.tobytes(), A.shape[0])

    def _states(self, k: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Exact states at offsets ``tau`` [s] into steps ``k`` where ``A`` has no safe modal form
        (one matrix exponential per point), shape (m, n)."""
        d = self.inputs.at(k).T
        xk = self.states(k)
        F = _generator(self.model.A, self.model.B)
        X = scipy.linalg.expm(F[None] * tau[:, None, None])
        n = self.model.n_states
        return np.einsum("mij,mj->mi", X[:, :n, :n], xk) + np.einsum("mij,mj->mi", X[:, :n, n:], d)

    def output_at(self, k: np.ndarray, tau: np.ndarray, output: int) -> np.ndarray:
        """Exact output ``output`` at offsets ``tau`` in ``[0, dt]`` [s] into steps ``k``, shape (m,).

        ``tau = 0`` is the right limit at sample ``k``, ``tau = dt`` the left limit at ``k + 1``.
        """
        m = self.model
        k = np.asarray(k, dtype=int).reshape(-1)
        tau = np.asarray(tau, dtype=float).reshape(-1)
        if self._modal is not None:  # the peak search's evaluator, one point per step
            return self._local(k, output, 1)(tau[:, None])[:, 0]
        d0, d1, d2, d3 = self.inputs.at(k)
        t2 = tau * tau
        eta = d0 + tau * d1 + t2 / 2 * d2 + t2 * tau / 6 * d3
        deta = d1 + tau * d2 + t2 / 2 * d3
        out = self._states(k, tau) @ m.C[output] + m.D[output] * eta + m.E[output] * deta
        if m.has_curvature_term:
            out = out + m.F[output] * (d2 + tau * d3)
        return out

    def _local(self, k: np.ndarray, output: int, points: int):
        """``f(tau)``: the exact output ``output`` at offsets ``tau`` [s] into the steps ``k``, with
        a compiled ``f.search`` (:func:`wrdyn.timedomain.evaluator.local_evaluator`)."""
        return local_evaluator(self, k, output, points)

    def extreme(self, output: int, sign: float, c0: int, c1: int) -> tuple[float, int, float]:
        """Largest ``sign * output`` of the continuous response on the steps ``c0 .. c1 - 1``
        (:func:`wrdyn.timedomain.peaks.extreme`). Returns ``(value, step, offset [s])``."""
        return extreme(self, output, sign, c0, c1)


@lru_cache(maxsize=64)
def _modal_of(a: bytes, b: bytes, n: int):
    """``(lam, W, W^-1, W^-1 B)`` of ``A``, or None: cached, one per model (runs of a varying speed)."""
    try:
        lam, W, Winv = modes(np.frombuffer(a).reshape(n, n), what="A", cond_max=COND_MAX)
    except ValueError:
        return None
    return lam, W, Winv, Winv @ np.frombuffer(b)


def equilibrium(model: StateSpace, inp) -> np.ndarray:
    """The static equilibrium state for the input's first value (``A x = -B eta``)."""
    return np.linalg.solve(model.A, -model.B * inp.at([0])[0, 0])


def output_rows(model: StateSpace, which: tuple[int, ...]) -> np.ndarray:
    """(len(which), n + 4): each output's row of ``C`` and its direct weights of the four input
    derivatives ``(D, E, F, 0)`` (the solver's outputs at the samples)."""
    curv = model.has_curvature_term
    rows = [[*model.C[i], model.D[i], model.E[i], model.F[i] if curv else 0.0, 0.0] for i in which]
    return np.array(rows, dtype=float).reshape(len(which), model.n_states + ORDER)


def simulate_hold(
    model: StateSpace,
    dt: float,
    d: np.ndarray,
    x0: str | np.ndarray = "equilibrium",
    outputs: tuple[int, ...] | None = None,
    continuous: bool = False,
) -> HoldResponse:
    """Exact response of ``model`` to the piecewise-cubic input ``d`` (module docstring).

    Parameters
    ----------
    model : StateSpace
    dt : float
        Step [s], > 0.
    d : ndarray, shape (4, N), or PolyInput
        ``(eta, eta', eta'', eta''')`` at each sample, right limits [m, m/s, m/s^2, m/s^3]; the
        last column holds the left limit at the last sample. N >= 2.
    x0 : "equilibrium" or ndarray
        Initial state: the static equilibrium for ``eta = d[0, 0]`` (``A x = -B eta``), or given.
    outputs : tuple of int, optional
        Output indices to compute at the samples (default all).
    continuous : bool
        The input is C2 (its eta', eta'' do not jump): the left limits are the samples.

    Returns
    -------
    HoldResponse
    """
    if hasattr(d, "combine"):
        inp = d
        if not np.all(np.isfinite(inp.coef)):
            raise ValueError("the input polynomials must be finite")
    else:
        d = np.asarray(d, dtype=float)
        if d.ndim != 2 or d.shape[0] != ORDER or d.shape[1] < 2 or not np.all(np.isfinite(d)):
            raise ValueError("d must be finite, shape (4, N >= 2) [m, m/s, m/s^2, m/s^3]")
        inp = _ArrayInput(d, float(dt))
    if isinstance(x0, str):
        if x0 != "equilibrium":
            raise ValueError(f"x0 must be 'equilibrium' or an array, got {x0!r}")
        x0 = equilibrium(model, inp)
    A, B = np.ascontiguousarray(model.A, dtype=float), np.ascontiguousarray(model.B, dtype=float)
    Phi, G, eig = _discrete(A.tobytes(), B.tobytes(), A.shape[0], float(dt))
    which = tuple(range(model.C.shape[0])) if outputs is None else tuple(outputs)
    rows = output_rows(model, which)
    sampled = _Modes(Phi, G, eig, inp, np.asarray(x0, dtype=float), rows)
    if not continuous:  # the jumps of eta', eta'' (left minus right limit) at the inner samples
        k_jump, jump1, jump2 = inp.jumps()
    y, y_left = {}, {}
    for row, i in enumerate(which):
        yi = sampled.y[row]
        yl = yi
        if not continuous:
            yl = yi.copy()
            yl[k_jump] += model.E[i] * jump1 + (model.F[i] * jump2 if model.has_curvature_term else 0.0)
        y[i], y_left[i] = yi, yl
    return HoldResponse(model, float(dt), inp, y, y_left, sampled)
