"""Exact first-order-hold discretisation of a :class:`StateSpace`, and the propagation of its recursion.

Discretisation
--------------
On a uniform grid ``t_k = t_0 + k dt`` the input is taken piecewise linear between samples
(first-order hold, FOH).  On segment ``k`` with ``tau in [0, dt]``, ``eta = eta_k + s_k tau``,
``s_k = (eta_{k+1} - eta_k)/dt``, the exact solution is::

    x(t_k + tau) = Phi(tau) x_k + G0(tau) eta_k + Gs(tau) s_k

where ``Phi(tau) = exp(A tau)``, ``G0(tau) = int_0^tau exp(A r) dr B`` and
``Gs(tau) = int_0^tau exp(A (tau - r)) B r dr``.  All three come from ONE matrix exponential of
the augmented generator of ``[x, eta, s]`` (``x' = A x + B eta``, ``eta' = s``, ``s' = 0``)::

    expm([[A, B, 0],      [[Phi(tau), G0(tau), Gs(tau)],
          [0, 0, 1],  tau) = [0,        1,       tau    ],
          [0, 0, 0]]         [0,        0,       1      ]]

With ``Gamma0 = G0(dt)`` and ``Gamma1 = Gs(dt)/dt`` the exact step is
``x_{k+1} = Phi x_k + Gamma0 eta_k + Gamma1 (eta_{k+1} - eta_k)``.  The FOH is therefore exact
for a piecewise-linear input whose kinks lie on samples; for a smooth input the only error is
the linear interpolation error of the input, O(dt^2).

The recursion is applied without a Python loop: with ``xi_k = x_k - Gamma1 eta_k``,
``xi_{k+1} = Phi xi_k + (Phi Gamma1 + Gamma0 - Gamma1) eta_k``; ``Phi`` is diagonalised and each
mode is a first-order recursion run by :func:`scipy.signal.lfilter` (``method="modal"``).  When
``Phi`` is defective or its eigenvectors are ill conditioned, a vectorised doubling scan
(Hillis-Steele prefix, O(N log N n^2)) is used instead (``method="scan"``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..validation import positive
from .statespace import StateSpace
from .steps import COND_MAX, modes

__all__ = ["Discretisation", "discretise", "foh_blocks"]


def foh_blocks(A: np.ndarray, B: np.ndarray, tau: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact FOH blocks over a time ``tau`` [s] from one augmented matrix exponential.

    Returns ``(Phi, G0, Gs)`` with ``x(tau) = Phi x(0) + G0 eta(0) + Gs s`` for the input
    ``eta(t) = eta(0) + s t`` (``s`` in m/s).
    """
    n = A.shape[0]
    F = np.zeros((n + 2, n + 2))
    F[:n, :n] = A
    F[:n, n] = B
    F[n, n + 1] = 1.0
    X = scipy.linalg.expm(F * tau)
    return X[:n, :n], X[:n, n].copy(), X[:n, n + 1].copy()


@dataclass(frozen=True)
class Discretisation:
    """Exact FOH discretisation of a :class:`StateSpace` on the step ``dt`` [s].

    ``x_{k+1} = Phi x_k + Gamma0 eta_k + Gamma1 (eta_{k+1} - eta_k)``.

    Attributes
    ----------
    model : StateSpace
    dt : float
        Time step [s].
    Phi : ndarray, shape (n, n)
        ``exp(A dt)``.
    Gamma0 : ndarray, shape (n,)
        Response to a held input ``eta_k`` over one step.
    Gamma1 : ndarray, shape (n,)
        Response to the increment ``eta_{k+1} - eta_k`` ramped over one step.
    """

    model: StateSpace
    dt: float
    Phi: np.ndarray
    Gamma0: np.ndarray
    Gamma1: np.ndarray


def discretise(model: StateSpace, dt: float) -> Discretisation:
    """Exact FOH discretisation of ``model`` with time step ``dt`` [s] (see module docstring)."""
    dt = float(positive(dt, "dt"))
    Phi, G0, Gs = foh_blocks(model.A, model.B, dt)
    return Discretisation(model, dt, Phi, G0, Gs / dt)


def _propagate_modal(Phi: np.ndarray, b: np.ndarray, eta: np.ndarray, xi0: np.ndarray) -> np.ndarray | None:
    """``xi_{k+1} = Phi xi_k + b eta_k`` by modal lfilter, shape (n, N); None if not diagonalisable.

    Phi, b, xi0 are real, so the modal sequences of a conjugate pair are conjugate: one complex
    first-order filter per pair (contributing ``2 Re``) and one real filter per real mode.
    """
    import scipy.signal  # here: the measured route (and the CLI's start-up) never pays for it

    try:
        lam, V, Vinv = modes(Phi, what="Phi", cond_max=COND_MAX)
    except ValueError:
        return None
    bm = Vinv @ b
    q0 = Vinv @ xi0
    tol = 1e-12 * max(1.0, float(np.max(np.abs(lam))))
    upper, real = lam.imag > tol, np.abs(lam.imag) <= tol
    if 2 * upper.sum() + real.sum() != lam.size:
        return None
    # The outer products go into two buffers allocated once: a new (n, N) temporary per mode cost
    # more than the filters (page faults; 17 s of 40 for the 18 states of vertical_vehicle over
    # 1.6e6 samples). The same operations in the same order, so the same numbers bit for bit.
    out = np.zeros((lam.size, eta.size))
    t1, t2 = np.empty_like(out), np.empty_like(out)
    for i in np.flatnonzero(real):
        q = scipy.signal.lfilter([0.0, bm[i].real], [1.0, -lam[i].real], eta, zi=[q0[i].real])[0]
        out += np.multiply.outer(V[:, i].real, q, out=t1)
    for i in np.flatnonzero(upper):
        q = scipy.signal.lfilter([0.0, bm[i]], [1.0, -lam[i]], eta, zi=[q0[i]])[0]
        vr, vi = 2.0 * V[:, i].real, 2.0 * V[:, i].imag
        np.multiply.outer(vr, q.real, out=t1)
        out += np.subtract(t1, np.multiply.outer(vi, q.imag, out=t2), out=t1)
    return out


def _propagate_scan(Phi: np.ndarray, b: np.ndarray, eta: np.ndarray, xi0: np.ndarray) -> np.ndarray:
    """``xi_{k+1} = Phi xi_k + b eta_k`` by a vectorised doubling (prefix) scan, shape (n, N)."""
    N = eta.size
    acc = np.empty((Phi.shape[0], N))
    acc[:, 0] = xi0
    acc[:, 1:] = np.outer(b, eta[:-1])
    P = Phi.copy()
    shift = 1
    while shift < N:
        acc[:, shift:] = acc[:, shift:] + P @ acc[:, :-shift]
        P = P @ P
        shift *= 2
    return acc
