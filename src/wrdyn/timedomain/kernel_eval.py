"""Compiled loops of the peak search's exact evaluator (numba): the output of an exact response
between its samples, from the states and input derivatives at the step starts and the modes of
``A`` (:mod:`wrdyn.timedomain.hold`), and the zoom passes of the search on it.

* :func:`local_output` -- the exact output at offsets into given steps; :func:`evaluate` the same
  with the factors of shared offsets given (:func:`shared_factors`, cached per run by the caller);
* :func:`zoom` -- the peak search's refinement passes (:func:`wrdyn.timedomain.peaks.extreme`).

The exponential factors ``exp(lam ta)`` and ``ta^j phi_j(lam ta) beta`` of a step's own offsets are
computed four at a time (phi_4's series in lockstep: the same operations per point). Compiled as
:mod:`wrdyn.timedomain.kernel` is (``cache=True``, no ``fastmath``, one thread).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["evaluate", "local_output", "shared_factors", "zoom"]

_SERIES = np.array([1.0 / math.factorial(i + 4) for i in range(18)])  # phi_4's Taylor coefficients


@njit(cache=True)
def _phis(z, series):  # pragma: no cover - compiled
    """``phi_1..phi_4(z)`` as :func:`wrdyn.timedomain.hold._phi` for one complex ``z``."""
    if abs(z) < 1.0:
        p4 = series[series.size - 1] + 0j
        for i in range(series.size - 2, -1, -1):
            p4 = p4 * z + series[i]
        p3 = 1.0 / 6.0 + z * p4
        p2 = 0.5 + z * p3
        return 1.0 + z * p2, p2, p3, p4
    a = math.sin(z.imag / 2.0)  # numpy's complex expm1
    e1 = complex(math.expm1(z.real) * math.cos(z.imag) - 2.0 * a * a, math.exp(z.real) * math.sin(z.imag))
    p1 = e1 / z
    p2 = (p1 - 1.0) / z
    p3 = (p2 - 1.0 / 2.0) / z
    p4 = (p3 - 1.0 / 6.0) / z
    return p1, p2, p3, p4


@njit(cache=True)
def _factors(lam, beta, ta, ez, fac):  # pragma: no cover - compiled
    """``exp(lam ta)`` and ``ta^(j+1) phi_(j+1)(lam ta) beta`` of every mode, into ``ez``, ``fac``."""
    for i in range(lam.size):
        z = lam[i] * ta
        p = _phis(z, _SERIES)
        ez[i] = np.exp(z)
        for j in range(4):
            fac[i, j] = math.pow(ta, j + 1.0) * p[j] * beta[i]


@njit(cache=True)
def _series4(z0, z1, z2, z3, series):  # pragma: no cover - compiled
    """phi_4's series (:func:`_phis`) at four points in lockstep: the same operations per point,
    four independent chains at once (one alone is bound by its multiply-add latency)."""
    c = series[series.size - 1] + 0j
    a0 = a1 = a2 = a3 = c
    for i in range(series.size - 2, -1, -1):
        si = series[i]
        a0 = a0 * z0 + si
        a1 = a1 * z1 + si
        a2 = a2 * z2 + si
        a3 = a3 * z3 + si
    return a0, a1, a2, a3


@njit(cache=True)
def _conjugate_of_previous(lam, i):  # pragma: no cover - compiled
    """Mode ``i`` is the complex conjugate of mode ``i - 1`` (a pair of ``np.linalg.eig``)."""
    return i > 0 and lam[i].imag != 0.0 and lam[i].real == lam[i - 1].real and lam[i].imag == -lam[i - 1].imag


@njit(cache=True)
def _factors_row(lam, beta, taus, ez, fac):  # pragma: no cover - compiled
    """:func:`_factors` of every offset ``taus`` (T,) into ``ez`` (T, K), ``fac`` (T, K, 4): the
    same numbers, the series of four small ``lam ta`` evaluated in lockstep (:func:`_series4`).

    The second mode of a conjugate pair takes the conjugates of the first's ``exp`` and phis:
    every operation on them (products, sums, the division, ``exp``, and ``sin`` and ``cos``,
    which the C library computes as exactly odd and even) gives the conjugate of its result on
    the conjugates, so these are the numbers it would compute (tested bit for bit against the
    one-point factors). The powers of each offset are computed once for all modes."""
    T = taus.size
    T4 = T - T % 4
    ph = np.empty((T, 4), dtype=np.complex128)  # the phis of the current mode at every offset
    pw = np.empty((T, 4))
    for t in range(T):
        ta = taus[t]
        pw[t, 0], pw[t, 1] = math.pow(ta, 1.0), math.pow(ta, 2.0)
        pw[t, 2], pw[t, 3] = math.pow(ta, 3.0), math.pow(ta, 4.0)
    for i in range(lam.size):
        if _conjugate_of_previous(lam, i):
            for t in range(T):
                ez[t, i] = np.conj(ez[t, i - 1])
                for j in range(4):
                    ph[t, j] = np.conj(ph[t, j])
        else:
            t = 0
            while t < T4:
                z0, z1, z2, z3 = (
                    lam[i] * taus[t],
                    lam[i] * taus[t + 1],
                    lam[i] * taus[t + 2],
                    lam[i] * taus[t + 3],
                )
                if abs(z0) < 1.0 and abs(z1) < 1.0 and abs(z2) < 1.0 and abs(z3) < 1.0:
                    q = _series4(z0, z1, z2, z3, _SERIES)
                    zs = (z0, z1, z2, z3)
                    for u in range(4):
                        z, p4 = zs[u], q[u]
                        p3 = 1.0 / 6.0 + z * p4  # as _phis from its series on
                        p2 = 0.5 + z * p3
                        ph[t + u, 0], ph[t + u, 1], ph[t + u, 2], ph[t + u, 3] = 1.0 + z * p2, p2, p3, p4
                else:
                    for u in range(4):
                        p = _phis(lam[i] * taus[t + u], _SERIES)
                        ph[t + u, 0], ph[t + u, 1], ph[t + u, 2], ph[t + u, 3] = p[0], p[1], p[2], p[3]
                t += 4
            for t in range(T4, T):  # the last few one by one
                p = _phis(lam[i] * taus[t], _SERIES)
                ph[t, 0], ph[t, 1], ph[t, 2], ph[t, 3] = p[0], p[1], p[2], p[3]
            for t in range(T):
                ez[t, i] = np.exp(lam[i] * taus[t])
        for t in range(T):  # as _factors: the power, the phi, then beta
            for j in range(4):
                fac[t, i, j] = pw[t, j] * ph[t, j] * beta[i]


@njit(cache=True)
def shared_factors(lam, beta, taus):  # pragma: no cover - compiled
    """``(ez (T, K), fac (T, K, 4))``: the exponential factors of the offsets ``taus`` (T,) [s]
    that :func:`local_output` computes for offsets shared by every step (the same operations)."""
    T, K = taus.size, lam.size
    ez = np.empty((T, K), dtype=np.complex128)
    fac = np.empty((T, K, 4), dtype=np.complex128)
    _factors_row(lam, beta, taus, ez, fac)
    return ez, fac


@njit(cache=True)
def local_output(lam, W, Winv, beta, c, direct, xk, d, tau, shared):  # pragma: no cover - compiled
    """The exact output at offsets ``tau`` (S, T) [s] into S steps: ``xk`` (S, n) the states at
    the step starts, ``d`` (4, S) the input derivatives there, ``(lam, W, Winv, beta)`` the modes
    of ``A`` (:func:`wrdyn.timedomain.hold._modal_of`), ``c`` the output's row of ``C`` and
    ``direct`` its ``(D, E, F)``. ``shared``: every step has the offsets of ``tau[0]`` (their
    factors computed once: :func:`shared_factors`). Returns (S, T)."""
    T, K = tau.shape[1], lam.size
    if shared:
        ez, fac = shared_factors(lam, beta, tau[0])
    else:  # scratch: each point's factors in turn
        ez = np.empty((T, K), dtype=np.complex128)
        fac = np.empty((T, K, 4), dtype=np.complex128)
    return evaluate(lam, W, Winv, beta, c, direct, xk, d, tau, ez, fac, shared)


@njit(cache=True)
def evaluate(lam, W, Winv, beta, c, direct, xk, d, tau, ez, fac, shared):  # pragma: no cover - compiled
    """:func:`local_output` with the factors ``ez``, ``fac`` of shared offsets given (``shared``),
    or as scratch for each point's own."""
    S, T = tau.shape
    n, K = W.shape
    out = np.empty((S, T))
    xq = np.empty(K, dtype=np.complex128)
    q = np.empty(K, dtype=np.complex128)
    for s in range(S):
        for i in range(K):
            acc = 0j
            for j in range(n):
                acc += xk[s, j] * Winv[i, j]
            xq[i] = acc
        d0, d1, d2, d3 = d[0, s], d[1, s], d[2, s], d[3, s]
        if not shared:  # this step's own offsets: their factors first, four at a time
            _factors_row(lam, beta, tau[s], ez, fac)
        for t in range(T):
            ta = tau[s, t]
            for i in range(K):
                qi = ez[t, i] * xq[i]
                for r in range(4):
                    qi = qi + fac[t, i, r] * d[r, s]
                q[i] = qi
            x = 0.0
            for j in range(n):
                acc = 0j
                for i in range(K):
                    acc += q[i] * W[j, i]
                x += acc.real * c[j]
            t2 = ta * ta
            eta = d0 + ta * d1 + t2 / 2.0 * d2 + t2 * ta / 6.0 * d3
            deta = d1 + ta * d2 + t2 / 2.0 * d3
            val = x + direct[0] * eta + direct[1] * deta
            if direct[2] != 0.0:
                val = val + direct[2] * (d2 + ta * d3)
            out[s, t] = val
    return out


@njit(cache=True)
def zoom(
    lam, W, Winv, beta, c, direct, xk, d, t_near, v_near, half, top, sign, offsets, passes
):  # pragma: no cover
    """The zoom passes of :func:`wrdyn.timedomain.peaks.extreme` on the modal evaluator
    (:func:`local_output`): each pass evaluates ``sign *`` the output at ``t + half * offsets``
    (clipped to ``[0, top]``) around each candidate's best offset ``t``, keeps a strictly better
    point (the first of equal ones), then narrows ``half`` 8-fold. Returns ``(t, value)``."""
    S, T = t_near.size, offsets.size
    t_near, v_near, half = t_near.copy(), v_near.copy(), half.copy()
    grid = np.empty((S, T))
    for _ in range(passes):
        for s in range(S):
            for t in range(T):
                grid[s, t] = min(max(t_near[s] + half[s] * offsets[t], 0.0), top[s])
        vals = local_output(lam, W, Winv, beta, c, direct, xk, d, grid, False)
        for s in range(S):
            jj = 0
            for t in range(1, T):
                if sign * vals[s, t] > sign * vals[s, jj]:
                    jj = t
            if sign * vals[s, jj] > v_near[s]:
                t_near[s], v_near[s] = grid[s, jj], sign * vals[s, jj]
            half[s] = half[s] / 8.0
    return t_near, v_near
