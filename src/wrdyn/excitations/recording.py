"""Track recordings: the one reader of measured irregularity files, for ``wrdyn profile``,
``wrdyn assess`` and the Python API.

A recording is a CSV file, or columns separated by runs of spaces (pyarrow's reader,
:mod:`.csvtable`), with one row per sample. Its
columns are found by name in the header, or given by name or 1-based position
(:class:`RecordingFormat`):

* position along the track: ``position``, ``chainage``, ``distance``, ``x`` (default: column 1);
* one or more irregularity channels: ``irregularity``, ``eta``, ``level``, or any name with
  ``left`` or ``right`` (then the channel is called ``left`` / ``right``); default: column 2 of a
  two-column file;
* optionally ``section`` (or ``line``): the section each row belongs to (default: the file is
  one section named after it), and ``speed`` (line speed).

Units are part of the header name: ``_m``, ``_mm``, ``_km``, ``_kmh`` (``_km_per_h``),
``_m_per_s``, or in brackets, ``position [km]``. A column without a unit takes the one asked for
(``unit``, ``chainage_unit``, ``speed_unit``; defaults m, m, km/h); a header whose unit disagrees
with the one asked for is an error, never a silent factor of 1000.

Each section is split per channel and at every NaN (or empty) irregularity into pieces
(:class:`RecordedPiece`) that are assessed on their own; the gaps are reported. Positions within a
section must all rise or all fall; falling chainage is the other running direction (``reversed``).
Implausible data are reported, never clipped (:func:`plausibility`).
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass, field

import numpy as np

from ..validation import positive
from .columns import LENGTH_UNITS, SPEED_UNITS, RecordingFormat, find_columns, split_unit
from .csvtable import CsvTable, RecordingError, open_table, read_columns
from .measured import MeasuredProfile, resample_uniform

__all__ = [
    "IRREGULARITY_LIMIT_M",
    "MAX_STEP_M",
    "RecordedPiece",
    "Recording",
    "RecordingError",
    "RecordingFormat",
    "plausibility",
    "read_profile_csv",
    "read_recording",
    "split_unit",
]

#: Irregularities beyond this [m] are reported as implausible (item of issue 14: +-50 mm).
IRREGULARITY_LIMIT_M = 0.05
#: Default limit [m] of the change between two consecutive samples before it is reported.
MAX_STEP_M = 0.005


@dataclass(frozen=True, eq=False)  # holds arrays: compared by identity
class RecordedPiece:
    """One channel of one section between gaps, as read, in running order.

    Attributes
    ----------
    source, section, channel : str
        File, section id and channel name.
    piece : int
        0, 1, ... along the section: the parts between NaN gaps.
    position_m : ndarray
        Running position [m], strictly increasing: the chainage, or minus the chainage where the
        chainage falls (``reversed``), so that ``chainage = -position``.
    values_m : ndarray
        Irregularity [m].
    speed : ndarray or None
        Line speed at each sample as read (in ``speed_unit``), where the file has a speed column.
    speed_unit : {"kmh", "m_per_s"} or None
    reversed : bool
        The chainage falls along the file (the other running direction).
    gaps : tuple of (float, float)
        Every gap of this section and channel as (from, to) chainage [m].
    flags : tuple of str
        Plausibility flags (:func:`plausibility`).
    """

    source: str
    section: str
    channel: str
    piece: int
    position_m: np.ndarray = field(repr=False)
    values_m: np.ndarray = field(repr=False)
    speed: np.ndarray | None = field(default=None, repr=False)
    speed_unit: str | None = None
    reversed: bool = False
    gaps: tuple[tuple[float, float], ...] = ()
    flags: tuple[str, ...] = ()

    @property
    def speed_m_s(self) -> np.ndarray | None:
        """Line speed at each sample [m/s] (None without a speed column)."""
        return None if self.speed is None else self.speed * SPEED_UNITS[self.speed_unit]

    def chainage(self, position_m):
        """Chainage [m] of a running position [m] (``-position`` where ``reversed``)."""
        return -position_m if self.reversed else position_m


@dataclass(frozen=True, eq=False)
class Recording:
    """The pieces of one file and how it was read.

    Attributes
    ----------
    source : str
    pieces : tuple of RecordedPiece
        In file order of the sections, then channel, then piece.
    columns : dict of str to str
        Role (``position``, ``channel:<name>``, ``section``, ``speed``) -> column as written.
    units : dict of str to str
        ``irregularity``, ``chainage`` and ``speed`` units used.
    delimiter, decimal : str
    warnings : tuple of str
        One line each (gaps, plausibility), naming the file and the chainage.
    """

    source: str
    pieces: tuple[RecordedPiece, ...]
    columns: dict
    units: dict
    delimiter: str
    decimal: str
    warnings: tuple[str, ...] = ()


def _sections(t: CsvTable, sec: int | None) -> list[tuple[str, np.ndarray | slice]]:
    """``(section id, its rows in file order)`` per section, in order of first appearance.

    The rows are a slice where the section's rows are consecutive in the file (the usual layout:
    no copies of its columns), else an index array.
    """
    if sec is None:
        return [(os.path.splitext(os.path.basename(t.name))[0], slice(0, t.n_rows))]
    col = t.columns[sec]  # dictionary-encoded by the reader: codes in order of first appearance
    codes = np.asarray(col.indices.to_numpy(zero_copy_only=False))
    ids = [str(s).strip() for s in col.dictionary.to_pylist()]
    empty = [k for k, s in enumerate(ids) if not s]
    if empty:
        raise t.error(int(np.flatnonzero(codes == empty[0])[0]), "empty section")
    starts = np.flatnonzero(np.diff(codes)) + 1
    if starts.size == len(ids) - 1:  # each section one run of rows, in order of first appearance
        bounds = [0, *starts.tolist(), codes.size]
        return [(ids[k], slice(bounds[k], bounds[k + 1])) for k in range(len(ids))]
    order = np.argsort(codes, kind="stable")
    bounds = np.searchsorted(codes[order], np.arange(len(ids) + 1))
    return [(ids[k], order[bounds[k] : bounds[k + 1]]) for k in range(len(ids))]


def _first(mask: np.ndarray) -> int | None:
    """Index of the first True of ``mask``, or None (both stop at the first True)."""
    return int(np.argmax(mask)) if mask.any() else None


def _n_rows(rows: np.ndarray | slice) -> int:
    return rows.stop - rows.start if isinstance(rows, slice) else rows.size


def _row(rows: np.ndarray | slice, k: int) -> int:
    """Data row (0-based, of the file) of the ``k``-th row of a section."""
    return rows.start + k if isinstance(rows, slice) else int(rows[k])


def _check_positions(t: CsvTable, where: str, rows, x: np.ndarray, max_gap_m) -> bool:
    """Whether the section runs along falling chainage; errors name the first bad line."""
    d = np.diff(x)
    falling = bool(d.size and d[0] < 0)
    bad = np.flatnonzero(d >= 0) if falling else np.flatnonzero(d <= 0)
    if bad.size:
        k = int(bad[0]) + 1
        word = "decrease" if falling else "increase"
        here, before = float(x[k]), float(x[k - 1])  # repr of a float, not of a numpy scalar
        raise t.error(_row(rows, k), f"{where}position {here!r} m does not {word} (previous {before!r} m)")
    if max_gap_m is not None:
        over = np.flatnonzero(np.abs(d) > max_gap_m)
        if over.size:
            k = int(over[0]) + 1
            gap = f"{where}gap {abs(d[k - 1]):.6g} m exceeds max_gap {max_gap_m:.6g} m"
            raise t.error(_row(rows, k), gap)
    return falling


def _split_at_gaps(v: np.ndarray) -> list[tuple[int, int]]:
    """``[start, stop)`` of every run of at least 2 valid (non-NaN) samples."""
    ok = ~np.isnan(v)
    if ok.all():
        return [(0, v.size)]
    edges = np.diff(np.concatenate(([0], ok.astype(np.int8), [0])))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    return [(int(a), int(b)) for a, b in zip(starts, stops, strict=True) if b - a >= 2]


def _gaps(x: np.ndarray, v: np.ndarray, spans) -> tuple[tuple[float, float], ...]:
    """Every stretch without data as (from, to) chainage [m], in file order."""
    bounds = [(0, 0), *spans, (v.size, v.size)]
    out = []
    for (_, stop), (start, _) in zip(bounds[:-1], bounds[1:], strict=True):
        if start > stop:
            out.append((float(x[max(stop - 1, 0)]), float(x[min(start, v.size - 1)])))
    return tuple(out)


def _channel_pieces(name, sid, cname, x, v, speed, speed_unit, falling, max_step_m) -> tuple[list, list[str]]:
    """The pieces of one channel of one section, and the warnings (gaps, plausibility)."""
    label = f"{name}: section {sid} channel {cname}"
    spans = _split_at_gaps(v)
    if not spans:
        raise RecordingError(f"{label}: fewer than 2 samples between gaps (NaN or empty values)")
    gaps = _gaps(x, v, spans)
    lines = [
        f"{label}: gap (no data) from chainage {g0:.6g} to {g1:.6g} m; assessed in pieces" for g0, g1 in gaps
    ]
    run = -x if falling else x
    pieces = []
    for k, (a, b) in enumerate(spans):
        sp = None if speed is None else speed[a:b]
        piece = RecordedPiece(name, sid, cname, k, run[a:b], v[a:b], sp, speed_unit, falling, gaps)
        flags, found = plausibility(piece, max_step_m)
        pieces.append(dataclasses.replace(piece, flags=flags) if flags else piece)
        lines += found
    return pieces, lines


def plausibility(piece: RecordedPiece, max_step_m: float = MAX_STEP_M) -> tuple[tuple[str, ...], list[str]]:
    """``(flags, warning lines)`` of one piece: irregularity beyond +-50 mm, steps beyond ``max_step_m``.

    Nothing is changed: the data are assessed as read.
    """
    v, x = piece.values_m, piece.position_m
    label = f"{piece.source}: section {piece.section} channel {piece.channel}"
    flags, lines = [], []
    big = np.flatnonzero(np.abs(v) > IRREGULARITY_LIMIT_M)
    if big.size:
        k = int(big[np.argmax(np.abs(v[big]))])
        flags.append("irregularity_beyond_50mm")
        lines.append(
            f"{label}: irregularity {v[k] * 1e3:.4g} mm beyond +-50 mm at chainage "
            f"{piece.chainage(x[k]):.6g} m ({big.size} samples beyond)"
        )
    steps = np.abs(np.diff(v))
    jump = np.flatnonzero(steps > max_step_m)
    if jump.size:
        k = int(jump[np.argmax(steps[jump])])
        flags.append("step_beyond_limit")
        lines.append(
            f"{label}: step {steps[k] * 1e3:.4g} mm between samples at chainage "
            f"{piece.chainage(x[k]):.6g}..{piece.chainage(x[k + 1]):.6g} m, beyond the limit "
            f"{max_step_m * 1e3:g} mm ({jump.size} steps beyond)"
        )
    return tuple(flags), lines


def read_recording(
    path: str | os.PathLike,
    fmt: RecordingFormat | None = None,
    *,
    max_gap_m: float | None = None,
    max_step_m: float = MAX_STEP_M,
) -> Recording:
    """Read one recording into its pieces (see the module docstring).

    Parameters
    ----------
    path : str or path-like
        CSV file.
    fmt : RecordingFormat, optional
        Delimiter, decimal mark, columns and units (default: from the file).
    max_gap_m : float, optional
        Refuse a spacing between consecutive positions larger than this [m] (a NaN gap is a gap
        by declaration and is not refused).
    max_step_m : float
        Report a change of the irregularity between consecutive samples beyond this [m].

    Returns
    -------
    Recording

    Raises
    ------
    RecordingError
        One line, ``"<file> line <n>: <problem>"``; the whole file is refused.
    """
    fmt = fmt or RecordingFormat()
    name = os.fspath(path)
    t = open_table(name, fmt.delimiter, fmt.decimal)
    c = find_columns(t, fmt)
    pos, chans, sec, spd, units = c.position, c.channels, c.section, c.speed, c.units
    numeric = sorted({pos, *chans, *([spd] if spd is not None else [])})
    t = read_columns(t, numeric, [sec] if sec is not None else [])
    x_scale = LENGTH_UNITS[units["chainage"]]
    x_all = t.columns[pos] * x_scale if x_scale != 1.0 else t.columns[pos]
    bad = _first(~np.isfinite(x_all))
    if bad is not None:
        raise t.error(bad, "position: expected a finite number")
    speed_all = None
    if spd is not None:
        speed_all = t.columns[spd]
        bad = _first(~(speed_all > 0) | np.isinf(speed_all))
        if bad is not None:
            raise t.error(bad, f"speed must be a number > 0, got {float(t.columns[spd][bad])!r}")
    scale = LENGTH_UNITS[units["irregularity"]]
    channel_values = [t.columns[i] * scale if scale != 1.0 else t.columns[i] for i in chans]
    for v in channel_values:
        bad = _first(np.isinf(v))
        if bad is not None:
            raise t.error(bad, f"irregularity value {float(v[bad])!r} is not finite")
    pieces, warnings = [], []
    for sid, rows in _sections(t, sec):  # rows: a slice (a view, no copy) or an index array
        where = f"section {sid}: " if sec is not None else ""
        if _n_rows(rows) < 2:
            raise RecordingError(f"{name}: {where}need at least 2 data lines, found {_n_rows(rows)}")
        x = x_all[rows]
        falling = _check_positions(t, where, rows, x, max_gap_m)
        speed = None if speed_all is None else speed_all[rows]
        for cname, values in zip(c.channel_names, channel_values, strict=True):
            v = values[rows]
            new, lines = _channel_pieces(name, sid, cname, x, v, speed, units["speed"], falling, max_step_m)
            pieces += new
            warnings += lines
    return Recording(name, tuple(pieces), c.labels, units, t.delimiter, t.decimal, tuple(warnings))


def read_profile_csv(
    path: str | os.PathLike,
    unit: str | None = None,
    *,
    step: float | None = None,
    max_gap: float | None = None,
    fmt: RecordingFormat | None = None,
) -> MeasuredProfile:
    """Read a recording of one section, one channel and no gap as a :class:`MeasuredProfile`.

    The reader is :func:`read_recording`; the piece is resampled onto the uniform grid
    ``x0 + j*step`` by :func:`resample_uniform` (``step`` default: the median spacing). Where the
    chainage falls, the profile's positions are minus the chainage.

    Parameters
    ----------
    path : str or path-like
    unit : {"m", "mm"}, optional
        Irregularity unit (default: the header's, else m; must agree with the header).
    step : float, optional
        Grid step [m].
    max_gap : float, optional
        Largest allowed spacing between consecutive positions [m].
    fmt : RecordingFormat, optional
        Delimiter, decimal mark, columns and the other units.

    Raises
    ------
    RecordingError
        ``"<file> line <n>: <problem>"``; also where the file holds more than one piece
        (sections, channels or NaN gaps: read those with :func:`read_recording`).
    """
    fmt = dataclasses.replace(fmt or RecordingFormat(), **({"unit": unit} if unit is not None else {}))
    if step is not None:
        step = float(positive(step, "step"))
    if max_gap is not None:
        max_gap = float(positive(max_gap, "max_gap"))
    rec = read_recording(path, fmt, max_gap_m=max_gap)
    if len(rec.pieces) != 1:
        raise RecordingError(
            f"{rec.source}: {len(rec.pieces)} pieces (sections, channels or NaN gaps); "
            "read_profile_csv reads one: use read_recording"
        )
    (piece,) = rec.pieces
    return resample_uniform(piece.position_m, piece.values_m, step, rec.source)
