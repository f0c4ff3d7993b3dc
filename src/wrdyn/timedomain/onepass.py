"""A chunk's force statistics from the exact response in one compiled pass, nothing kept per sample.

The statistics of :mod:`wrdyn.assess` (sum of squares, extremes located between samples, the
percentile tails of the 20 Hz filtered force) of the response that :func:`simulate_hold` computes,
without its arrays: one loop (:func:`wrdyn.timedomain.kernel_pass.statistics_pass`) runs the
modal recursion, the force, the low-pass and the statistics' tests on each sample, and keeps the
modal states at the grid-step starts only. The peak search then runs on the candidates as
:func:`wrdyn.timedomain.peaks.extreme` does, with the states at its samples stepped from those
starts by the same operations. So every number is that of the stored-array route bit for bit (the
sum of squares too: both routes add the squares one by one in sample order).

The route of a modal recursion with two low-pass sections; :func:`one_pass_statistics` returns
None where ``Phi`` has no safe modal form (the caller then runs the stored-array route).
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..excitations.reconstruct import PolyInput
from .hold import HoldResponse, _discrete, equilibrium, output_rows
from .peaks import _margin, largest_candidates, search_both
from .recursion import ORDER, kept_modes, modal_recursion, modal_start
from .statespace import StateSpace

__all__ = ["PassStatistics", "one_pass_statistics"]


@dataclass(frozen=True, eq=False)  # holds arrays: compared by identity
class PassStatistics:
    """The force statistics of the samples ``t0 .. t1 - 1`` of one run.

    ``maximum`` and ``minimum`` are ``(value [N], step, offset [s])`` of
    :func:`wrdyn.timedomain.peaks.extreme`; ``top`` / ``bottom`` the largest / smallest filtered
    forces [N] asked for, sorted ascending.
    """

    samples: int
    sum_sq: float
    maximum: tuple[float, int, float]
    minimum: tuple[float, int, float]
    top: np.ndarray
    bottom: np.ndarray


class _StepStarts:
    """The modal states kept at the grid-step starts; those at any sample stepped from them
    (compiled: the recursion's operations, so the states the full recursion stores, bit for bit)."""

    def __init__(self, qs: np.ndarray, kernel_form: tuple, lam: np.ndarray, substeps: int, W: np.ndarray):
        self.qs, self.coef, self.kern = qs, kernel_form[0], kernel_form[1]
        self.lam, self.m, self.W = lam, int(substeps), W

    def states(self, k: np.ndarray) -> np.ndarray:
        """States at the samples ``k``, shape (m, n)."""
        from .kernel_pass import modal_states

        q = modal_states(np.asarray(k, dtype=np.int64), self.qs, self.coef, self.kern, self.lam, self.m)
        return (q.T @ self.W.T).real


_SCRATCH = threading.local()  # .states: the states' buffer of statistics_pass


def _scratch(states: int) -> np.ndarray:
    """This thread's buffer for the states of :func:`statistics_pass` (complex, at least
    ``states`` long), kept between chunks: mapped and faulted afresh for every chunk it cost more
    than the statistics' tests (640 KB per 10 km chunk of one mode). Read before the next call
    (by the peak search); grown, never shrunk (the largest chunk's K (S + 1) values)."""
    have = getattr(_SCRATCH, "states", None)
    if have is None or have.size < states:
        have = np.empty(states, dtype=np.complex128)
        _SCRATCH.states = have
    return have


@lru_cache(maxsize=256)
def _run_form(a: bytes, b: bytes, row: bytes, n: int, dt: float, step: float, m: int, V: float):
    """What every chunk of one run plan shares: ``(ModalRecursion (its q0 unused), kernels, last
    kernels, W^-1, modes kept)``, or None (no safe modal form). Cached."""
    _, G, eig = _discrete(a, b, n, dt)
    kept = None if eig is None else kept_modes(eig[0])
    if kept is None:
        return None
    rows = np.frombuffer(row).reshape(1, n + ORDER)
    rec = modal_recursion(G, eig, kept, np.zeros(n), rows)
    probe = PolyInput(np.zeros((1, ORDER)), step, m, V)  # the kernels depend on the run alone
    _, kern, _, last_kern = probe.kernel_form(rec.weights)
    return rec, kern, last_kern, eig[2], kept


def one_pass_statistics(
    model: StateSpace,
    inputs,
    sos: np.ndarray,
    zi: np.ndarray,
    span: tuple[int, int, int],
    tails: tuple[int, int],
) -> PassStatistics | None:
    """The force statistics of the exact response of ``model`` to the piecewise-cubic ``inputs``
    from equilibrium at its first value (module docstring), or None (no safe modal form).

    Parameters
    ----------
    model : StateSpace
        Its force output is the one assessed.
    inputs : PolyInput
        The C2 input (:class:`wrdyn.excitations.reconstruct.PolyInput`) [m] on its samples.
    sos : ndarray, shape (2, 6)
        The low-pass (:func:`wrdyn.timedomain.grid.lowpass`) at the computation rate.
    zi : ndarray, shape (2, 2)
        Its steady-state start for a unit input (``scipy.signal.sosfilt_zi``).
    span : (int, int, int)
        ``(c0, c1, end)``: the extremes on the steps ``c0 .. c1 - 1`` [samples], the sum of
        squares and the tails over the samples ``c0 .. end - 1``.
    tails : (int, int)
        How many largest and smallest filtered forces to keep.
    """
    from .kernel_pass import statistics_pass  # numba: only on the routes that run it

    sos = np.ascontiguousarray(sos, dtype=float)
    if sos.shape != (2, 6):
        raise ValueError(f"the one-pass low-pass has two second-order sections, got {sos.shape[0]}")
    A, B = np.ascontiguousarray(model.A, dtype=float), np.ascontiguousarray(model.B, dtype=float)
    dt = inputs.step / (inputs.m * inputs.V)
    i = model.output_index(model.force_output)
    row = output_rows(model, (i,))
    form = _run_form(A.tobytes(), B.tobytes(), row.tobytes(), A.shape[0], dt, inputs.step, inputs.m, inputs.V)
    if form is None:
        return None
    rec, kern, last_kern, Winv, kept = form
    q0 = modal_start(Winv, kept, np.asarray(equilibrium(model, inputs), dtype=float))
    form = (inputs.coef, kern, inputs.coef[-1].copy(), last_kern)
    c0, c1, end = span
    n = inputs.n
    lo, hi = c0, min(max(c0, c1 - 1) + 1, n - 1)
    margin = _margin(model, dt)
    zi = np.ascontiguousarray(zi, dtype=float)
    ws = _scratch(rec.lam.size * (inputs.coef.shape[0] + 1))
    qs, sum_sq, kp, vp, km, vm, top, bottom = statistics_pass(
        *form, rec.lam, q0, rec.cw, sos, zi, lo, hi, c0, end, margin, int(tails[0]), int(tails[1]), ws
    )
    if not math.isfinite(sum_sq):  # a value that is not finite reaches every later force
        raise ValueError("the input polynomials must be finite")
    resp = HoldResponse(model, dt, inputs, {}, {}, _StepStarts(qs, form, rec.lam, inputs.m, rec.W))
    maximum, minimum = search_both(resp, i, c0, c1, largest_candidates(kp, vp), largest_candidates(km, vm))
    return PassStatistics(end - c0, float(sum_sq), maximum, minimum, top, bottom)
