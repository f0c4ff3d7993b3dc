"""Assess whole files: every section of every file, for every vehicle and speed, on a scheduler.

The library side of ``wrdyn assess``: plain arguments in, one table row per section x channel x
piece x vehicle x speed out. The unit of work is one FILE (:class:`FileTask`): it is read and
assessed where the task runs (on a Dask worker, or here), and only its rows and warning lines come
back, so the driver never holds a file. BLAS/OpenMP threads are pinned to one inside each task
(in this process too), so the table is the same floats on every scheduler. A file that cannot be
read or planned is rejected whole (``on_rejected`` gets its one-line message); the others are
assessed.
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
import sys
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from ..excitations import RecordingFormat
from ..excitations.reconstruct import DEFAULT_RECONSTRUCTION
from ..excitations.recording import MAX_STEP_M
from ..excitations.waveband import filter_waveband
from ..scenarios.measured import coarse_sampling_warning
from ..units import KMH
from ..validation import WorkTooLarge, check_samples
from .cases import case_plan, overridden, speeds_of, varies
from .chunks import Section, chunk_tasks
from .input import read_sections
from .plan import SPEED_RESOLUTION_KMH
from .rows import force_warnings, section_rows, window_rows
from .scheduler import SchedulerLost
from .stats import merge_partials
from .vehicles import Vehicle

__all__ = ["FileResult", "FileTask", "assess_files", "case_plan", "one_thread", "section_key"]


_PIN_LOCK = threading.Lock()
_PIN = {"depth": 0, "limiter": None}


_CONTROLLER: dict = {"modules": -1, "controller": None}


def _thread_pools():
    """threadpoolctl's controller of the BLAS/OpenMP libraries loaded, kept while no module has
    been imported since it was made (a library is loaded only with a module's import): finding
    the libraries costs ~1.5 ms, more than a 1 km file's statistics, and every file task pins."""
    from threadpoolctl import ThreadpoolController

    if _CONTROLLER["modules"] != len(sys.modules):
        _CONTROLLER["controller"] = ThreadpoolController()
        _CONTROLLER["modules"] = len(sys.modules)
    return _CONTROLLER["controller"]


@contextlib.contextmanager
def one_thread():
    """BLAS/OpenMP limited to one thread inside the block (threadpoolctl), here and on workers.

    The limit is process-wide, so concurrent tasks (a Dask worker with several threads) share one:
    the first task in sets it, the last one out restores the previous limits.
    """
    try:
        import threadpoolctl  # noqa: F401
    except ImportError:  # pragma: no cover - a runtime dependency; kept usable without it
        yield
        return
    with _PIN_LOCK:
        if _PIN["depth"] == 0:
            _PIN["limiter"] = _thread_pools().limit(limits=1)
        _PIN["depth"] += 1
    try:
        yield
    finally:
        with _PIN_LOCK:
            _PIN["depth"] -= 1
            if _PIN["depth"] == 0:
                _PIN["limiter"].restore_original_limits()
                _PIN["limiter"] = None


def section_key(source: str, section: str, channel: str, piece: int) -> tuple[str, str, str, int]:
    """What identifies a section's rows in the table (``--resume`` skips the keys present)."""
    return (str(source), str(section), str(channel), int(piece))


@dataclass(frozen=True)
class FileResult:
    """What comes back from one file: its rows, warning lines, or why it was rejected."""

    path: str
    rows: list = field(default_factory=list)
    warnings: list = field(default_factory=list)
    rejected: str | None = None
    km: float = 0.0
    samples: int = 0


def _in_band(sec: Section, band: tuple[float, float]) -> Section:
    """The section filtered to the wavelength band before the simulation (zero-phase)."""
    try:
        return dataclasses.replace(sec, values=filter_waveband(sec.values, sec.step_m, band))
    except ValueError as exc:
        raise ValueError(f"{sec.source}: section {sec.section}: {exc}") from None


def _assess(sec: Section, plans, chunk_points: int, window_points: int):
    """``(stats per plan, windows per plan)``: the chunks of one section run here, in order."""
    parts: list[list] = [[] for _ in plans]
    for task in chunk_tasks(sec, plans, chunk_points, window_points):
        for acc, part in zip(parts, task(), strict=True):
            acc.append(part)
    stats = [merge_partials(acc, plan) for acc, plan in zip(parts, plans, strict=True)]
    return stats, [[w for part in acc for w in part.windows] for acc in parts]


@dataclass(frozen=True)
class FileTask:
    """Read one file and assess every section of it (picklable; runs on a worker or here)."""

    path: str
    vehicles: tuple[Vehicle, ...]
    speeds_kmh: tuple[float, ...] | None
    chunk_m: float
    step_m: float | None = None
    max_gap_m: float | None = None
    fmt: RecordingFormat = RecordingFormat()
    max_step_m: float = MAX_STEP_M
    static_load_N: float | None = None
    done: frozenset = frozenset()
    reconstruction: str = DEFAULT_RECONSTRUCTION
    waveband_m: tuple[float, float] | None = None
    window_m: float | None = None
    speed_resolution_kmh: float = SPEED_RESOLUTION_KMH

    def __call__(self) -> FileResult:
        with one_thread():
            return self._run()

    def _check_task(self, sec: Section, plan) -> None:
        try:
            check_samples(min(self.chunk_m, sec.length_m) / plan.speed_m_s, plan.dt_s)
        except WorkTooLarge as exc:
            raise ValueError(
                f"--chunk-m {self.chunk_m:g} at {plan.speed_m_s / KMH:g} km/h: one task {exc}; "
                "shorten --chunk-m"
            ) from None

    def _run(self) -> FileResult:
        warnings: list[str] = []
        try:
            sections = read_sections(
                self.path,
                step=self.step_m,
                max_gap=self.max_gap_m,
                fmt=self.fmt,
                max_step_m=self.max_step_m,
                on_warning=warnings.append,
            )
            planned, warned = [], set()
            for sec in sections:
                if section_key(sec.source, sec.section, sec.channel, sec.piece) in self.done:
                    continue
                if self.waveband_m is not None:
                    sec = _in_band(sec, self.waveband_m)
                if self.speeds_kmh and varies(sec) and (sec.section, sec.channel) not in warned:
                    warned.add((sec.section, sec.channel))
                    warnings.append(overridden(sec, self.path))
                combos = [(veh, kmh) for veh in self.vehicles for kmh in speeds_of(sec, self.speeds_kmh)]
                res = self.speed_resolution_kmh
                plans = [case_plan(sec, veh, kmh, self.reconstruction, res) for veh, kmh in combos]
                combos = [
                    (veh, plan.speed_m_s / KMH if kmh is None else kmh)
                    for (veh, kmh), plan in zip(combos, plans, strict=True)
                ]
                for plan in plans:  # the work budget of one task, before any is made (issue 16)
                    self._check_task(sec, plan)
                planned.append((sec, combos, plans))
                for (veh, kmh), plan in zip(combos, plans, strict=True):
                    line = coarse_sampling_warning(veh.state_space(), plan.speed_range_m_s[1], sec.step_m)
                    if line and (veh.name, kmh, sec.step_m) not in warned:
                        warned.add((veh.name, kmh, sec.step_m))
                        warnings.append(f"{self.path}: vehicle {veh.name}: {line}")
        except ValueError as exc:
            return FileResult(self.path, warnings=warnings, rejected=str(exc))
        rows, km, samples = [], 0.0, 0
        for sec, combos, plans in planned:
            w_points = 0 if self.window_m is None else max(1, round(self.window_m / sec.step_m))
            try:
                stats, windows = _assess(sec, plans, max(1, round(self.chunk_m / sec.step_m)), w_points)
            except ValueError as exc:  # e.g. a section not longer than its lead-in
                return FileResult(self.path, warnings=warnings, rejected=f"{self.path}: {exc}")
            rows += section_rows(sec, combos, plans, stats, self.static_load_N, self.waveband_m)
            if self.window_m is not None:
                rows += window_rows(sec, combos, plans, windows, self.static_load_N, self.waveband_m)
            km += sec.length_m / 1000.0
            samples += sum(st.samples for st in stats)
        warnings += force_warnings(rows, self.static_load_N)
        return FileResult(self.path, rows, warnings, None, km, samples)


def assess_files(
    paths: Sequence[str | os.PathLike],
    scheduler,
    vehicles: Sequence[Vehicle],
    speeds_kmh: Sequence[float] | None,
    chunk_m: float,
    step_m: float | None = None,
    max_gap_m: float | None = None,
    *,
    unit: str | None = None,
    fmt: RecordingFormat | None = None,
    max_step_m: float = MAX_STEP_M,
    static_load_N: float | None = None,
    done: frozenset = frozenset(),
    on_file: Callable[[FileResult], None] | None = None,
    on_rejected: Callable[[ValueError], None] | None = None,
    reconstruction: str = DEFAULT_RECONSTRUCTION,
    waveband_m: tuple[float, float] | None = None,
    window_m: float | None = None,
    speed_resolution_kmh: float = SPEED_RESOLUTION_KMH,
) -> tuple[list[dict], int]:
    """Assess every section of the files ``paths`` on ``scheduler``: ``(rows, number of files rejected)``.

    Parameters
    ----------
    paths : sequence of str or path-like
        Recordings (:func:`wrdyn.assess.input.read_sections`), assessed in this order, one task each.
    scheduler
        Where the file tasks run (:func:`wrdyn.assess.scheduler.open_scheduler`); its ``map``
        yields the results in task order.
    vehicles : sequence of Vehicle
    speeds_kmh : sequence of float or None
        Speeds [km/h] for every section (they override a speed column); None: each section's
        speed column, followed along the section where it varies.
    chunk_m : float
        Chunk length [m], > 0: bounds the memory of the simulation inside a task.
    step_m : float, optional
        Resampling step [m] (default: each piece's median spacing).
    max_gap_m : float, optional
        Reject a file with a spacing larger than this [m] (default: bridge gaps).
    unit : {"m", "mm"}, optional
        Irregularity unit where the header names none (must agree with the header).
    fmt : RecordingFormat, optional
        Delimiter, decimal mark, columns and units of the recordings.
    max_step_m : float
        Warn where the irregularity changes by more than this between two samples [m].
    static_load_N : float, optional
        Static wheel load [N]: rows whose dynamic force exceeds it are flagged and warned of.
    done : frozenset
        :func:`section_key` of the sections to skip (already in a table: ``--resume``).
    on_file : callable, optional
        ``on_file(result)`` after each file (its :class:`FileResult`): progress and warnings.
    on_rejected : callable, optional
        ``on_rejected(error)`` for each rejected file; ``str(error)`` is one line naming the file.
    reconstruction : {"cubic", "linear"}
        The profile between grid points (:mod:`wrdyn.excitations.reconstruct`).
    waveband_m : (float, float), optional
        Wavelength band [m]: each section is filtered to it (zero-phase) before the simulation
        (:mod:`wrdyn.excitations.waveband`); default the whole profile.
    window_m : float, optional
        Chainage window [m]: each section's rows are followed by one row per window
        (``row = "window"``; from the end of the lead-in on, the last window may be shorter).
    speed_resolution_kmh : float
        Where ``speeds_kmh`` is None and a section's speed column varies, each grid step runs at
        its speed rounded to this [km/h] (:func:`wrdyn.assess.plan.speed_profile_plan`).

    Returns
    -------
    (rows, rejected) : (list of dict, int)
        One row per section x channel x piece x vehicle x speed, in file order; files rejected.

    Raises
    ------
    SchedulerLost
        The scheduler stopped running tasks (no workers, workers that cannot import wrdyn, the
        last worker lost); its ``rows`` hold the rows finished before.
    """
    fmt = fmt or RecordingFormat()
    if unit is not None:
        fmt = dataclasses.replace(fmt, unit=unit)
    common = (tuple(vehicles), tuple(speeds_kmh) if speeds_kmh else None, float(chunk_m), step_m, max_gap_m)
    ours = (reconstruction, waveband_m, window_m, float(speed_resolution_kmh))
    tasks = (
        FileTask(os.fspath(p), *common, fmt, max_step_m, static_load_N, frozenset(done), *ours) for p in paths
    )
    rows: list[dict] = []
    rejected = 0
    try:
        for result in scheduler.map(tasks):
            rows += result.rows
            if result.rejected is not None:
                rejected += 1
                if on_rejected is not None:
                    on_rejected(ValueError(result.rejected))
            if on_file is not None:
                on_file(result)
    except SchedulerLost as exc:
        exc.rows, exc.rejected = rows, rejected
        raise
    return rows, rejected
