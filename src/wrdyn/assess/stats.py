"""Mergeable force statistics of chunk cores and their exact merge into one section's statistics.

Exact percentile across chunks: the linear-interpolated percentile (numpy's default) of ``N``
values needs the order statistics at ranks ``floor(h)`` and ``floor(h)+1``, ``h = (N-1) q``. Each
chunk keeps only its ``N - floor(h)`` largest (for 0.15 %: ``floor(h)+2`` smallest) filtered
values; the union holds those ranks exactly, so the merged percentile equals the whole-profile one.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .plan import RunPlan

__all__ = ["Q_HIGH", "Q_LOW", "Partial", "SectionStats", "merge_partials", "tail_sizes", "total_samples"]


Q_HIGH = 0.9985
Q_LOW = 0.0015


@dataclass
class Partial:
    """Mergeable statistics of the force over a set of samples (one chunk core, or several).

    ``top`` / ``bottom`` hold the largest / smallest filtered values needed by the exact
    percentiles (sorted ascending). ``windows`` holds ``(start [m], end [m], Partial)`` of each
    chainage window asked for (each window's tails sized for its own percentiles).
    """

    samples: int
    sum_sq: float
    max_value: float
    max_position: float
    min_value: float
    min_position: float
    top: np.ndarray
    bottom: np.ndarray
    windows: tuple = ()


@dataclass(frozen=True)
class SectionStats:
    """The assessment of one section for one vehicle at one speed (forces in N, positions in m)."""

    samples: int
    time_step_s: float
    max_force_N: float
    position_of_max_m: float
    min_force_N: float
    position_of_min_m: float
    rms_force_N: float
    q9985_force_N: float
    q0015_force_N: float


def total_samples(n_points: int, substeps: int) -> int:
    """Computation samples over a section of ``n_points`` grid points."""
    return substeps * (n_points - 1) + 1


def _rank(n: int, q: float) -> tuple[int, float]:
    h = (n - 1) * q
    lo = math.floor(h)
    return lo, h - lo


def tail_sizes(n: int) -> tuple[int, int]:
    """How many largest and smallest values the exact Q_HIGH / Q_LOW percentiles of ``n`` need."""
    hi, _ = _rank(n, Q_HIGH)
    lo, _ = _rank(n, Q_LOW)
    return n - hi, min(n, lo + 2)


def _tails(a: np.ndarray, k_top: int, k_bottom: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``k_top`` largest and ``k_bottom`` smallest values of ``a``, each sorted ascending
    (compiled, one pass: :func:`wrdyn.timedomain.kernel.tails`)."""
    from ..timedomain.kernel import tails

    return tails(np.ascontiguousarray(a, dtype=float), int(k_top), int(k_bottom))


def _sum_squares(a: np.ndarray) -> float:
    """``sum a^2`` in sample order (compiled: the one-pass route's order, one number for both)."""
    from ..timedomain.kernel import sum_squares

    return float(sum_squares(np.ascontiguousarray(a, dtype=float)))


def merge_partials(parts: Sequence[Partial], plan: RunPlan) -> SectionStats:
    """Join the chunk statistics of one section (in chunk order) into its :class:`SectionStats`.

    Ties keep the first chunk's extreme, as ``numpy.argmax`` does over the whole section.
    """
    if not parts:
        raise ValueError("merge_partials needs at least one chunk")
    n = sum(p.samples for p in parts)
    k_hi, k_lo = tail_sizes(n)
    top = np.sort(np.concatenate([p.top for p in parts]))[-k_hi:]
    bottom = np.sort(np.concatenate([p.bottom for p in parts]))[:k_lo]
    best_max = max(parts, key=lambda p: p.max_value)  # max() keeps the first of equal keys
    best_min = min(parts, key=lambda p: p.min_value)
    return SectionStats(
        samples=n,
        time_step_s=plan.dt_s,
        max_force_N=best_max.max_value,
        position_of_max_m=best_max.max_position,
        min_force_N=best_min.min_value,
        position_of_min_m=best_min.min_position,
        rms_force_N=math.sqrt(math.fsum(p.sum_sq for p in parts) / n),
        q9985_force_N=_percentile_from_top(top, n, Q_HIGH),
        q0015_force_N=_percentile_from_bottom(bottom, n, Q_LOW),
    )


def _interp(sorted_tail: np.ndarray, idx: int, frac: float) -> float:
    a = float(sorted_tail[idx])
    if idx + 1 >= sorted_tail.size or frac == 0.0:
        return a
    return a + frac * (float(sorted_tail[idx + 1]) - a)


def _percentile_from_top(top: np.ndarray, n: int, q: float) -> float:
    lo, frac = _rank(n, q)
    return _interp(top, lo - (n - top.size), frac)


def _percentile_from_bottom(bottom: np.ndarray, n: int, q: float) -> float:
    lo, frac = _rank(n, q)
    return _interp(bottom, lo, frac)
