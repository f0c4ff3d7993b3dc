"""The exact FOH solver for ONE output, run as a linear filter: C loops, O(block) memory.

:mod:`wrdyn.timedomain` gives every state and output; when only one output is wanted (the force
over a long random track, or just its peak and RMS) the same exact discretisation is a
rational transfer function from the input samples to the output samples. With
``xi_k = x_k - Gamma1 eta_k`` (see :mod:`wrdyn.timedomain.discretise`)::

    xi_{k+1} = Phi xi_k + b eta_k,    y_k = c xi_k + d0 eta_k + e eta'_k,

``Phi = V diag(lam) V^-1``, so ``y = d0 eta + sum_i r_i z^-1/(1 - lam_i z^-1) eta + e eta'`` with
residues ``r_i = (c V)_i (V^-1 b)_i``. Each conjugate pair (and each pair of real modes) is one
real second-order section, built from the poles and residues themselves (not from expanded
state-space polynomials). The sections are summed (parallel form): several go through
:func:`scipy.signal.sosfilt` one by one, a single one (the wheel-track model) through
:func:`scipy.signal.lfilter`, the same direct-form-II-transposed recursion with less overhead
per call. The initial state enters as the sections' filter states (the free response
``c Phi^k xi_0`` has the sections' poles).

Accuracy: the results equal :func:`wrdyn.timedomain.simulate_lti`'s output to ~1e-14 relative
at the steps wrdyn chooses (omega_n dt ~ 0.16 at 40 points per period). A second-order
recursion with poles near z = 1 amplifies rounding by about 1/(|s| dt)^2 for the slowest
continuous pole s (omega_n for the underdamped wheel-track system), so the difference grows
for much finer steps: measured (paper system) ~1e-12 at omega_n dt = 0.02, ~1e-10 at 2e-3,
~1e-8 at 2e-4, ~3e-7 at 2e-5. The modal first-order recursion of ``simulate_lti`` amplifies by
1/(omega_n dt) only: use it for such steps.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from ..models import Model
from ..validation import as_float_array
from .discretise import discretise
from .lti import _initial_state, _sample_slope
from .statespace import StateSpace, as_state_space
from .steps import COND_MAX, modes

__all__ = ["OutputFilter", "OutputSummary", "simulate_output", "stream_output_summary"]

BLOCK = 1 << 16  # samples per sosfilt call: the eta' term is added while the block is in cache


def _group(lam: np.ndarray) -> list[list[int]]:
    """Modes two by two: a conjugate pair (upper member only), or two real modes, or one real."""
    tol = 1e-12 * max(1.0, float(np.max(np.abs(lam)))) if lam.size else 0.0
    upper = [i for i in range(lam.size) if lam[i].imag > tol]
    real = [i for i in range(lam.size) if abs(lam[i].imag) <= tol]
    if 2 * len(upper) + len(real) != lam.size:
        raise ValueError("Phi has an unpaired complex eigenvalue")
    return [[i] for i in upper] + [real[j : j + 2] for j in range(0, len(real), 2)]


def _section(idx: list[int], lam: np.ndarray, r: np.ndarray, complex_pair: bool) -> np.ndarray:
    """``[b0, b1, b2, 1, a1, a2]`` of ``sum r z^-1 / (1 - lam z^-1)`` over the group."""
    if complex_pair:
        (i,) = idx
        lm, ri = lam[i], r[i]
        return np.array([0.0, 2 * ri.real, -2 * (ri * lm.conjugate()).real, 1.0, -2 * lm.real, abs(lm) ** 2])
    if len(idx) == 1:
        (i,) = idx
        return np.array([0.0, r[i].real, 0.0, 1.0, -lam[i].real, 0.0])
    i, j = idx
    l1, l2, r1, r2 = lam[i].real, lam[j].real, r[i].real, r[j].real
    return np.array([0.0, r1 + r2, -(r1 * l2 + r2 * l1), 1.0, -(l1 + l2), l1 * l2])


def _name_non_finite(eta: np.ndarray, deta: np.ndarray | None) -> None:
    """Raise the error for a block whose output is not finite, naming the input at fault."""
    if not np.all(np.isfinite(eta)):
        raise ValueError("eta must be finite numbers [m]")
    if deta is not None and not np.all(np.isfinite(deta)):
        raise ValueError("deta must be finite numbers [m/s]")
    raise ValueError("the output overflowed: eta or deta too large")


@dataclass(frozen=True)
class OutputFilter:
    """One output of a model's exact FOH discretisation as parallel second-order sections.

    Attributes
    ----------
    sos : ndarray, shape (s, 6)
        Sections ``[b0, b1, b2, 1, a1, a2]`` from the input samples eta_k [m] to the output.
    e : float
        Coefficient of eta' [output unit per m/s] (added outside the filter).
    dt : float
        Step [s].
    """

    sos: np.ndarray
    e: float
    dt: float
    _free: tuple = ()  # (c V, V^-1, groups, lam, Gamma1, model): for the initial conditions

    @classmethod
    def from_model(cls, model: StateSpace | Model, dt: float, output: int | str = "dq") -> OutputFilter:
        """The filter of ``output`` (index or name) for the step ``dt`` [s]."""
        ss = as_state_space(model)
        i = ss.output_index(output) if isinstance(output, str) else int(output)
        disc = discretise(ss, dt)
        b = disc.Phi @ disc.Gamma1 + disc.Gamma0 - disc.Gamma1
        c = ss.C[i]
        d0 = float(c @ disc.Gamma1 + ss.D[i])
        lam, V, Vinv = modes(
            disc.Phi,
            what="Phi",
            cond_max=COND_MAX,
            advice="use wrdyn.timedomain.simulate_lti (it has a scan)",
        )
        cV = c @ V
        r = cV * (Vinv @ b)
        groups = _group(lam)
        rows = [_section(g, lam, r, len(g) == 1 and lam[g[0]].imag != 0) for g in groups]
        sos = np.array(rows) if rows else np.array([[0.0, 0.0, 0.0, 1.0, 0.0, 0.0]])
        sos[0, :3] += d0 * sos[0, 3:]  # d0 + N/A = (d0 A + N)/A
        return cls(sos, float(ss.E[i]), disc.dt, (cV, Vinv, groups, lam, disc.Gamma1, ss))

    def initial_state(self, x0: object = None, eta0: float = 0.0) -> np.ndarray:
        """Section states ``zi`` (s, 2) for the model state ``x0`` at the first sample (eta = eta0).

        ``x0`` as in :func:`wrdyn.timedomain.simulate_lti`: None/"rest", "equilibrium" or an array.
        """
        cV, Vinv, groups, lam, gamma1, ss = self._free
        xi0 = _initial_state(ss, x0, float(eta0)) - gamma1 * float(eta0)
        g = cV * (Vinv @ xi0)  # free response c Phi^k xi0 = sum g_i lam_i^k
        zi = np.zeros((self.sos.shape[0], 2))
        for row, idx in enumerate(groups):
            pair = len(idx) == 1 and lam[idx[0]].imag != 0
            y0 = sum((2 * g[i]).real if pair else g[i].real for i in idx)
            y1 = sum((2 * g[i] * lam[i]).real if pair else (g[i] * lam[i]).real for i in idx)
            zi[row] = (y0, y1 + self.sos[row, 4] * y0)
        return zi

    def run(
        self, eta: np.ndarray, deta: np.ndarray | None, zi: np.ndarray, out: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Output samples for ``eta`` [m] (and ``eta'`` [m/s] if e != 0), from section states ``zi``.

        Returns ``(y, zf)``: the output and the final section states, to continue a stream.
        """
        import scipy.signal  # here: the measured route (and the CLI's start-up) never pays for it

        y = np.empty(eta.shape) if out is None else out
        zi = np.array(zi, dtype=float)
        tmp = np.empty(min(BLOCK, eta.size))
        one = self.sos.shape[0] == 1
        b, a = self.sos[0, :3], self.sos[0, 3:]
        for lo in range(0, eta.size, BLOCK):
            hi = min(lo + BLOCK, eta.size)
            if one:  # the same DF2T recursion as sosfilt, with less per-call overhead
                part, zi[0] = scipy.signal.lfilter(b, a, eta[lo:hi], zi=zi[0])
            else:
                part, zi = scipy.signal.sosfilt(self.sos, eta[lo:hi], zi=zi)
            if self.e != 0.0:
                part += np.multiply(deta[lo:hi], self.e, out=tmp[: hi - lo])
            # A non-finite input makes the block's output non-finite: two fast reductions.
            if not (math.isfinite(float(part.max())) and math.isfinite(float(part.min()))):
                _name_non_finite(eta[lo:hi], None if deta is None else deta[lo:hi])
            y[lo:hi] = part
        return y, zi


def simulate_output(
    model: StateSpace | Model,
    dt: float,
    eta: np.ndarray,
    deta: np.ndarray | None = None,
    *,
    output: int | str = "dq",
    x0: object = None,
    slope: str = "central",
    out: np.ndarray | None = None,
) -> np.ndarray:
    """One output of :func:`wrdyn.timedomain.simulate_lti`, by the filter form (same values).

    Parameters
    ----------
    model : StateSpace or Model
    dt : float
        Sample step [s].
    eta : array_like, shape (N,)
        Irregularity at the samples [m].
    deta : array_like, shape (N,), optional
        Exact d eta/dt at the samples [m/s]; otherwise from ``slope``.
    output : int or str
        Output index or name (default ``"dq"``, the dynamic force [N]).
    x0, slope :
        As in :func:`wrdyn.timedomain.simulate_lti`.
    out : ndarray, shape (N,), optional
        Float array for the result (reused between calls, it saves the page faults of a new one).

    Returns
    -------
    ndarray, shape (N,)
        The output at the samples [output unit].
    """
    eta = as_float_array(eta, "eta")  # finiteness is checked block by block, in cache
    if eta.ndim != 1 or eta.size < 1:
        raise ValueError("eta must be a non-empty 1-D array of finite numbers [m]")
    filt = OutputFilter.from_model(model, dt, output)
    if deta is None:
        deta = _sample_slope(eta, filt.dt, slope) if filt.e != 0.0 else None
    else:
        deta = as_float_array(deta, "deta")
        if deta.shape != eta.shape:
            raise ValueError("deta must be finite and have the shape of eta")
    if out is not None and (out.shape != eta.shape or out.dtype != np.float64):
        raise ValueError("out must be a float64 array of eta's shape")
    y, _ = filt.run(eta, deta, filt.initial_state(x0, float(eta[0])), out=out)
    return y


@dataclass(frozen=True)
class OutputSummary:
    """Summary of one output over a stream of samples.

    Attributes
    ----------
    n_samples : int
        Samples summarised (after the skipped ones).
    max_value, min_value : float
        Largest and smallest sample [output unit].
    max_index, min_index : int
        Their sample indices, counted from the first sample of the stream.
    rms : float
        Root mean square of the summarised samples [output unit].
    mean : float
        Their mean [output unit].
    """

    n_samples: int
    max_value: float
    max_index: int
    min_value: float
    min_index: int
    rms: float
    mean: float


def stream_output_summary(
    model: StateSpace | Model,
    dt: float,
    chunks: Iterable[tuple[np.ndarray, np.ndarray | None]],
    *,
    output: int | str = "dq",
    x0: object = None,
    skip_samples: int = 0,
) -> OutputSummary:
    """Peak and RMS of one output over a stream of input chunks, in memory of one chunk.

    Parameters
    ----------
    model : StateSpace or Model
    dt : float
        Sample step [s].
    chunks : iterable of (eta, deta)
        Consecutive input pieces: eta [m] and its exact derivative [m/s] (None when the output
        has no eta' term, e.g. z).
    output : int or str
        Output index or name (default ``"dq"`` [N]).
    x0 :
        Initial state at the first sample, as in :func:`wrdyn.timedomain.simulate_lti`.
    skip_samples : int
        Leading samples left out of the summary (a settling lead-in).

    Returns
    -------
    OutputSummary
    """
    filt = OutputFilter.from_model(model, dt, output)
    zi = None
    seen, n = 0, 0
    total = squares = 0.0
    best = (-math.inf, -1, math.inf, -1)
    buf = None
    for eta, deta in chunks:
        eta = np.asarray(eta, dtype=float)
        if zi is None:
            zi = filt.initial_state(x0, float(eta[0]))
        if filt.e != 0.0 and deta is None:
            raise ValueError(f"output {output!r} needs eta' in every chunk")
        if buf is None or buf.size < eta.size:
            buf, sq = np.empty(eta.size), np.empty(eta.size)
        y, zi = filt.run(eta, deta, zi, out=buf[: eta.size])
        keep = y[max(0, skip_samples - seen) :]
        offset = seen + (y.size - keep.size)
        seen += y.size
        if keep.size == 0:
            continue
        n += keep.size
        total += float(np.sum(keep))
        squares += float(np.sum(np.multiply(keep, keep, out=sq[: keep.size])))  # no BLAS threads
        kmax, kmin = int(np.argmax(keep)), int(np.argmin(keep))
        if keep[kmax] > best[0]:
            best = (float(keep[kmax]), offset + kmax, best[2], best[3])
        if keep[kmin] < best[2]:
            best = (best[0], best[1], float(keep[kmin]), offset + kmin)
    if n == 0:
        raise ValueError("no samples to summarise (empty stream or all skipped)")
    return OutputSummary(n, best[0], best[1], best[2], best[3], math.sqrt(squares / n), total / n)
