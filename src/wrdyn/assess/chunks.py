"""Sections and their chunks: the solver run over one chunk, its located peaks, and the chunk tasks.

Grid indices of chunks, cores and the lead-in are those of the vehicle's reference point (``a = 0``
of the model's wheel positions; the wheel of a one-wheel model): at index ``j`` it is at
``x0_m + j step_m``, and wheel ``i`` at ``j + a_i / step_m``. With several wheels the reference
point runs from where the rear-most wheel is on the section's first point to where the front-most
is on its last (:func:`reference_points`), so every wheel reads the recording itself.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..timedomain.grid import (
    grid_response,
    grid_statistics,
    reach,
    shared_reconstruction,
    varying_grid_response,
)
from ..timedomain.hold_wheels import wheels_grid_response
from ..timedomain.varying_wheels import varying_wheels_response
from .plan import RunPlan
from .stats import Partial, SectionStats, _sum_squares, _tails, merge_partials, tail_sizes, total_samples

__all__ = [
    "ChunkTask",
    "Section",
    "assess_chunk",
    "assess_section",
    "chunk_cores",
    "chunk_tasks",
    "force_history",
    "lead_in_points",
    "reference_points",
]


@dataclass(frozen=True, eq=False)  # holds arrays: compared by identity
class Section:
    """A section of track on a uniform grid.

    Attributes
    ----------
    section : str
        Section identifier.
    source : str
        Where it came from (file name, or ``synthetic:<seed>``).
    x0_m : float
        Position of the first grid point [m].
    step_m : float
        Grid step [m].
    values : ndarray
        Irregularity at the grid points [m], at least 2.
    speed_kmh : float or None
        Line speed from the input file [km/h], if it gave one constant speed.
    channel : str
        Irregularity channel (``left``, ``right``, ``irregularity``, ...) of a recording.
    piece : int
        Part of the section between NaN gaps (0, 1, ...).
    reversed : bool
        The recording runs along falling chainage: positions ``x0_m + j step_m`` are then minus
        the chainage (``chainage = -position``), so the simulation is the same either way.
    gaps : tuple of (float, float)
        Every gap of the recorded section and channel, (from, to) chainage [m].
    speed_m_s : ndarray or None
        Line speed at each grid point [m/s] where the recording has a speed column. Where it
        varies, grid step ``j`` runs at ``speed_m_s[j]`` (the speed at its start;
        :func:`wrdyn.assess.plan.speed_profile_plan`) unless speeds are given.
    flags : tuple of str
        Plausibility flags of the data (:func:`wrdyn.excitations.recording.plausibility`).
    """

    section: str
    source: str
    x0_m: float
    step_m: float
    values: np.ndarray = field(repr=False)
    speed_kmh: float | None = None
    channel: str = ""
    piece: int = 0
    reversed: bool = False
    gaps: tuple[tuple[float, float], ...] = ()
    speed_m_s: np.ndarray | None = field(default=None, repr=False)
    flags: tuple[str, ...] = ()

    def chainage(self, position_m):
        """Chainage [m] of a position of the simulation [m] (``-position`` where ``reversed``)."""
        return -position_m if self.reversed else position_m

    @property
    def n_points(self) -> int:
        """Number of grid points."""
        return int(self.values.size)

    @property
    def length_m(self) -> float:
        """Length ``(n_points - 1) step`` [m]."""
        return (self.n_points - 1) * self.step_m


def chunk_cores(n_points: int, chunk_points: int, start: int = 0) -> list[tuple[int, int]]:
    """Core grid-step ranges ``[s0, s1)`` of the chunks: the partition of the steps from ``start`` on."""
    steps = n_points - 1
    return [(s, min(s + chunk_points, steps)) for s in range(start, steps, chunk_points)]


def _response(values: np.ndarray, first: int, n_points: int, g0: int, g1: int, plan: RunPlan):
    """Exact response, force and filtered force over grid points ``g0..g1`` from equilibrium at ``g0``.

    ``n_points`` is the section's number of grid points (where ``values`` lie); ``g0, g1`` are
    the reference point's. Also the step [s]: one number, or that of every computation step
    where the speed varies along the section.
    """
    positions, systems = plan.vehicle.wheel_systems()
    grid = (values, first, n_points, g0, g1)  # every route takes these first
    if plan.step_speeds_m_s is not None:  # every wheel at the reference point's speeds
        kw = dict(step_m=plan.step_m, step_speeds_m_s=plan.step_speeds_m_s[g0:g1], substeps=plan.substeps)
        kw["reconstruction"] = plan.reconstruction
        if len(systems) > 1:
            resp, i_dq, dq, filt = varying_wheels_response(systems, positions, *grid, **kw)
        else:
            resp, i_dq, dq, filt = varying_grid_response(systems[0], *grid, **kw)
        return resp, i_dq, dq, filt, resp.dt_steps
    kw = _one_speed(plan)
    if len(systems) > 1:
        return *wheels_grid_response(systems, positions, *grid, **kw), plan.dt_s
    return *grid_response(systems[0], *grid, **kw), plan.dt_s


def _one_speed(plan: RunPlan) -> dict:
    """The keyword arguments of the one-speed routes (:mod:`wrdyn.timedomain.grid`) for ``plan``."""
    return dict(
        step_m=plan.step_m,
        speed_m_s=plan.speed_m_s,
        substeps=plan.substeps,
        sos=plan.sos,
        reconstruction=plan.reconstruction,
    )


def _located(extreme: tuple[float, int, float], x_first: float, h: float, dt: float) -> tuple[float, float]:
    """``(value, position [m])`` of an extreme ``(value, step, offset [s])`` of a run whose sample
    0 is at ``x_first`` [m], ``h`` [m] apart, the step ``dt`` [s] long."""
    value, step, offset = extreme
    return value, x_first + h * (step + offset / dt)


def _one_pass(values, first, n_points, g0, g1, plan: RunPlan, span, tails, x_first, h) -> Partial | None:
    """The :func:`_partial` of the run over grid points ``g0..g1`` computed in one compiled pass
    (:func:`wrdyn.timedomain.grid.grid_statistics`: the same numbers), or None where that pass
    does not apply (several wheels, a varying speed, a reconstruction that is not C2, ...)."""
    _, systems = plan.vehicle.wheel_systems()
    if plan.step_speeds_m_s is not None or len(systems) > 1:
        return None
    kw = _one_speed(plan)
    st = grid_statistics(systems[0], values, first, n_points, g0, g1, span=span, tails=tails, **kw)
    if st is None:
        return None
    (vmax, pmax), (vmin, pmin) = (_located(e, x_first, h, plan.dt_s) for e in (st.maximum, st.minimum))
    return Partial(
        samples=st.samples,
        sum_sq=st.sum_sq,
        max_value=vmax,
        max_position=pmax,
        min_value=vmin,
        min_position=pmin,
        top=st.top,
        bottom=st.bottom,
    )


def _partial(resp, i_dq, dq, filt, span, tails, x_first, h, dt) -> Partial:
    """The mergeable statistics of the samples ``c0:end`` (steps ``c0:c1``) of one response."""
    c0, c1, end = span
    core_dq, core_f = dq[c0:end], filt[c0:end]
    ext = [resp.extreme(i_dq, sign, c0, c1) for sign in (1.0, -1.0)]
    # the step's dt: one number, or (a varying speed) that of the extreme's step
    (vmax, pmax), (vmin, pmin) = (_located(e, x_first, h, dt if np.ndim(dt) == 0 else dt[e[1]]) for e in ext)
    top, bottom = _tails(core_f, *tails)
    return Partial(
        samples=int(core_dq.size),
        sum_sq=_sum_squares(core_dq),
        max_value=vmax,
        max_position=pmax,
        min_value=vmin,
        min_position=pmin,
        top=top,
        bottom=bottom,
    )


def assess_chunk(
    values: np.ndarray,
    first: int,
    n_points: int,
    core: tuple[int, int],
    x0_m: float,
    plan: RunPlan,
    lead: int = 0,
    window_points: int = 0,
    grid_points: int | None = None,
) -> Partial:
    """Statistics of one chunk core of a section for one run plan.

    Parameters
    ----------
    values : ndarray
        Section grid values [m] from grid index ``first`` on, covering the warm-up start and the
        core end, each widened by the reconstruction's reach (where they exist).
    first : int
        Grid index of ``values[0]``.
    n_points : int
        Reference points of the section (:func:`reference_points`; its grid points for one wheel).
    core : (int, int)
        Core grid-step range ``[s0, s1)``, ``s0 >= plan.warmup_points``.
    x0_m : float
        Position of grid point 0 [m].
    plan : RunPlan
    lead : int
        The section's first counted grid step (its lead-in, :func:`lead_in_points`).
    window_points : int
        With > 0, also the statistics of each window of this many grid steps from ``lead`` on
        (``Partial.windows``; the core must hold whole windows, except the section's last).
    grid_points : int, optional
        Grid points of the whole section, where ``values`` lie (default ``n_points``).

    Returns
    -------
    Partial
    """
    s0, s1 = core
    m = plan.substeps
    g0 = s0 - plan.warmup_points
    if g0 < plan.wheel_extent[0]:
        raise ValueError(f"core {core} starts inside the lead-in of {plan.warmup_points} grid steps")
    h, x_first = plan.step_m / m, x0_m + g0 * plan.step_m

    def span(a: int, b: int) -> tuple[int, int, int]:  # grid steps [a, b) -> sample indices
        return (a - g0) * m, (b - g0) * m, (b - g0) * m + (1 if b == n_points - 1 else 0)

    tails = tail_sizes(total_samples(n_points - lead, m))
    if window_points <= 0:  # the chunk's statistics only: in one pass where that applies
        part = _one_pass(
            values, first, grid_points or n_points, g0, s1, plan, span(s0, s1), tails, x_first, h
        )
        if part is not None:
            return part
    resp, i_dq, dq, filt, dt = _response(values, first, grid_points or n_points, g0, s1, plan)
    part = _partial(resp, i_dq, dq, filt, span(s0, s1), tails, x_first, h, dt)
    if window_points > 0:
        wins = []
        for a in range(s0, s1, window_points):
            b = min(a + window_points, s1)
            n_w = total_samples(b - a + 1, m) - (0 if b == n_points - 1 else 1)
            w = _partial(resp, i_dq, dq, filt, span(a, b), tail_sizes(n_w), x_first, h, dt)
            wins.append((x0_m + a * plan.step_m, x0_m + b * plan.step_m, w))
        part.windows = tuple(wins)
    return part


def force_history(section: Section, plan: RunPlan) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The whole section in one run: ``(position [m], force [N], 20 Hz filtered force [N])``.

    The same computation as a single chunk, from equilibrium at the section start: the first
    ``plan.warmup_m`` are its lead-in (not counted by the statistics). For plots and checks.
    Positions are the reference point's (with several wheels: from the rear-most wheel's overhang
    to the front-most's before the end).
    """
    rear, front = plan.wheel_extent
    n = section.n_points
    _, _, dq, filt, _ = _response(section.values, 0, n, rear, n - 1 - front, plan)
    x = section.x0_m + rear * plan.step_m + (plan.step_m / plan.substeps) * np.arange(dq.size)
    return x, dq, filt


def lead_in_points(plans: Sequence[RunPlan]) -> int:
    """The section's lead-in [grid steps]: the longest warm-up of its plans.

    Each section starts from static equilibrium at its first value; the start-up transient
    decays like a chunk seam's (:mod:`wrdyn.assess.plan`), so nothing before this grid step is
    counted, for every plan alike (the rows of one section cover the same track). A vehicle with
    several wheels starts with its rear-most wheel on the first grid point: its reference point
    is that wheel's overhang further on, and the warm-up counts from there.
    """
    return max(p.wheel_extent[0] + p.warmup_points for p in plans)


def reference_points(n_points: int, plans: Sequence[RunPlan]) -> int:
    """Grid points the reference point runs over: up to where the front-most wheel of every plan's
    vehicle is on the section's last point (``n_points`` for one-wheel vehicles)."""
    return n_points - max(p.wheel_extent[1] for p in plans)


@dataclass(frozen=True, eq=False)  # holds arrays: compared by identity
class ChunkTask:
    """One chunk of one section for several run plans: the unit of work a scheduler ships.

    ``values`` is the slice of the section that the chunk needs (from grid index ``first``);
    ``lead`` is the section's first counted grid step.
    """

    section: str
    index: int
    n_points: int
    core: tuple[int, int]
    x0_m: float
    first: int
    values: np.ndarray = field(repr=False)
    plans: tuple[RunPlan, ...]
    lead: int = 0
    window_points: int = 0
    grid_points: int | None = None  # the section's grid points (n_points: the reference point's)

    def __call__(self) -> list[Partial]:
        args = (self.values, self.first, self.n_points, self.core, self.x0_m)
        with shared_reconstruction():  # the slice's spline once for every plan
            return [
                assess_chunk(*args, p, self.lead, self.window_points, self.grid_points) for p in self.plans
            ]


def chunk_tasks(
    section: Section, plans: Sequence[RunPlan], chunk_points: int, window_points: int = 0
) -> list[ChunkTask]:
    """The chunk tasks of a section, each with the slice of grid values it needs.

    The cores partition the grid steps after the lead-in (:func:`lead_in_points`). With
    ``window_points > 0`` each task also gives the statistics of the windows of that many grid
    steps from the lead-in on, and the chunk length is rounded up to whole windows.

    Parameters
    ----------
    section : Section
    plans : sequence of RunPlan
        One per vehicle and speed, all for ``section.step_m``.
    chunk_points : int
        Core length of a chunk in grid steps, >= 1.
    window_points : int
        Window length in grid steps (0: no windows).

    Raises
    ------
    ValueError
        A bad ``chunk_points``, a plan for another step, or a section not longer than its lead-in.
    """
    if int(chunk_points) < 1:
        raise ValueError(f"chunk_points must be >= 1, got {chunk_points!r}")
    if any(p.step_m != section.step_m for p in plans):
        raise ValueError(f"section {section.section}: every plan must be for its step {section.step_m} m")
    n_grid = section.n_points
    n = reference_points(n_grid, plans)
    lead = lead_in_points(plans)
    if lead >= n - 1:
        overhang = "" if n == n_grid else f" and the wheels' overhang {(n_grid - n) * section.step_m:g} m"
        raise ValueError(
            f"section {section.section}: {section.length_m:g} m is not longer than its lead-in "
            f"{lead * section.step_m:g} m{overhang} (the start-up transient must decay before statistics "
            "count)"
        )
    margin = max(reach(p.reconstruction) for p in plans)
    w = int(window_points)
    if w > 0:
        chunk_points = w * -(-int(chunk_points) // w)
    tasks = []
    for i, (s0, s1) in enumerate(chunk_cores(n, int(chunk_points), lead)):
        lo, hi = max(0, s0 - lead - margin), min(n_grid - 1, s1 + (n_grid - n) + margin)
        values = np.ascontiguousarray(section.values[lo : hi + 1])
        core = (s0, s1)
        tasks.append(
            ChunkTask(section.section, i, n, core, section.x0_m, lo, values, tuple(plans), lead, w, n_grid)
        )
    return tasks


def assess_section(section: Section, plans: Sequence[RunPlan], chunk_points: int) -> list[SectionStats]:
    """Assess one section for every plan, chunk by chunk in this process.

    Memory is bounded by the chunk length (plus the section's grid values).

    Parameters
    ----------
    section : Section
    plans : sequence of RunPlan
    chunk_points : int
        Core length of a chunk in grid steps; ``>= n_points - 1`` runs the section whole.

    Returns
    -------
    list of SectionStats
        One per plan, in the order of ``plans``.
    """
    parts: list[list[Partial]] = [[] for _ in plans]
    for task in chunk_tasks(section, plans, chunk_points):
        for acc, part in zip(parts, task(), strict=True):
            acc.append(part)
    return [merge_partials(acc, plan) for acc, plan in zip(parts, plans, strict=True)]
