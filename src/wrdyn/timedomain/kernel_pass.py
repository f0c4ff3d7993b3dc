"""Compiled loops of a chunk's statistics in one pass (numba): the exact modal recursion, the
force, its 20 Hz low-pass and every statistic a chunk keeps, in ONE loop over the computation
samples, with nothing stored per sample (issue 14 §7: the separate passes of
:mod:`wrdyn.timedomain.kernel` over stored arrays cost three times the recursion itself).

* :func:`statistics_pass` -- the loop: the same floating-point operations in the same order as
  :func:`~wrdyn.timedomain.kernel.hold_pass` followed by
  :func:`~wrdyn.timedomain.kernel.sos_filter`, so the force and the filtered force are those
  numbers bit for bit; on them the sum of squares, the candidate peaks of both signs (the rule of
  :func:`~wrdyn.timedomain.kernel.candidates`) and the percentile tails (the values of
  :func:`~wrdyn.timedomain.kernel.tails`). The modal states are kept at the grid-step starts only;
* :func:`modal_states` -- the states at given samples, stepped from those starts with the same
  operations (bit for bit the states the full recursion stores);
* :func:`search` -- the peak search after its candidates (the 65-point scan, the choice of the
  best steps, the zoom, the final pick) in one call, as :func:`wrdyn.timedomain.peaks.extreme`.

Compiled as :mod:`wrdyn.timedomain.kernel` is (``cache=True``, no ``fastmath``, one thread).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .kernel import _last, _sift_down
from .kernel_eval import evaluate, local_output, zoom

__all__ = ["modal_states", "search", "statistics_pass"]


@njit(cache=True)
def _heapify(heap, k):  # pragma: no cover - compiled
    for i in range(k // 2 - 1, -1, -1):
        _sift_down(heap, i, k)


@njit(cache=True)
def _enter(heap, k, n, v):  # pragma: no cover - compiled
    """Put ``v`` into the min-heap of the ``k`` largest values seen (``n`` held so far): filled
    first, then heapified, then ``v`` replaces the least. Returns ``(the threshold a later value
    must beat, n)``: ``-inf`` while filling, then the heap's least."""
    if n < k:
        heap[n] = v
        n += 1
        if n < k:
            return -np.inf, n
        _heapify(heap, k)
        return heap[0], n
    heap[0] = v
    _sift_down(heap, 0, k)
    return heap[0], n


@njit(cache=True)
def _range(a, i, n):  # pragma: no cover - compiled
    """``(max, min)`` of ``a[i : i + n]``."""
    hi = lo = a[i]
    for t in range(i + 1, i + n):  # selects, not branches (random data mispredicts them)
        v = a[t]
        hi = v if v > hi else hi
        lo = v if v < lo else lo
    return hi, lo


@njit(cache=True)
def _add_squares(s, a, i, n):  # pragma: no cover - compiled
    """``s`` plus ``a[i]^2``, ..., ``a[i + n - 1]^2``, one by one in order (as
    :func:`wrdyn.timedomain.kernel.sum_squares`: one summation order for both routes)."""
    for t in range(i, i + n):
        s += a[t] * a[t]
    return s


@njit(cache=True)
def _gathered(kern, K):  # pragma: no cover - compiled
    """``kt[j, 4 r + p] = kern[r, p, j]`` for the rows of the K modes and the one output."""
    R, m = 2 * K + 1, kern.shape[2]
    kt = np.empty((m, 4 * R))
    for j in range(m):
        for r in range(R):
            for p in range(4):
                kt[j, 4 * r + p] = kern[r, p, j]
    return kt


@njit(cache=True)
def _kept(cand, vals, count, best, margin):  # pragma: no cover - compiled
    """The candidates within ``margin * |best|`` of ``best`` (in order), or none."""
    floor = best - margin * abs(best)
    c = 0
    for i in range(count):
        if vals[i] >= floor:
            cand[c], vals[c] = cand[i], vals[i]
            c += 1
    return c


@njit(cache=True)
def statistics_pass(
    coef,
    kern,
    last_coef,
    last_kern,
    lam,
    q0,
    cw,
    sos,
    zi_unit,
    lo,
    hi,
    t0,
    t1,
    margin,
    k_top,
    k_bottom,
    ws_q,
):  # pragma: no cover - compiled
    """The exact response's force and its statistics in one pass (module docstring).

    ``coef .. cw`` as :func:`~wrdyn.timedomain.kernel.hold_pass` takes them, for ONE output (the
    force: ``kern`` rows ``2K + 0``, ``cw`` row 0); ``sos`` two second-order sections started at
    ``zi_unit`` times the first force. Candidates of the maximum and of the minimum among the
    samples ``lo .. hi`` (inclusive); the sum of squares and the ``k_top`` largest / ``k_bottom``
    smallest filtered values over the samples ``t0 .. t1 - 1``.

    ``ws_q`` (>= K (S + 1),) complex is the caller's scratch for the states, kept between calls so
    that a chunk does not map and fault fresh memory for them (:func:`wrdyn.timedomain.onepass`).
    The candidates' buffers are sample-sized but only their used part is ever touched.

    Returns ``(q at the grid-step starts (K, S + 1): a view of ws_q, sum of squares, (indices,
    values) of the maximum's candidates, of the minimum's (values of -force), tails top, tails
    bottom)``.
    """
    S, m = coef.shape[0], kern.shape[2]
    K = lam.size
    N = S * m + 1
    kt = _gathered(kern, K)
    d0 = 8 * K  # the output's direct terms in kt
    qs = ws_q[: K * (S + 1)].reshape((K, S + 1))
    qa, qb = np.empty(K), np.empty(K)
    lr, li, cr, ci = np.empty(K), np.empty(K), np.empty(K), np.empty(K)
    for i in range(K):
        qa[i], qb[i] = q0[i].real, q0[i].imag
        lr[i], li[i], cr[i], ci[i] = lam[i].real, lam[i].imag, cw[0, i].real, cw[0, i].imag
    b0, b1, b2, a1, a2 = sos[0, 0], sos[0, 1], sos[0, 2], sos[0, 4], sos[0, 5]
    e0, e1, e2, f1, f2 = sos[1, 0], sos[1, 1], sos[1, 2], sos[1, 4], sos[1, 5]
    n_c = hi - lo + 1
    cand_p, val_p = np.empty(n_c, dtype=np.int64), np.empty(n_c)
    cand_m, val_m = np.empty(n_c, dtype=np.int64), np.empty(n_c)
    np_, nm = 0, 0
    best_p = best_m = -np.inf
    arg_p = arg_m = lo
    floor_p = floor_m = -np.inf
    prefilter = margin <= 1.0  # the floor then rises with the best: an early floor is lower
    kt_, kb_ = max(0, min(k_top, t1 - t0)), max(0, min(k_bottom, t1 - t0))
    top, low = np.empty(max(kt_, 1)), np.empty(max(kb_, 1))
    sum_sq = 0.0
    # a heap accepts every value until it is full (threshold -inf), then those above its least
    thr_top = -np.inf if kt_ > 0 else np.inf
    thr_low = -np.inf if kb_ > 0 else np.inf
    n_top = n_low = 0
    # the samples in blocks: the solver's loop writes a block of forces and filtered forces (in
    # L1), then the statistics' loop reads it (one loop with both spilled the recursions' states)
    BS = 64
    yb = np.empty(BS * m + 3)  # yb[t + 2]: the force at k0 + t; yb[0], yb[1]: the two before k0
    fb = np.empty(BS * m + 1)
    yb[0] = yb[1] = 0.0
    y0 = ((coef[0, 0] * kt[0, d0] + coef[0, 1] * kt[0, d0 + 1]) + coef[0, 2] * kt[0, d0 + 2]) + coef[
        0, 3
    ] * kt[0, d0 + 3]
    for i in range(K):  # the first force (as the loop computes it): the filter's steady start
        y0 += cr[i] * qa[i] - ci[i] * qb[i]
    z0, z1 = zi_unit[0, 0] * y0, zi_unit[0, 1] * y0
    w0, w1 = zi_unit[1, 0] * y0, zi_unit[1, 1] * y0
    a1_, b1_ = qa[0], qb[0]
    lr0, li0, cr0, ci0 = lr[0], li[0], cr[0], ci[0]
    for s0 in range(0, S, BS):  # blocks of BS grid steps; the last sample ends the last block
        s1 = min(s0 + BS, S)
        k0 = s0 * m
        nb = (s1 - s0) * m + (1 if s1 == S else 0)
        for s in range(s0, s1):  # the solver: sample k = s m + j
            c0, c1, c2, c3 = coef[s, 0], coef[s, 1], coef[s, 2], coef[s, 3]
            for j in range(m):
                y = ((c0 * kt[j, d0] + c1 * kt[j, d0 + 1]) + c2 * kt[j, d0 + 2]) + c3 * kt[j, d0 + 3]
                if K == 1:  # one mode (the paper's model): its state in registers, not in qa, qb
                    if j == 0:
                        qs[0, s] = complex(a1_, b1_)
                    y += cr0 * a1_ - ci0 * b1_
                    vr = ((c0 * kt[j, 0] + c1 * kt[j, 1]) + c2 * kt[j, 2]) + c3 * kt[j, 3]
                    vi = ((c0 * kt[j, 4] + c1 * kt[j, 5]) + c2 * kt[j, 6]) + c3 * kt[j, 7]
                    a1_, b1_ = vr + (lr0 * a1_ - li0 * b1_), vi + (lr0 * b1_ + li0 * a1_)
                for i in range(K if K > 1 else 0):
                    a, b = qa[i], qb[i]
                    if j == 0:
                        qs[i, s] = complex(a, b)
                    y += cr[i] * a - ci[i] * b
                    r = 8 * i
                    vr = ((c0 * kt[j, r] + c1 * kt[j, r + 1]) + c2 * kt[j, r + 2]) + c3 * kt[j, r + 3]
                    vi = ((c0 * kt[j, r + 4] + c1 * kt[j, r + 5]) + c2 * kt[j, r + 6]) + c3 * kt[j, r + 7]
                    qa[i], qb[i] = vr + (lr[i] * a - li[i] * b), vi + (lr[i] * b + li[i] * a)
                u = b0 * y + z0  # the two sections (direct form II transposed, as kernel.sos_filter)
                z0 = b1 * y - a1 * u + z1
                z1 = b2 * y - a2 * u
                f = e0 * u + w0
                w0 = e1 * u - f1 * f + w1
                w1 = e2 * u - f2 * f
                t = (s - s0) * m + j
                yb[t + 2], fb[t] = y, f
        if s1 == S:  # the last sample: no step after it
            if K == 1:
                qa[0], qb[0] = a1_, b1_
            y = _last(last_coef, last_kern, 2 * K)
            for i in range(K):
                qs[i, S] = complex(qa[i], qb[i])
                y += cr[i] * qa[i] - ci[i] * qb[i]
            u = b0 * y + z0
            yb[nb + 1], fb[nb - 1] = y, e0 * u + w0
        for g in range(0, nb, 8):  # the statistics of the block, 8 samples at a time
            k = k0 + g
            whole = g + 8 <= nb and t0 <= k and k + 8 <= t1 and lo <= k - 1 and k + 7 <= hi
            if whole:  # every sample counts: only the tests a group's range could pass are run
                ymax, ymin = _range(yb, g + 1, 9)
                fmax, fmin = _range(fb, g, 8)
                sum_sq = _add_squares(sum_sq, yb, g + 2, 8)
                if fmax > thr_top or -fmin > thr_low:
                    for t in range(g, g + 8):
                        f = fb[t]
                        if f > thr_top:
                            thr_top, n_top = _enter(top, kt_, n_top, f)
                        if -f > thr_low:
                            thr_low, n_low = _enter(low, kb_, n_low, -f)
                if ymax >= floor_p:  # the maximum's best and candidates (in sample order)
                    for t in range(g, g + 8):
                        y, y1, y2 = yb[t + 2], yb[t + 1], yb[t]
                        if y > best_p:
                            best_p, arg_p = y, k0 + t
                            if prefilter:
                                floor_p = best_p - margin * abs(best_p)
                        if y1 >= floor_p and y1 >= y2 and y1 >= y:  # (k - 1 > 0 in a whole group)
                            cand_p[np_], val_p[np_] = k0 + t - 1, y1
                            np_ += 1
                if -ymin >= floor_m:  # the minimum's
                    for t in range(g, g + 8):
                        y, y1, y2 = -yb[t + 2], -yb[t + 1], -yb[t]
                        if y > best_m:
                            best_m, arg_m = y, k0 + t
                            if prefilter:
                                floor_m = best_m - margin * abs(best_m)
                        if y1 >= floor_m and y1 >= y2 and y1 >= y:
                            cand_m[nm], val_m[nm] = k0 + t - 1, y1
                            nm += 1
                continue
            for t in range(g, min(g + 8, nb)):  # a group at a range's edge: sample by sample
                k = k0 + t
                y, f = yb[t + 2], fb[t]
                if t0 <= k < t1:
                    sum_sq += y * y
                    if f > thr_top:  # the heap's least in a register: the rare path where one enters
                        thr_top, n_top = _enter(top, kt_, n_top, f)
                    if -f > thr_low:
                        thr_low, n_low = _enter(low, kb_, n_low, -f)
                if lo <= k <= hi:  # the bests (the first of equal ones)
                    if y > best_p:
                        best_p, arg_p = y, k
                        if prefilter:
                            floor_p = best_p - margin * abs(best_p)
                    if -y > best_m:
                        best_m, arg_m = -y, k
                        if prefilter:
                            floor_m = best_m - margin * abs(best_m)
                c = k - 1  # sample k - 1 is a candidate where it is a local maximum (>= both neighbours)
                if lo <= c <= hi:
                    y1, y2 = yb[t + 1], yb[t]
                    left_p, left_m = (y2, -y2) if c > 0 else (-np.inf, -np.inf)
                    if y1 >= floor_p and y1 >= left_p and y1 >= y:
                        cand_p[np_], val_p[np_] = c, y1
                        np_ += 1
                    if -y1 >= floor_m and -y1 >= left_m and -y1 >= -y:
                        cand_m[nm], val_m[nm] = c, -y1
                        nm += 1
        yb[0], yb[1] = yb[nb], yb[nb + 1]
    y2, y1 = yb[0], yb[1]
    if lo <= N - 1 <= hi:  # the last sample: no right neighbour
        left_p, left_m = (y2, -y2) if N > 1 else (-np.inf, -np.inf)
        if y1 >= floor_p and y1 >= left_p:
            cand_p[np_], val_p[np_] = N - 1, y1
            np_ += 1
        if -y1 >= floor_m and -y1 >= left_m:
            cand_m[nm], val_m[nm] = N - 1, -y1
            nm += 1
    np_ = _kept(cand_p, val_p, np_, best_p, margin)
    nm = _kept(cand_m, val_m, nm, best_m, margin)
    if np_ == 0:
        cand_p[0], val_p[0], np_ = arg_p, best_p, 1
    if nm == 0:
        cand_m[0], val_m[0], nm = arg_m, best_m, 1
    tops = np.sort(top[:kt_])
    bottoms = -np.sort(low[:kb_])[::-1]
    return (
        qs,
        sum_sq,
        cand_p[:np_].copy(),
        val_p[:np_].copy(),
        cand_m[:nm].copy(),
        val_m[:nm].copy(),
        tops,
        bottoms,
    )


@njit(cache=True)
def modal_states(ks, qs, coef, kern, lam, m):  # pragma: no cover - compiled
    """The modal states ``q`` (K, len(ks)) at the samples ``ks``: each stepped from its grid
    step's start in ``qs`` (:func:`statistics_pass`) with the recursion's own operations."""
    K = lam.size
    kt = _gathered(kern, K)
    out = np.empty((K, ks.size), dtype=np.complex128)
    for n in range(ks.size):
        s = ks[n] // m
        steps = ks[n] - s * m
        for i in range(K):
            a, b = qs[i, s].real, qs[i, s].imag
            lr, li = lam[i].real, lam[i].imag
            r = 8 * i
            for j in range(steps):
                c0, c1, c2, c3 = coef[s, 0], coef[s, 1], coef[s, 2], coef[s, 3]
                vr = ((c0 * kt[j, r] + c1 * kt[j, r + 1]) + c2 * kt[j, r + 2]) + c3 * kt[j, r + 3]
                vi = ((c0 * kt[j, r + 4] + c1 * kt[j, r + 5]) + c2 * kt[j, r + 6]) + c3 * kt[j, r + 7]
                a, b = vr + (lr * a - li * b), vi + (lr * b + li * a)
            out[i, n] = complex(a, b)
    return out


@njit(cache=True)
def search(
    lam, W, Winv, beta, c, direct, xk, d, segs, taus, shared, top, sign, offsets, passes, exact, ez0, fac0
):  # pragma: no cover - compiled
    """The peak search of :func:`wrdyn.timedomain.peaks.extreme` after its candidates, in one
    call: ``sign *`` the output on the steps ``segs`` at the offsets ``taus`` (S, T) (``shared``:
    every step has ``taus[0]``), the best point of each step (the first of equal ones), the best
    step (the first), the ``exact`` best steps within 1e-4 of it (the largest first, the earliest
    of equal ones, then in step order) refined by :func:`~wrdyn.timedomain.kernel_eval.zoom` (window
    ``top / (T - 1)``, ``top`` (S,) each step's length [s]), and the best of all (the earliest
    step and offset of equal values). ``ez0, fac0``: the factors of the shared offsets where they
    are computed already (:func:`~wrdyn.timedomain.kernel_eval.shared_factors`; empty otherwise).
    Returns ``(sign * value, step, offset [s])``."""
    S, T = taus.shape
    if shared and ez0.shape[0] == T:
        vals = evaluate(lam, W, Winv, beta, c, direct, xk, d, taus, ez0, fac0, True)
    else:
        vals = local_output(lam, W, Winv, beta, c, direct, xk, d, taus, shared)
    peak = np.empty(S)
    jbest = np.empty(S, dtype=np.int64)
    i0 = 0
    for s in range(S):
        jj = 0
        for t in range(1, T):
            if sign * vals[s, t] > sign * vals[s, jj]:
                jj = t
        jbest[s], peak[s] = jj, sign * vals[s, jj]
        if peak[s] > peak[i0]:
            i0 = s
    r_v, r_s, r_t = peak[i0], segs[i0], taus[i0, jbest[i0]]
    floor = r_v - 1e-4 * abs(r_v)
    taken = np.zeros(S, dtype=np.bool_)
    n_near = 0
    for _ in range(exact):
        b = -1
        for s in range(S):
            if not taken[s] and peak[s] >= floor and (b < 0 or peak[s] > peak[b]):
                b = s
        if b < 0:
            break
        taken[b] = True
        n_near += 1
    near = np.flatnonzero(taken)  # in step order
    xn = np.empty((n_near, xk.shape[1]))
    dn = np.empty((4, n_near))
    t_near, v_near, top_n = np.empty(n_near), np.empty(n_near), np.empty(n_near)
    for r in range(n_near):
        s = near[r]
        xn[r, :] = xk[s, :]
        dn[:, r] = d[:, s]
        t_near[r], v_near[r], top_n[r] = taus[s, jbest[s]], peak[s], top[s]
    half = top_n / (T - 1)
    t_near, v_near = zoom(
        lam, W, Winv, beta, c, direct, xn, dn, t_near, v_near, half, top_n, sign, offsets, passes
    )
    for r in range(n_near):
        v, st, tc = v_near[r], segs[near[r]], t_near[r]
        if v > r_v or (v == r_v and (st < r_s or (st == r_s and tc < r_t))):
            r_v, r_s, r_t = v, st, tc
    return sign * r_v, r_s, r_t
