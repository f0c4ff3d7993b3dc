"""The peak search of an exact response: the largest output of the continuous response on a range
of steps, located between samples.

A response offers ``y`` and ``y_left`` (the sampled outputs, right and left limits), ``model``,
``dt`` (its step [s]) and ``_local(k, output, points)`` (an evaluator of the exact output at
offsets into the steps ``k``). A response whose step varies from step to step (a varying line
speed) passes its steps as ``dt_steps``; offsets are then scaled by each step's own ``dt``.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from .statespace import StateSpace
from .steps import fastest_angular_frequency

__all__ = [
    "MAX_CANDIDATES",
    "candidate_steps",
    "extreme",
    "largest_candidates",
    "search_both",
    "search_candidates",
]

#: Candidate peaks scanned at most: a periodic or flat track has thousands of (nearly) equal
#: sampled peaks, and scanning all of them cost 13-15 s and 2 GB on a flat 10 km section.
MAX_CANDIDATES = 64
_SCAN = 65  # points per step in the scan of a candidate peak (both ends included)
_EXACT = 4  # candidates refined (a periodic track has many equal peaks)
_ZOOM_POINTS = 33  # points per refinement pass
_ZOOMS = 9  # passes: the window shrinks from dt/64 by 8 each pass, to 4e-10 dt
ZOOM_OFFSETS = np.linspace(-1.0, 1.0, _ZOOM_POINTS)  # a zoom pass's points, in half-windows
ZOOM_OFFSETS.flags.writeable = False


def _candidates(resp, output: int, sign: float, c0: int, c1: int, margin_dt: float) -> np.ndarray:
    """The sampled local maxima of ``sign * output`` within the margin of the best (at most
    :data:`MAX_CANDIDATES`, the largest), as sample indices in order."""
    from .kernel import candidates  # numba: only on the routes that run it

    y, y_left = resp.y[output], resp.y_left[output]
    hi = min(max(c0, c1 - 1) + 1, y.size - 1)
    margin = _margin(resp.model, margin_dt)
    k, f = candidates(y, y_left, y_left is not y, float(sign), c0, hi, margin)  # (C2: one array)
    return largest_candidates(k, f)


def largest_candidates(k: np.ndarray, f: np.ndarray) -> np.ndarray:
    """The :data:`MAX_CANDIDATES` largest of the candidate samples ``k`` (values ``f``; the first
    of equal ones), in sample order."""
    if k.size > MAX_CANDIDATES:
        k = np.sort(k[np.argsort(-f, kind="stable")[:MAX_CANDIDATES]])
    return k


def extreme(
    resp, output: int, sign: float, c0: int, c1: int, dt_steps: np.ndarray | None = None
) -> tuple[float, int, float]:
    """Largest ``sign * output`` of the continuous response on the steps ``c0 .. c1 - 1``.

    Candidates are the sampled local maxima (both limits at each sample) within
    ``2 (1 - cos(w dt / 2))`` of the best (``w`` the fastest mode: 9.8 % at 10 samples per
    period; ``dt`` the longest step of the range); the :data:`MAX_CANDIDATES` largest are scanned
    on their two steps (65 points per step), and the best 4 are refined by 9 vectorised passes of
    33 points each over a window that shrinks 8-fold per pass (from +-dt/64 to +-4e-10 dt). The
    output must be one of ``y``. Returns ``(value, step, offset [s])`` (value with its sign; the
    earliest of equal extremes).

    Parameters
    ----------
    resp : response (module docstring)
    output : int
        Output index.
    sign : float
        1 for the maximum, -1 for the minimum.
    c0, c1 : int
        Steps ``c0 .. c1 - 1`` searched.
    dt_steps : ndarray, optional
        The step [s] of every step, where it varies (default: ``resp.dt`` everywhere).
    """
    lo_seg, hi_seg = c0, max(c0, c1 - 1)
    if dt_steps is None:
        dt = resp.dt
    else:
        dt = float(np.max(dt_steps[lo_seg : hi_seg + 1]))
    k = _candidates(resp, output, sign, c0, c1, dt)
    return search_candidates(resp, output, sign, c0, c1, k, dt_steps)


def candidate_steps(k: np.ndarray, c0: int, c1: int) -> np.ndarray:
    """The steps the search scans for the candidate samples ``k``: each candidate's two steps
    (before and after it) within ``c0 .. c1 - 1``, in order."""
    lo, hi = c0, max(c0, c1 - 1)  # at most MAX_CANDIDATES: in Python, numpy's calls cost more
    steps = {min(max(int(j) + d, lo), hi) for j in k.tolist() for d in (-1, 0)}
    return np.array(sorted(steps), dtype=np.int64)


def search_both(
    resp, output: int, c0: int, c1: int, k_max: np.ndarray, k_min: np.ndarray
) -> tuple[tuple[float, int, float], tuple[float, int, float]]:
    """``(maximum, minimum)`` of :func:`search_candidates` from each one's candidate samples, with
    the states and inputs of both sets of steps gathered at once (the same numbers; one step).
    ``resp`` offers ``_local`` with a compiled ``search``; otherwise each sign is searched alone."""
    segs = [candidate_steps(k, c0, c1) for k in (k_max, k_min)]
    at = resp._local(np.concatenate(segs), output, _SCAN)
    if not hasattr(at, "search"):
        return tuple(search_candidates(resp, output, s, c0, c1, k) for s, k in ((1.0, k_max), (-1.0, k_min)))
    n = segs[0].size
    taus = _scan_offsets(resp.dt)
    return (
        at.search(taus, 1.0, resp.dt, True, slice(0, n)),
        at.search(taus, -1.0, resp.dt, True, slice(n, None)),
    )


def search_candidates(
    resp, output: int, sign: float, c0: int, c1: int, k: np.ndarray, dt_steps: np.ndarray | None = None
) -> tuple[float, int, float]:
    """:func:`extreme` after its candidates: the largest ``sign * output`` of the continuous
    response on the steps around the candidate samples ``k`` (:func:`largest_candidates`), within
    the steps ``c0 .. c1 - 1``; ``resp`` needs only ``_local`` (and ``dt``). Returns ``(value,
    step, offset [s])``."""
    segs = candidate_steps(k, c0, c1)
    if dt_steps is None:
        dts = resp.dt
        taus = np.broadcast_to(_scan_offsets(dts), (segs.size, _SCAN))
    else:  # each step's offsets scaled by its own dt
        dts = dt_steps[segs]
        taus = np.linspace(0.0, dts, _SCAN, axis=-1)
    at_segs = resp._local(segs, output, _SCAN)
    if hasattr(at_segs, "search"):  # a compiled evaluator runs the whole search (the same steps)
        return at_segs.search(taus, sign, dts, dt_steps is None)
    scan = sign * at_segs(taus[0] if dt_steps is None else taus)
    j = np.argmax(scan, axis=1)
    peak = scan[np.arange(segs.size), j]
    i0 = int(np.argmax(peak))
    result = (float(peak[i0]), int(segs[i0]), float(taus[i0, j[i0]]))
    near = np.flatnonzero(peak >= result[0] - 1e-4 * abs(result[0]))
    near = np.sort(near[np.argsort(-peak[near], kind="stable")[:_EXACT]])
    s_near, t_near = segs[near], taus[near, j[near]]
    v_near = peak[near]
    top = dts if dt_steps is None else dts[near][:, None]
    half = top / (_SCAN - 1)
    at_near = resp._local(s_near, output, _ZOOM_POINTS)
    for _ in range(_ZOOMS):  # the best of 33 points, a window 8x narrower
        grid = np.clip(t_near[:, None] + half * ZOOM_OFFSETS[None, :], 0.0, top)
        vals = sign * at_near(grid)
        jj = np.argmax(vals, axis=1)
        better = vals[np.arange(near.size), jj] > v_near
        t_near = np.where(better, grid[np.arange(near.size), jj], t_near)
        v_near = np.where(better, vals[np.arange(near.size), jj], v_near)
        half = half / 8.0
    for s, t_c, v in zip(s_near, t_near, v_near, strict=True):
        cand = (float(v), int(s), float(t_c))
        if cand[0] > result[0] or (cand[0] == result[0] and cand[1:] < result[1:]):
            result = cand
    return sign * result[0], result[1], result[2]


def _by_output_at(resp, k: np.ndarray, output: int, points: int):
    """The evaluator of :meth:`HoldResponse._local` by ``resp.output_at`` point by point (for a
    response without a modal form, or any response type that borrows :meth:`HoldResponse.extreme`)."""
    k = np.asarray(k, dtype=int).reshape(-1)

    def by_sample(tau: np.ndarray) -> np.ndarray:
        tau = np.broadcast_to(tau, (k.size, np.shape(tau)[-1]))
        return resp.output_at(np.repeat(k, tau.shape[1]), tau.ravel(), output).reshape(tau.shape)

    return by_sample


@lru_cache(maxsize=256)
def _scan_offsets(dt: float) -> np.ndarray:
    """The scan's offsets ``0 .. dt`` [s] (:data:`_SCAN` points), one array per step length."""
    out = np.linspace(0.0, dt, _SCAN)
    out.flags.writeable = False
    return out


def _margin(model: StateSpace, dt: float) -> float:
    """``2 (1 - cos(w dt / 2))``: how far a sampled peak may lie below the continuous one (twice)."""
    A = np.ascontiguousarray(model.A, dtype=float)
    return _margin_of(A.tobytes(), A.shape[0], float(dt))


@lru_cache(maxsize=4096)
def _margin_of(a: bytes, n: int, dt: float) -> float:
    w = fastest_angular_frequency(np.frombuffer(a).reshape(n, n))
    return 2.0 * (1.0 - math.cos(min(math.pi, w * dt / 2.0)))
