"""Compiled loops of a line speed that varies from grid step to grid step (numba): the
time-varying first-order recursions of :mod:`wrdyn.timedomain.varying`, each in one pass in
sample order with its per-step factors gathered in the loop (they were numpy passes over
sample-sized temporaries: the gathered kernels, the inputs, the repeated poles).

* :func:`first_order_pass` -- ``x_{k+1} = a_k x_k + u_k`` (complex);
* :func:`mode_passes` -- every kept mode of the solver: its input from the spatial derivatives
  and the kernel of the step's ``dt``, and its recursion;
* :func:`output_pass` -- an output at every sample from the modal states and the input's
  spatial derivatives at each step's speed;
* :func:`filter_passes` -- the 20 Hz low-pass's modes at each step's ``dt`` and their sum.

Compiled as :mod:`wrdyn.timedomain.kernel` is (``cache=True``, no ``fastmath``, one thread).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["filter_passes", "first_order_pass", "mode_passes", "output_pass"]


@njit(cache=True)
def _mul_add(ar, ai, sr, si, ur, ui):  # pragma: no cover - compiled
    """``a s + u`` in real parts, the complex product as Python's ``complex`` multiplies finite
    values (every recursion of this module takes its step from here)."""
    return (ar * sr - ai * si) + ur, (ar * si + ai * sr) + ui


@njit(cache=True)
def first_order_pass(a, u, x0):  # pragma: no cover - compiled
    """``x_{k+1} = a_k x_k + u_k`` for ``k = 0 .. K-1`` from ``x_0 = x0`` (complex): shape (K + 1,),
    one multiply-add per sample in sample order (:func:`_mul_add`)."""
    out = np.empty(u.size + 1, dtype=np.complex128)
    sr, si = x0.real, x0.imag
    out[0] = x0
    for k in range(u.size):
        sr, si = _mul_add(a[k].real, a[k].imag, sr, si, u[k].real, u[k].imag)
        out[k + 1] = complex(sr, si)
    return out


@njit(cache=True)
def mode_passes(s, kern, inv, poles, x0):  # pragma: no cover - compiled
    """The modal states ``q`` (M, S m + 1) of the time-varying recursion: sample ``k = j m + p`` of
    grid step ``j`` steps mode ``c`` by ``poles[inv[j], c]`` and adds
    ``sum_r s[r, j, p] kern[r, inv[j], c]`` (summed in ``r`` order); ``s`` (4, S, m) the spatial
    derivatives, ``kern`` (4, D, M) and ``poles`` (D, M) per distinct ``dt``, ``x0`` (M,) the start."""
    S, m = s.shape[1], s.shape[2]
    M = x0.size
    q = np.empty((M, S * m + 1), dtype=np.complex128)
    for c in range(M):
        sr, si = x0[c].real, x0[c].imag
        q[c, 0] = x0[c]
        for j in range(S):
            d = inv[j]
            ar, ai = poles[d, c].real, poles[d, c].imag
            k0, k1, k2, k3 = kern[0, d, c], kern[1, d, c], kern[2, d, c], kern[3, d, c]
            for p in range(m):
                s0, s1, s2, s3 = s[0, j, p], s[1, j, p], s[2, j, p], s[3, j, p]
                ur = ((s0 * k0.real + s1 * k1.real) + s2 * k2.real) + s3 * k3.real
                ui = ((s0 * k0.imag + s1 * k1.imag) + s2 * k2.imag) + s3 * k3.imag
                sr, si = _mul_add(ar, ai, sr, si, ur, ui)
                q[c, j * m + p + 1] = complex(sr, si)
    return q


@njit(cache=True)
def _output(cw, q, k, s0, s1, s2, Vj, D, E, F, curv):  # pragma: no cover - compiled
    """``Re(sum_c cw_c q_ck) + D s0 + (E V) s1 [+ ((F V) V) s2]`` at sample ``k`` (in that order)."""
    re = 0.0
    for c in range(cw.size):
        re += cw[c].real * q[c, k].real - cw[c].imag * q[c, k].imag
    y = (re + D * s0) + (E * Vj) * s1
    return y + ((F * Vj) * Vj) * s2 if curv else y


@njit(cache=True)
def output_pass(cw, q, s, last, V, V_last, D, E, F, curv):  # pragma: no cover - compiled
    """An output at every sample (right limits, :func:`_output`): sample ``k = j m + p`` reads
    ``s[:, j, p]`` (4, S, m) at ``V[j]`` [m/s], the last sample ``last`` (4,) at ``V_last``.
    Shape (S m + 1,)."""
    S, m = s.shape[1], s.shape[2]
    y = np.empty(S * m + 1)
    for j in range(S):
        for p in range(m):
            k = j * m + p
            y[k] = _output(cw, q, k, s[0, j, p], s[1, j, p], s[2, j, p], V[j], D, E, F, curv)
    y[S * m] = _output(cw, q, S * m, last[0], last[1], last[2], V_last, D, E, F, curv)
    return y


@njit(cache=True)
def filter_passes(mu, nu, index, total, xi0, cm):  # pragma: no cover - compiled
    """``y_k = sum_c Re(cm_c xi_ck)`` (summed in ``c`` order from 0) of the recursions
    ``xi_c,k+1 = mu[index[k], c] xi_ck + nu[index[k], c] total[k]`` from ``xi0[c]``: shape
    (K + 1,) for ``total`` (K,)."""
    K, M = total.size, xi0.size
    y = np.zeros(K + 1)
    for c in range(M):
        xr, xi = xi0[c].real, xi0[c].imag
        cr, ci = cm[c].real, cm[c].imag
        y[0] += cr * xr - ci * xi
        for k in range(K):
            d = index[k]
            ur, ui = nu[d, c].real * total[k], nu[d, c].imag * total[k]
            xr, xi = _mul_add(mu[d, c].real, mu[d, c].imag, xr, xi, ur, ui)
            y[k + 1] += cr * xr - ci * xi
    return y
