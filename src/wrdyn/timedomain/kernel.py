"""Compiled loops of the measured route (numba): each replaces a chain of numpy passes over the
samples by one pass (issue 14 §7: the cost per chunk was numpy passes and per-call overhead).

Every function here is the one implementation of its step on the hot path:

* :func:`cubic_coefficients` -- the not-a-knot spline's polynomials (the tridiagonal solve as
  LAPACK's ``dgtsv`` eliminates without pivoting, then the coefficients), one pass;
* :func:`hold_pass` -- the exact modal recursion of :mod:`wrdyn.timedomain.hold`, the modal input
  products and the outputs at every computation sample in one loop;
* :func:`sos_filter` -- the 20 Hz low-pass (direct form II transposed, as ``scipy.signal.sosfilt``);
* :func:`candidates` -- the sampled local maxima within a margin of the best (the peak search);
* the exact output between samples (the peak search's evaluator) and its zoom passes:
  :mod:`wrdyn.timedomain.kernel_eval`;
* :func:`tails` -- the largest and smallest values for the exact percentiles, and
  :func:`sum_squares`, the sum of squares in sample order.

Compiled with ``@njit(cache=True)``: no ``fastmath`` (IEEE rounding, the same numbers on every
run), no ``parallel`` (one thread per task, as every assess task runs). The first call in a fresh
installation compiles (a few seconds, once); the machine code is cached in ``__pycache__`` beside
this file (or numba's user-wide cache where that is not writable) and loaded on later imports.
This module imports numba: it is imported only by the routes that use it (not at CLI start-up).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = [
    "candidates",
    "cubic_coefficients",
    "derivatives_at",
    "hold_pass",
    "sos_filter",
    "sum_squares",
    "tails",
]


@njit(cache=True)
def cubic_coefficients(v, h):  # pragma: no cover - compiled
    """``(c0, c1, c2, c3)`` of every grid step of the not-a-knot spline through ``v`` (n >= 4) on
    a uniform grid of step ``h`` [m]: shape (n - 1, 4) (:mod:`wrdyn.excitations.reconstruct`)."""
    n = v.size
    hh = h * h
    M = np.empty(n)
    M[1] = (v[0] - 2.0 * v[1] + v[2]) / hh
    M[n - 2] = (v[n - 3] - 2.0 * v[n - 2] + v[n - 1]) / hh
    if n > 5:  # rows i = 2 .. n-3: M_{i-1} + 4 M_i + M_{i+1} = 6 r_i, the ends known
        k = n - 4
        d = np.empty(k)
        b = np.empty(k)
        for j in range(k):
            i = j + 2
            b[j] = 6.0 * ((v[i - 1] - 2.0 * v[i] + v[i + 1]) / hh)
            d[j] = 4.0
        b[0] -= M[1]
        b[k - 1] -= M[n - 2]
        fact = 0.0
        fixed = False  # the diagonal reaches its fixed point (2 + sqrt 3) within ~20 rows: from
        for j in range(k - 1):  # there on the same division gives the same values, skipped
            if not fixed:  # dgtsv's elimination (no pivoting: diagonally dominant)
                fact = 1.0 / d[j]
                nxt = d[j + 1] - fact * 1.0
                fixed = nxt == d[j]
                d[j + 1] = nxt
            else:
                d[j + 1] = d[j]
            b[j + 1] = b[j + 1] - fact * b[j]
        b[k - 1] = b[k - 1] / d[k - 1]
        if k > 1:
            b[k - 2] = (b[k - 2] - 1.0 * b[k - 1]) / d[k - 2]
        for j in range(k - 3, -1, -1):
            b[j] = (b[j] - 1.0 * b[j + 1] - 0.0 * b[j + 2]) / d[j]
        for j in range(k):
            M[j + 2] = b[j]
    elif n == 5:
        M[2] = (6.0 * ((v[1] - 2.0 * v[2] + v[3]) / hh) - M[1] - M[3]) / 4.0
    M[0] = 2.0 * M[1] - M[2]
    M[n - 1] = 2.0 * M[n - 2] - M[n - 3]
    coef = np.empty((n - 1, 4))
    for i in range(n - 1):
        coef[i, 0] = v[i]
        coef[i, 1] = (v[i + 1] - v[i]) / h - h * (2.0 * M[i] + M[i + 1]) / 6.0
        coef[i, 2] = M[i] / 2.0
        coef[i, 3] = (M[i + 1] - M[i]) / (6.0 * h)
    return coef


@njit(cache=True)
def derivatives_at(coef, k, m, step, V):  # pragma: no cover - compiled
    """The input and its first three time derivatives at the samples ``k`` of the piecewise cubic
    ``coef`` (S, 4) on grid steps of ``step`` [m], ``m`` samples each, at ``V`` [m/s]: shape
    (4, len(k)), the operations of :func:`wrdyn.excitations.reconstruct.hold_samples` (the last
    step's polynomial beyond its end)."""
    out = np.empty((4, k.size))
    h = step / m
    V2 = V * V
    V3 = V2 * V
    for n in range(k.size):
        i = min(k[n] // m, coef.shape[0] - 1)
        u = (k[n] - i * m) * h
        c0, c1, c2, c3 = coef[i, 0], coef[i, 1], coef[i, 2], coef[i, 3]
        out[0, n] = c0 + u * (c1 + u * (c2 + u * c3))
        out[1, n] = V * (c1 + u * (2.0 * c2 + 3.0 * u * c3))
        out[2, n] = V2 * (2.0 * c2 + 6.0 * u * c3)
        out[3, n] = V3 * 6.0 * c3
    return out


@njit(cache=True)
def _last(last_coef, last_kern, r):  # pragma: no cover - compiled
    """``last_coef . last_kern[r]``: a weighted sum at the last sample."""
    c, w = last_coef, last_kern
    return ((c[0] * w[r, 0] + c[1] * w[r, 1]) + c[2] * w[r, 2]) + c[3] * w[r, 3]


@njit(cache=True)
def _mode_pass(coef, kern, last_coef, last_kern, i, lam, q0, cw, q, y):  # pragma: no cover - compiled
    """Mode ``i``'s recursion over every sample into ``q[i]``, adding its part to every output
    ``y`` (its kernel values gathered per substep first, its state in registers)."""
    S, m = coef.shape[0], kern.shape[2]
    kt = np.empty((m, 8))
    for j in range(m):
        for p in range(4):
            kt[j, p], kt[j, 4 + p] = kern[2 * i, p, j], kern[2 * i + 1, p, j]
    lr, li = lam[i].real, lam[i].imag
    a, b = q0[i].real, q0[i].imag
    for s in range(S):
        c0, c1, c2, c3 = coef[s, 0], coef[s, 1], coef[s, 2], coef[s, 3]
        for j in range(m):
            k = s * m + j
            vr = ((c0 * kt[j, 0] + c1 * kt[j, 1]) + c2 * kt[j, 2]) + c3 * kt[j, 3]
            vi = ((c0 * kt[j, 4] + c1 * kt[j, 5]) + c2 * kt[j, 6]) + c3 * kt[j, 7]
            q[i, k] = complex(a, b)
            for o in range(cw.shape[0]):
                y[o, k] += cw[o, i].real * a - cw[o, i].imag * b
            a, b = vr + (lr * a - li * b), vi + (lr * b + li * a)
    k = S * m  # the last sample: no step after it
    q[i, k] = complex(a, b)
    for o in range(cw.shape[0]):
        y[o, k] += cw[o, i].real * a - cw[o, i].imag * b


@njit(cache=True)
def hold_pass(coef, kern, last_coef, last_kern, lam, q0, cw):  # pragma: no cover - compiled
    """The modal recursion and the outputs at every sample.

    ``coef`` (S, 4) and ``kern`` (R, 4, m) give ``R`` weighted sums of the input derivatives at
    the ``m`` samples of each of the ``S`` steps, ``v_r = sum_p coef[s, p] kern[r, p, j]``
    (``last_*``: the last sample, (4,) and (R, 4)). Rows ``2i, 2i + 1`` are the real and imaginary
    parts of mode ``i``'s input (K = len(lam) modes), rows ``2K + o`` output ``o``'s direct terms.
    ``q_{k+1} = lam q_k + v_k`` from ``q0``; output ``o`` is ``v_{2K+o, k} + sum_i Re(cw[o, i] q_ik)``
    (summed in that order). One pass for the direct terms, then one per mode with its state in
    registers (the recursion is bound by the latency of its multiply-add chain).
    Returns ``(q (K, N), y (len(cw), N))``, ``N = S m + 1``.
    """
    S, m = coef.shape[0], kern.shape[2]
    K, n_out = lam.size, cw.shape[0]
    N = S * m + 1
    q = np.empty((K, N), dtype=np.complex128)
    y = np.empty((n_out, N))
    for o in range(n_out):  # the direct terms first
        r = 2 * K + o
        for j in range(m):
            w0, w1, w2, w3 = kern[r, 0, j], kern[r, 1, j], kern[r, 2, j], kern[r, 3, j]
            for s in range(S):
                y[o, s * m + j] = ((coef[s, 0] * w0 + coef[s, 1] * w1) + coef[s, 2] * w2) + coef[s, 3] * w3
        y[o, N - 1] = _last(last_coef, last_kern, r)
    for i in range(K):  # then each mode's recursion, adding its part of every output
        _mode_pass(coef, kern, last_coef, last_kern, i, lam, q0, cw, q, y)
    return q, y


@njit(cache=True)
def sos_filter(sos, x, zi):  # pragma: no cover - compiled
    """``scipy.signal.sosfilt(sos, x, zi=zi)[0]``: second-order sections in cascade, each in direct
    form II transposed, in the same operations. Two sections per pass, their states in registers
    (the second's recursion overlaps the first's: each is bound by its own latency chain)."""
    out = x.copy()
    n_sec = sos.shape[0]
    for s in range(0, n_sec, 2):
        b0, b1, b2, a1, a2 = sos[s, 0], sos[s, 1], sos[s, 2], sos[s, 4], sos[s, 5]
        z0, z1 = zi[s, 0], zi[s, 1]
        if s + 1 == n_sec:
            for k in range(out.size):
                u = out[k]
                yk = b0 * u + z0
                z0 = b1 * u - a1 * yk + z1
                z1 = b2 * u - a2 * yk
                out[k] = yk
            break
        c0, c1, c2, e1, e2 = sos[s + 1, 0], sos[s + 1, 1], sos[s + 1, 2], sos[s + 1, 4], sos[s + 1, 5]
        w0, w1 = zi[s + 1, 0], zi[s + 1, 1]
        for k in range(out.size):
            u = out[k]
            yk = b0 * u + z0
            z0 = b1 * u - a1 * yk + z1
            z1 = b2 * u - a2 * yk
            y2 = c0 * yk + w0
            w0 = c1 * yk - e1 * y2 + w1
            w1 = c2 * yk - e2 * y2
            out[k] = y2
    return out


@njit(cache=True)
def candidates(y, y_left, use_left, sign, lo, hi, margin):  # pragma: no cover - compiled
    """Sample indices in ``lo .. hi`` (inclusive) where ``f = sign * y`` (with ``use_left``:
    ``max(sign y, sign y_left)``) is within ``margin * |best|`` of its best there and a local
    maximum (``>=`` both neighbours); ``[argmax]`` (the first) where none is. Returns
    ``(indices, values f)``."""
    n = y.size
    best = -np.inf
    arg = lo
    for k in range(lo, hi + 1):
        f = sign * y[k]
        if use_left:
            f = max(f, sign * y_left[k])
        if f > best:
            best, arg = f, k
    floor = best - margin * abs(best)
    out = np.empty(hi - lo + 1, dtype=np.int64)
    val = np.empty(hi - lo + 1)
    c = 0
    for k in range(lo, hi + 1):
        f = sign * y[k]
        if use_left:
            f = max(f, sign * y_left[k])
        if f >= floor:
            left = -np.inf
            if k > 0:
                left = sign * y[k - 1]
                if use_left:
                    left = max(left, sign * y_left[k - 1])
            right = -np.inf
            if k < n - 1:
                right = sign * y[k + 1]
                if use_left:
                    right = max(right, sign * y_left[k + 1])
            if f >= left and f >= right:
                out[c], val[c] = k, f
                c += 1
    if c == 0:
        out[0], val[0] = arg, best
        c = 1
    return out[:c], val[:c]


@njit(cache=True)
def sum_squares(a):  # pragma: no cover - compiled
    """``sum a_i^2`` added one by one in order (the order of
    :func:`wrdyn.timedomain.kernel_pass.statistics_pass`, so both routes give one number)."""
    s = 0.0
    for i in range(a.size):
        s += a[i] * a[i]
    return s


@njit(cache=True)
def _sift_down(heap, i, k):  # pragma: no cover - compiled
    """Restore the min-heap ``heap[:k]`` below position ``i``."""
    while True:
        c = 2 * i + 1
        if c >= k:
            return
        if c + 1 < k and heap[c + 1] < heap[c]:
            c += 1
        if heap[c] >= heap[i]:
            return
        heap[i], heap[c] = heap[c], heap[i]
        i = c


@njit(cache=True)
def _heap_of(a, sign, k):  # pragma: no cover - compiled
    heap = np.empty(k)
    for i in range(k):
        heap[i] = sign * a[i]
    for i in range(k // 2 - 1, -1, -1):
        _sift_down(heap, i, k)
    return heap


@njit(cache=True)
def tails(a, k_top, k_bottom):  # pragma: no cover - compiled
    """``(the k_top largest values of a, the k_bottom smallest)``, each sorted ascending: one pass
    with two heaps of the best so far (a value enters only if it beats the heap's least).
    Exactly the values of ``np.sort(np.partition(a, n - k)[n - k:])`` and
    ``np.sort(np.partition(a, k - 1)[:k])``."""
    n = a.size
    kt, kb = max(0, min(k_top, n)), max(0, min(k_bottom, n))
    top = _heap_of(a, 1.0, kt)
    low = _heap_of(a, -1.0, kb)  # of -a: its least is the largest of the bottom values
    for i in range(min(kt, kb), n):
        f = a[i]
        if i >= kt and kt > 0 and f > top[0]:
            top[0] = f
            _sift_down(top, 0, kt)
        if i >= kb and kb > 0 and -f > low[0]:
            low[0] = -f
            _sift_down(low, 0, kb)
    return np.sort(top), -np.sort(low)[::-1]
