"""A profile sampled on a uniform grid, run at one speed: the rule shared by ``wrdyn profile``,
``wrdyn assess`` and the Python API's measured-profile route.

* **Reconstruction**: between grid points the profile is the stated one
  (:mod:`wrdyn.excitations.reconstruct`; default the cubic spline), and the solver is exact for it
  (:mod:`wrdyn.timedomain.hold`), so the force is the model's force of that profile at any time.
* **Computation step**: the grid step is divided into ``substeps`` so that every period of the
  fastest mode has at least :data:`SAMPLES_PER_PERIOD` samples (for the candidate peaks, the RMS
  and the percentiles; the peaks themselves are then located on the continuous response).
* **Start-up and seams**: a run starts from static equilibrium at its first value. The mismatch
  of that state decays as a free response of the cascade solver + 20 Hz low-pass; the lead-in is
  the number of steps after which the error of the force and of the filtered force is at most
  ``TRANSIENT_TOL`` times the mismatch's force scale, by the output-weighted modal bound
  ``sum_i |c_out v_i| |w_i^T e0| |lam_i|^N`` with every state scaled by its stationary size
  (:mod:`wrdyn.timedomain.leadin`), rounded up to grid steps. Nothing before it is counted; the
  same length is the warm-up before each chunk of a long section. The undamped model never
  forgets its start and is refused.
"""

from __future__ import annotations

import math
import threading
from contextlib import contextmanager
from functools import lru_cache

import numpy as np

from ..excitations.reconstruct import SPLINE_MARGIN, PolyInput, check_reconstruction, segment_polynomials
from .butterworth import lowpass_sos, sections_steady_state
from .hold import HoldResponse, simulate_hold
from .statespace import StateSpace
from .steps import time_step

__all__ = [
    "LOWPASS_HZ",
    "LOWPASS_ORDER",
    "SAMPLES_PER_PERIOD",
    "SPEED_RESOLUTION_KMH",
    "TRANSIENT_TOL",
    "grid_response",
    "grid_statistics",
    "grid_steps",
    "lowpass",
    "lowpass_force",
    "quantised_speeds",
    "reach",
    "shared_reconstruction",
    "speed_runs",
    "transient_steps",
    "varying_grid_response",
]

TRANSIENT_TOL = 1e-10  # start-up / seam force error bound relative to the mismatch's force scale
SAMPLES_PER_PERIOD = 10  # samples per period of the fastest mode: sampled peak within 5 %, then refined
LOWPASS_HZ = 20.0  # EN 14363-style low-pass of the force before the percentile
LOWPASS_ORDER = 4


def grid_steps(ss: StateSpace, speed_m_s: float, step_m: float) -> tuple[int, float]:
    """``(substeps, dt [s])``: computation samples per grid step and their step (module docstring)."""
    grid_dt = step_m / speed_m_s
    substeps = max(1, math.ceil(grid_dt / time_step(ss, points_per_period=SAMPLES_PER_PERIOD) - 1e-9))
    return substeps, grid_dt / substeps


def lowpass(dt: float) -> np.ndarray:
    """The 20 Hz Butterworth low-pass as second-order sections at ``1/dt`` [Hz] (bilinear,
    prewarped: ``scipy.signal.butter(..., output="sos")``, :mod:`wrdyn.timedomain.butterworth`)."""
    if 1.0 / dt <= 2.0 * LOWPASS_HZ:
        raise ValueError(f"computation rate {1 / dt:.3g} Hz is too low for the {LOWPASS_HZ:g} Hz low-pass")
    return lowpass_sos(LOWPASS_ORDER, LOWPASS_HZ, 1.0 / dt)


def transient_steps(
    ss: StateSpace, dt: float, sos: np.ndarray, tol: float = TRANSIENT_TOL, inputs: np.ndarray | None = None
) -> int:
    """Computation steps after which an initial-state mismatch of solver + filter moves the force
    and the filtered force by at most ``tol`` times the mismatch's force scale.

    The output-weighted modal bound of :mod:`wrdyn.timedomain.leadin` (states scaled by their
    stationary size under a white track slope, the force scale that of the force they carry).

    Parameters
    ----------
    ss : StateSpace
    dt : float
        Computation step [s].
    sos : ndarray
        The low-pass (:func:`lowpass`) at ``1/dt``.
    tol : float
        Relative tolerance [1] (:data:`TRANSIENT_TOL`).
    inputs : ndarray, optional
        (n, wheels): every wheel's input column of a model with several wheels (default ``ss.B``).
    """
    from .leadin import lead_in_steps

    return lead_in_steps(ss, dt, sos, float(tol), inputs)


def reach(reconstruction: str) -> int:
    """Grid points beyond a slice that its reconstruction reads (the spline's reach)."""
    return SPLINE_MARGIN if check_reconstruction(reconstruction) != "linear" else 0


def pad_lead_in(
    values: np.ndarray, lead_in: str, n_pre: int, x0_m: float, step_m: float, needed: str
) -> tuple[np.ndarray, float]:
    """``(values, x_start)``: with ``lead_in == "level"`` the first value repeated ``n_pre`` times
    before them (level track) and the padded first point's position [m]; otherwise the values as
    they are, refused in one line where ``n_pre`` leaves no sample to count (``needed`` names the
    lead-in's length, e.g. ``"9 m at 120 km/h"``)."""
    if lead_in == "level":
        return np.concatenate((np.full(n_pre, values[0]), values)), x0_m - n_pre * step_m
    if n_pre >= values.size - 1:
        raise ValueError(
            f"profile of {(values.size - 1) * step_m:g} m is not longer than its lead-in {needed} "
            "(--lead-in level, lead_in='level' in Python, if level track precedes it)"
        )
    return values, x0_m


def chunk_polynomials(
    values: np.ndarray, first: int, n_points: int, g0: int, g1: int, step_m: float, reconstruction: str
) -> np.ndarray:
    """The reconstruction's polynomials (g1 - g0, 4) of the grid steps ``g0 .. g1 - 1``, from the
    chunk's ``values`` starting at grid point ``first`` (they must reach :func:`reach` points
    beyond the steps on each side where the section has them).

    The reconstruction is that of the whole slice ``values`` (at least the reach beyond the steps,
    so the whole section's to rounding), computed once per slice and shared by every plan that
    runs on it (each vehicle and speed of a chunk task: the same array)."""
    r = reach(reconstruction)
    lo, hi = max(0, g0 - r), min(n_points - 1, g1 + r)
    if first > lo or first + values.size - 1 < hi:
        raise ValueError(f"chunk values cover grid {first}..{first + values.size - 1}, need {lo}..{hi}")
    return _slice_polynomials(values, float(step_m), reconstruction)[g0 - first : g1 - first]


_SHARED = threading.local()  # .slice inside shared_reconstruction(): (copy, array, step, kind, polynomials)


@contextmanager
def shared_reconstruction():
    """Within this block, :func:`chunk_polynomials` reconstructs a slice once and shares it with
    every later call on the same values (a chunk task: several vehicles and speeds on one slice;
    values compared by value, one pass, ~1 % of the spline, or found at once where they are the
    same array object, which must not be written in place within the block). Per thread (a Dask
    worker may run tasks in several threads); not reentrant."""
    _SHARED.slice = None
    try:
        yield
    finally:
        del _SHARED.slice


def _slice_polynomials(values: np.ndarray, step_m: float, reconstruction: str) -> np.ndarray:
    """:func:`segment_polynomials` of the whole slice (shared within :func:`shared_reconstruction`)."""
    if not hasattr(_SHARED, "slice"):
        return segment_polynomials(values, step_m, reconstruction)
    if _SHARED.slice is not None:
        v, given, h, kind, coef = _SHARED.slice
        if h == step_m and kind == reconstruction and v.shape == values.shape:
            if values is given or np.array_equal(v, values):  # the task's own array: no pass
                return coef
    coef = segment_polynomials(values, step_m, reconstruction)
    _SHARED.slice = (np.array(values, dtype=float), values, step_m, reconstruction, coef)
    return coef


def grid_response(
    ss: StateSpace,
    values: np.ndarray,
    first: int,
    n_points: int,
    g0: int,
    g1: int,
    *,
    step_m: float,
    speed_m_s: float,
    substeps: int,
    reconstruction: str,
    sos: np.ndarray | None = None,
    all_outputs: bool = False,
) -> tuple[HoldResponse, int, np.ndarray, np.ndarray | None]:
    """Exact response over grid points ``g0..g1`` of a section, from equilibrium at ``g0``.

    Parameters
    ----------
    ss : StateSpace
    values : ndarray
        Section values [m] from grid index ``first`` on; they must cover ``g0 - reach`` to
        ``g1 + reach`` (:func:`reach`) where those exist.
    first, n_points, g0, g1 : int
        Grid index of ``values[0]``, grid points of the whole section, the run's first and last.
    step_m, speed_m_s : float
        Grid step [m] and V [m/s].
    substeps : int
        Computation samples per grid step.
    reconstruction : {"cubic", "linear"}
    sos : ndarray, optional
        The low-pass (:func:`lowpass`); started in its steady state for the first force.
    all_outputs : bool
        Every output of the model at the samples (default: the force only).

    Returns
    -------
    (response, force output index, force [N] at the samples, filtered force [N] or None)
    """
    coef = chunk_polynomials(values, first, n_points, g0, g1, step_m, reconstruction)
    i_dq = ss.output_index(ss.force_output)
    dt = step_m / (substeps * speed_m_s)
    d = PolyInput(coef, step_m, substeps, speed_m_s)
    outputs = None if all_outputs else (i_dq,)
    resp = simulate_hold(ss, dt, d, outputs=outputs, continuous=reconstruction == "cubic")
    dq = resp.y[i_dq]
    return resp, i_dq, dq, None if sos is None else lowpass_force(sos, dq)


def grid_statistics(
    ss: StateSpace,
    values: np.ndarray,
    first: int,
    n_points: int,
    g0: int,
    g1: int,
    *,
    step_m: float,
    speed_m_s: float,
    substeps: int,
    reconstruction: str,
    sos: np.ndarray,
    span: tuple[int, int, int],
    tails: tuple[int, int],
):
    """The force statistics of :func:`grid_response`'s run over the samples ``span`` in one
    compiled pass (:mod:`wrdyn.timedomain.onepass`: the same numbers, no arrays per sample), or
    None where that pass does not apply (a reconstruction that is not C2, no safe modal form).

    ``span`` is ``(c0, c1, end)`` [samples]: extremes on the steps ``c0 .. c1 - 1``, the sum of
    squares and the ``tails`` (largest, smallest filtered forces kept) over ``c0 .. end - 1``.
    Returns a :class:`wrdyn.timedomain.onepass.PassStatistics` or None.
    """
    from .onepass import one_pass_statistics

    if reconstruction != "cubic" or np.shape(sos) != (2, 6):
        return None
    coef = chunk_polynomials(values, first, n_points, g0, g1, step_m, reconstruction)
    sos = np.ascontiguousarray(sos, dtype=float)
    zi = _steady_state(sos.tobytes(), sos.shape[0])
    return one_pass_statistics(ss, PolyInput(coef, step_m, substeps, speed_m_s), sos, zi, span, tails)


def lowpass_force(sos: np.ndarray, force: np.ndarray) -> np.ndarray:
    """The force [N] through the low-pass ``sos`` (:func:`lowpass`), started in its steady state
    for the first value (``scipy.signal.sosfilt`` with ``sosfilt_zi * force[0]``, compiled)."""
    from .kernel import sos_filter  # numba: only on the routes that run it

    sos = np.ascontiguousarray(sos, dtype=float)
    zi = _steady_state(sos.tobytes(), sos.shape[0]) * force[0]
    return sos_filter(sos, np.ascontiguousarray(force, dtype=float), zi)


@lru_cache(maxsize=64)
def _steady_state(sos: bytes, n: int) -> np.ndarray:
    """The sections' steady state for a unit input (``scipy.signal.sosfilt_zi``), cached (one per plan)."""
    return sections_steady_state(np.frombuffer(sos).reshape(n, 6))


# ---------------------------------------------------------------------------------------------
# a speed that varies along the section: runs of one speed each, the state carried across
# ---------------------------------------------------------------------------------------------
#: Resolution of a varying line speed [km/h]: each grid step runs at its speed rounded to this, so
#: a section has few distinct speeds (one exact step matrix each) and long runs of one speed.
SPEED_RESOLUTION_KMH = 0.1


def quantised_speeds(speed_m_s: np.ndarray, resolution_kmh: float = SPEED_RESOLUTION_KMH) -> np.ndarray:
    """Speeds [m/s] rounded to ``resolution_kmh`` [km/h] (a multiple of it, at least one)."""
    res = float(resolution_kmh) / 3.6
    return np.maximum(np.round(np.asarray(speed_m_s, dtype=float) / res), 1.0) * res


def speed_runs(step_speeds: np.ndarray) -> list[tuple[int, int]]:
    """Grid-step ranges ``[a, b)`` of equal speed, in order (the partition of the steps)."""
    cut = np.flatnonzero(np.diff(step_speeds) != 0.0) + 1
    edges = np.concatenate(([0], cut, [step_speeds.size]))
    return [(int(a), int(b)) for a, b in zip(edges[:-1], edges[1:], strict=True)]


def varying_grid_response(
    ss: StateSpace,
    values: np.ndarray,
    first: int,
    n_points: int,
    g0: int,
    g1: int,
    *,
    step_m: float,
    step_speeds_m_s: np.ndarray,
    substeps: int,
    reconstruction: str,
    filtered: bool = True,
    all_outputs: bool = False,
) -> tuple[object, int, np.ndarray, np.ndarray | None]:
    """:func:`grid_response` where each grid step runs at its own speed.

    The grid and its reconstruction are those of one speed; grid step ``g`` is run at
    ``step_speeds_m_s[g - g0]`` (piecewise constant per step, ``dt = step / (substeps V)``), exactly.
    One speed throughout: the one-speed solver (:func:`simulate_hold`, its numbers bit for bit).
    Otherwise one time-varying modal recursion over all steps
    (:func:`wrdyn.timedomain.varying.varying_response`), and the 20 Hz low-pass at each step's
    ``dt``, its analog state carried (:func:`wrdyn.timedomain.varying.varying_lowpass`); the same
    numbers as run by run (:func:`wrdyn.timedomain.runs.runs_grid_response`, the route where ``A``
    has no safe modal form) within 1e-12 of the peak (tests/test_varying_speed.py).

    Returns
    -------
    (response, force output index, force [N] at the samples, filtered force [N] or None)
    """
    from .runs import RUNS_FOR_RECURSION, runs_grid_response
    from .varying import varying_lowpass, varying_response

    speeds = np.asarray(step_speeds_m_s, dtype=float)
    if speeds.shape != (g1 - g0,) or not np.all(speeds > 0.0):
        raise ValueError(f"step_speeds_m_s must be {g1 - g0} speeds > 0 [m/s], one per grid step")
    coef = chunk_polynomials(values, first, n_points, g0, g1, step_m, reconstruction)
    i_dq = ss.output_index(ss.force_output)
    resp = None
    if np.count_nonzero(np.diff(speeds)) + 1 >= RUNS_FOR_RECURSION:
        resp = varying_response(ss, coef, step_m, substeps, speeds, None if all_outputs else (i_dq,))
    if resp is None:  # one speed (the one-speed solver), or no safe modal form of A
        return runs_grid_response(
            ss,
            coef,
            step_m=step_m,
            step_speeds_m_s=speeds,
            substeps=substeps,
            reconstruction=reconstruction,
            filtered=filtered,
            all_outputs=all_outputs,
        )
    dq = resp.y[i_dq]
    if not filtered:
        return resp, i_dq, dq, None
    # the trapezoid of each step ends on the left limit where the speed changes (as run by run)
    m = int(substeps)
    change = m * (np.flatnonzero(np.diff(speeds) != 0.0) + 1)
    end = dq[1:].copy()
    end[change - 1] = resp.y_left[i_dq][change]
    return resp, i_dq, dq, varying_lowpass(dq, resp.dts, resp.dt_index, end)


def __getattr__(name: str):
    """The run-by-run route's names, kept importable from here (:mod:`wrdyn.timedomain.runs`)."""
    if name in ("RunsResponse", "_lowpass_run", "_prototype", "runs_grid_response"):
        from . import runs

        return getattr(runs, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
