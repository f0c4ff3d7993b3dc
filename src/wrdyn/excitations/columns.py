"""Columns of a recording: which column is what (by header name or as given) and in which unit.

Units are part of the header name: ``_m``, ``_mm``, ``_km``, ``_kmh`` (``_km_per_h``),
``_m_per_s``, or in brackets, ``position [km]``. A column without a unit takes the unit asked
for; a header whose unit disagrees with the one asked for is an error.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from .csvtable import CsvTable, RecordingError

__all__ = ["LENGTH_UNITS", "SPEED_UNITS", "Columns", "RecordingFormat", "find_columns", "split_unit"]

LENGTH_UNITS = {"m": 1.0, "mm": 1e-3, "km": 1e3}
SPEED_UNITS = {"kmh": 1.0 / 3.6, "m_per_s": 1.0}
_ALIASES = {"km_per_h": "kmh", "km_h": "kmh", "m_s": "m_per_s", "mps": "m_per_s"}
_SUFFIXES = sorted([*LENGTH_UNITS, *SPEED_UNITS, *_ALIASES], key=len, reverse=True)

_POSITION = {"position", "chainage", "distance", "x", "pos", "kilometrage", "mileage"}
_SECTION = {"section", "line", "section_id", "segment"}
_SPEED = {"speed", "line_speed", "v", "velocity"}
_CHANNEL = {"irregularity", "eta", "level", "longitudinal_level", "profile", "z", "left", "right"}


def split_unit(name: str) -> tuple[str, str | None]:
    """``(base, unit)`` of a header name: ``"irregularity_mm"`` -> ``("irregularity", "mm")``.

    ``unit`` is one of ``m``, ``mm``, ``km``, ``kmh``, ``m_per_s`` (aliases ``km_per_h``, ``km_h``,
    ``m_s``), or None where the name carries none. ``"position [km]"`` also works.
    """
    n = re.sub(r"\s+", "_", name.strip().lower()).replace("/", "_per_")
    m = re.fullmatch(r"(.*?)_*[\[(]([^\])]+)[\])]", n)
    if m:
        base, unit = m.group(1), m.group(2).strip("_")
        return base, _ALIASES.get(unit, unit)
    for suffix in _SUFFIXES:
        if n.endswith("_" + suffix) and len(n) > len(suffix) + 1:
            return n[: -len(suffix) - 1], _ALIASES.get(suffix, suffix)
    return n, None


def _is_channel(base: str) -> bool:
    return (
        base in _CHANNEL
        or base.startswith(("irregularity", "level", "eta_"))
        or "left" in base
        or "right" in base
    )


def _channel_name(base: str) -> str:
    return "left" if "left" in base else "right" if "right" in base else base


@dataclass(frozen=True)
class RecordingFormat:
    """How to read a recording; every field None means: from the header, else the default.

    Attributes
    ----------
    delimiter : str, optional
        Field delimiter: ``,`` ``;`` tab ``|`` or ``"whitespace"`` (runs of spaces and tabs); default
        guessed (:func:`wrdyn.excitations.csvtable.detect_format`).
    decimal : {".", ","}, optional
        Decimal mark (default: ``,`` where the delimiter is not a comma and the data hold commas).
    position, section, speed : str or int, optional
        The column by header name or 1-based position.
    channels : tuple of str or int
        Irregularity columns (default: every column whose name says so, else column 2).
    unit : {"m", "mm"}, optional
        Irregularity unit (default: the header's, else m); must agree with the header.
    chainage_unit : {"m", "km"}, optional
        Position unit (default: the header's, else m); must agree with the header.
    speed_unit : {"kmh", "m_per_s"}, optional
        Speed unit (default: the header's, else km/h); must agree with the header.
    """

    delimiter: str | None = None
    decimal: str | None = None
    position: str | int | None = None
    channels: tuple[str | int, ...] = ()
    section: str | int | None = None
    speed: str | int | None = None
    unit: str | None = None
    chainage_unit: str | None = None
    speed_unit: str | None = None


def _index(t: CsvTable, spec: str | int, what: str) -> int:
    text = str(spec).strip()
    if text.isdigit():
        i = int(text) - 1
        if not 0 <= i < t.n_fields:
            raise RecordingError(f"{t.name}: {what} column {text} is beyond the {t.n_fields} columns")
        return i
    names = [h.strip().lower() for h in t.header or ()]
    if text.lower() not in names:
        have = ", ".join(t.header) if t.header else "no header"
        raise RecordingError(f"{t.name}: no {what} column {text!r} (columns: {have})")
    return names.index(text.lower())


def _refuse_shared_columns(t: CsvTable, roles: list[tuple[str, int | None]]) -> None:
    """One column cannot be two things (e.g. ``--section-column 1`` on the position column)."""
    seen: dict[int, str] = {}
    for what, i in roles:
        if i is None:
            continue
        if i in seen:
            raise RecordingError(
                f"{t.name}: column {i + 1} ({_label(t, i)}) cannot be both the {seen[i]} and the {what} "
                "column; give each role its own column"
            )
        seen[i] = what


def _roles(t: CsvTable, fmt: RecordingFormat) -> tuple[int, list[int], int | None, int | None]:
    """Column indices of position, the channels, section and speed."""
    bases = [split_unit(h)[0] for h in t.header] if t.header else [""] * t.n_fields

    def find(spec, words, what):
        if spec is not None:
            return _index(t, spec, what)
        return next((i for i, b in enumerate(bases) if b in words), None)

    pos = find(fmt.position, _POSITION, "position")
    pos = 0 if pos is None else pos
    sec = find(fmt.section, _SECTION, "section")
    spd = find(fmt.speed, _SPEED, "speed")
    if spd is None and t.header and fmt.speed is None:
        spd = next((i for i, h in enumerate(t.header) if split_unit(h)[1] in SPEED_UNITS), None)
    if fmt.channels:
        chans = [_index(t, c, "irregularity") for c in fmt.channels]
    else:
        taken = {pos, sec, spd}
        chans = [i for i, b in enumerate(bases) if i not in taken and _is_channel(b)]
        if not chans and t.n_fields == 2:
            chans = [1 - pos]
    _refuse_shared_columns(
        t, [("position", pos), ("section", sec), ("speed", spd)] + [("irregularity", c) for c in chans]
    )
    if not chans:
        have = ", ".join(t.header) if t.header else f"{t.n_fields} columns"
        where = f"{t.name} line {t.header_line}" if t.header else t.name
        raise RecordingError(
            f"{where}: no irregularity column (columns: {have}); "
            "name it irregularity_mm or give --irregularity-column"
        )
    return pos, chans, sec, spd


def _unit(t: CsvTable, i: int, given: str | None, allowed: dict, what: str, default: str) -> str:
    header_unit = split_unit(t.header[i])[1] if t.header else None
    if given is not None and given not in allowed:
        raise RecordingError(f"{what} unit must be one of {', '.join(allowed)}, got {given!r}")
    if header_unit is not None and header_unit not in allowed:
        raise RecordingError(
            f"{t.name} line {t.header_line}: column {t.header[i]!r}: unit {header_unit!r} is not a "
            f"{what} unit ({', '.join(allowed)})"
        )
    if header_unit is not None and given is not None and header_unit != given:
        raise RecordingError(
            f"{t.name} line {t.header_line}: column {t.header[i]!r} is in {header_unit} but the "
            f"{what} unit {given} was asked for: drop the unit option or correct the header"
        )
    return header_unit or given or default


def _channel_names(t: CsvTable, chans: list[int]) -> list[str]:
    if not t.header:
        return ["irregularity"] if len(chans) == 1 else [f"column_{i + 1}" for i in chans]
    names = [_channel_name(split_unit(t.header[i])[0]) for i in chans]
    return names if len(set(names)) == len(names) else [t.header[i] for i in chans]


def _label(t: CsvTable, i: int) -> str:
    return t.header[i] if t.header else f"column {i + 1}"


@dataclass(frozen=True)
class Columns:
    """The columns of one recording (0-based indices) and their units.

    ``labels`` maps each role (``position``, ``channel:<name>``, ``section``, ``speed``) to the
    column as written; ``units`` holds the ``irregularity``, ``chainage`` and ``speed`` units used.
    """

    position: int
    channels: tuple[int, ...]
    channel_names: tuple[str, ...]
    section: int | None
    speed: int | None
    units: dict
    labels: dict


def find_columns(t: CsvTable, fmt: RecordingFormat) -> Columns:
    """Which column of ``t`` is what, and in which unit (errors name the header line)."""
    pos, chans, sec, spd = _roles(t, fmt)
    irr = {_unit(t, i, fmt.unit, {"m": 1, "mm": 1}, "irregularity", "m") for i in chans}
    if len(irr) > 1:
        raise RecordingError(f"{t.name} line {t.header_line}: the channels are in different units")
    units = {
        "irregularity": irr.pop(),
        "chainage": _unit(t, pos, fmt.chainage_unit, LENGTH_UNITS, "chainage", "m"),
        "speed": _unit(t, spd, fmt.speed_unit, SPEED_UNITS, "speed", "kmh") if spd is not None else None,
    }
    names = tuple(_channel_names(t, chans))
    labels = {"position": _label(t, pos)} | {
        f"channel:{c}": _label(t, i) for c, i in zip(names, chans, strict=True)
    }
    labels |= {"section": _label(t, sec)} if sec is not None else {}
    labels |= {"speed": _label(t, spd)} if spd is not None else {}
    return Columns(pos, tuple(chans), names, sec, spd, units, labels)
