"""The lead-in rule: how long the start-up mismatch of solver + 20 Hz filter takes to forget itself.

A run (a section, or a chunk's warm-up) starts at static equilibrium at its first value, and the
low-pass at the steady state of its first force. The true state differs by ``e0``: the model's
**dynamic** state (its state minus the static equilibrium of the current irregularity) and the
filter's dynamic state. That mismatch decays as the free response of the discrete cascade
``e_{k+1} = M e_k``, ``M = [[Phi, 0], [Bf c, Af]]`` (``c`` the force row of ``C``, ``(Af, Bf, Cf,
Df)`` the filter), and the reported outputs err by ``c_out e_k``: the force (``c_out = [c, 0]``)
and the filtered force (``[Df c, Cf]``).

**Scale of the states (physical).** The dynamic state obeys ``x_d' = A x_d + A^-1 B eta'``
exactly, so its size is that of the stationary response to the track slope. Each state ``j`` is
measured in its stationary standard deviation ``sigma_j`` under a reference track whose slope
``eta'`` is white at every wheel, independently (displacement PSD proportional to ``1/Omega^2``,
the mid-band form of the standard track spectra): ``A S + S A^T + G G^T = 0``, ``G = A^-1 B``;
the filter's states by the discrete Lyapunov equation of the cascade driven by that sampled
process. The **force scale** of a mismatch is ``F0 = sigma_F max_j |e0_j| / sigma_j``, with
``sigma_F = sqrt(c S c^T)`` the stationary size of the force that the states carry: a mismatch
whose every state is within ``r`` of its stationary size has the force scale ``r sigma_F``.

**Bound (output-weighted, modal).** With ``M = V diag(lam) W`` (``W = V^-1``)::

    |c_out e_N| <= F0 / sigma_F * sum_i |c_out v_i| (sum_j |w_ij| sigma_j) |lam_i|^N

for every ``e0`` of force scale ``F0``. The lead-in is the smallest ``N`` at which this is
``<= tol F0`` for both outputs. Modes that the outputs hardly see (the car body's slow, lightly
damped modes in the wheel-rail force) count by how much force they carry, not by the
conditioning of the whole eigenbasis (the former rule ``cond(V) rho^N``, states scaled by
``|c|`` and by 1 where ``c = 0``). The eigenproblem is solved in coordinates balanced by
:func:`scipy.linalg.matrix_balance` and then by the ``sigma_j``; the bound does not depend on
the coordinates, only its rounding does (tests/test_lead_in.py checks it against the exact
worst case over the box, by iterating ``M``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .butterworth import controllable_form, sections_tf
from .discretise import discretise
from .statespace import StateSpace

__all__ = ["Cascade", "cascade", "lead_in_steps"]


@dataclass(frozen=True, eq=False)
class Cascade:
    """The free response of solver + filter and its physical scale (module docstring).

    Attributes: ``M`` (n + nf, n + nf) the transition matrix; ``rows`` (2, n + nf) the force and
    the filtered force; ``sigma`` the stationary size of every state (state units);
    ``force_scale`` ``sigma_F`` [N]; ``amplitudes`` (2, n + nf) and ``rates`` (n + nf,) the
    terms of the bound per mode (``amplitudes[o, i] * rates[i] ** N``, relative to ``F0``).
    """

    M: np.ndarray
    rows: np.ndarray
    sigma: np.ndarray
    force_scale: float
    amplitudes: np.ndarray
    rates: np.ndarray

    def bound(self, steps: int) -> float:
        """The larger of the two outputs' bounds after ``steps`` steps, relative to ``F0`` [1]."""
        with np.errstate(under="ignore"):
            return float(np.max(self.amplitudes @ self.rates ** int(steps)))


def _balanced_modes(M: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(lam, V, W)`` with ``M = V diag(lam) W``, the eigenproblem solved on the balanced matrix."""
    Mb, (t, _) = scipy.linalg.matrix_balance(M, permute=False, separate=True)
    lam, Vb = np.linalg.eig(Mb)
    if not np.all(np.isfinite(Vb)):
        raise ValueError("the solver and filter cascade has no eigenbasis: chunks cannot be joined")
    return lam, t[:, None] * Vb, np.linalg.inv(Vb) / t[None, :]


def _lyapunov(lam, V, W, Q, continuous: bool) -> np.ndarray:
    """The stationary covariance of ``x' = A x + w`` (``continuous``) or ``x+ = M x + w``, cov(w) = Q."""
    Y = W @ Q @ W.conj().T
    lc = lam.conj()[None, :]
    den = -(lam[:, None] + lc) if continuous else 1.0 - lam[:, None] * lc
    return (V @ (Y / den) @ V.conj().T).real


def _filter_ss(sos: np.ndarray):
    """The low-pass as one system, the realisation of ``scipy.signal.zpk2ss(*sos2zpk(sos))``."""
    Af, Bf, Cf, Df = controllable_form(*sections_tf(sos))
    return Af, Bf[:, 0], Cf[0], float(Df[0, 0])


def cascade(ss: StateSpace, dt: float, sos: np.ndarray, inputs: np.ndarray | None = None) -> Cascade:
    """The cascade of ``ss`` discretised at ``dt`` [s] and the low-pass ``sos``, with its scale.

    ``inputs`` (n, w): the input columns whose slopes drive the reference track (every wheel's
    ``B``; default ``ss.B``).
    """
    A = np.asarray(ss.A, dtype=float)
    n = A.shape[0]
    G = np.linalg.solve(A, np.asarray(ss.B if inputs is None else inputs, dtype=float).reshape(n, -1))
    la, Va, Wa = _balanced_modes(A)
    if not np.max(la.real) < 0.0:
        raise ValueError("the solver and filter cascade does not decay: chunks cannot be joined")
    S = _lyapunov(la, Va, Wa, G @ G.T, continuous=True)
    Phi = discretise(ss, dt).Phi
    Af, Bf, Cf, Df = _filter_ss(sos)
    nf = Af.shape[0]
    c = ss.C[ss.output_index(ss.force_output)]
    M = np.zeros((n + nf, n + nf))
    M[:n, :n], M[n:, :n], M[n:, n:] = Phi, np.outer(Bf, c), Af
    rows = np.zeros((2, n + nf))
    rows[0, :n], rows[1, :n], rows[1, n:] = c, Df * c, Cf
    Q = np.zeros_like(M)
    Q[:n, :n] = S - Phi @ S @ Phi.T  # the one-step innovation of the sampled dynamic state
    lam, V, W = _balanced_modes(M)
    Z = _lyapunov(lam, V, W, Q, continuous=False)
    sigma = np.sqrt(np.maximum(np.diag(Z), 0.0))
    sigma[:n] = np.sqrt(np.maximum(np.diag(S), 0.0))  # the continuous Lyapunov's, more accurate
    force_scale = math.sqrt(max(float(c @ S @ c), 0.0))
    if not force_scale > 0.0:
        raise ValueError("the track does not excite the wheel-rail force: no lead-in can be set")
    # the modes again in the physical coordinates (unit stationary size): better conditioned
    unit = np.where(sigma > 0.0, sigma, 1.0)
    lam, Vs, Ws = _balanced_modes(M * unit[None, :] / unit[:, None])
    amps = np.abs((rows * unit[None, :]) @ Vs) * (np.abs(Ws) @ (sigma / unit))[None, :] / force_scale
    return Cascade(M, rows, sigma, force_scale, amps, np.abs(lam))


def lead_in_steps(
    ss: StateSpace, dt: float, sos: np.ndarray, tol: float, inputs: np.ndarray | None = None
) -> int:
    """The smallest number of computation steps after which the bound is ``<= tol`` (module docstring)."""
    casc = cascade(ss, dt, sos, inputs)
    live = np.any(casc.amplitudes > 0.0, axis=0)
    if not np.all(casc.rates[live] < 1.0):
        raise ValueError("the solver and filter cascade does not decay: chunks cannot be joined")
    if casc.bound(1) <= tol:
        return 1
    amps, r = casc.amplitudes[:, live], casc.rates[live]
    # each term alone must reach tol (lower end); every term below tol / terms reaches it (upper)
    with np.errstate(divide="ignore"):
        per = np.log(np.maximum(amps, 1e-300)) / -np.log(r)
    lo = max(1, math.floor(float(np.max(per + math.log(1.0 / tol) / -np.log(r)))))
    hi = math.ceil(float(np.max(per + math.log(r.size / tol) / -np.log(r)))) + 1
    lo = min(lo, hi)
    while casc.bound(lo) <= tol and lo > 1:  # guard: lo must not meet the bound
        lo = max(1, lo // 2)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if casc.bound(mid) <= tol:
            hi = mid
        else:
            lo = mid
    return hi
