"""Inputs of the network assessment: the vehicles file and the section files.

Vehicles (JSON or TOML, by the file extension)::

    {"vehicles": [{"name": "loco", "m_w_kg": 2000, "k_t_N_per_m": 1e8, "zeta": 0.1},
                  {"name": "wagon", "m_w_kg": 1500, "c_t_N_s_per_m": 60000}]}

    [[vehicles]]            # the same in TOML
    name = "loco"
    m_w_kg = 2000

Keys: ``name`` (required, unique), ``model`` (any of ``wrdyn models``; default the paper's
``wheel_track``), and the model's parameters as ``NAME_UNIT`` from its ``SPEC`` (``m_w_kg``,
``k_t_N_per_m``, ``c_t_N_s_per_m``, ``m_t_kg``, ``k_H_N_per_m``, ...), with ``zeta`` (eq. 18)
instead of the damping coefficient where the model has that ratio; a missing key takes the
model's default (the paper's 2000 kg, 1e8 N/m, zeta 0.1, 0 kg for ``wheel_track``).

Sections: any recording :func:`wrdyn.excitations.read_recording` reads (header units, delimiter,
decimal comma, column mapping, km chainage, falling chainage, several channels, NaN gaps, a speed
column), one :class:`~wrdyn.assess.chunks.Section` per section, channel and piece between gaps, each
resampled onto its uniform grid. Errors are one line, ``"<file> line <n>: <problem>"``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from collections.abc import Callable

from ..excitations import RecordedPiece, RecordingFormat, read_recording
from ..excitations.measured import grid_step, uniform_samples
from ..excitations.recording import MAX_STEP_M
from ..models import DEFAULT_MODEL, get_spec
from ..scenarios.measured_speed import grid_speeds
from .chunks import Section
from .vehicles import DEFAULT_ZETA, MODEL_ALIASES, Vehicle, vehicle_keys

__all__ = ["read_sections", "read_vehicles"]


def _load_toml(name: str) -> object:
    try:
        import tomllib  # Python >= 3.11
    except ModuleNotFoundError:
        try:
            import tomli as tomllib
        except ModuleNotFoundError:
            raise ValueError(
                f"{name}: reading TOML needs Python >= 3.11 or the tomli package; write the vehicles as JSON"
            ) from None
    with open(name, "rb") as fh:
        try:
            return tomllib.load(fh)
        except tomllib.TOMLDecodeError as exc:
            raise ValueError(f"{name}: not valid TOML ({exc})") from None


def _load_mapping(name: str) -> object:
    ext = os.path.splitext(name)[1].lower()
    if ext not in (".json", ".toml"):
        raise ValueError(f"{name}: vehicles file must end in .json or .toml")
    try:
        if ext == ".toml":
            return _load_toml(name)
        with open(name, encoding="utf-8") as fh:
            return json.load(fh)
    except OSError as exc:
        raise ValueError(f"{name}: cannot read ({exc.strerror})") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ValueError(f"{name}: not valid JSON ({exc})") from None


def _number(rec: dict, key: str, default: float, where: str) -> float:
    value = rec.get(key, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{where}: {key} must be a finite number, got {value!r}")
    return float(value)


def _vehicle(rec: object, where: str) -> Vehicle:
    """One vehicle record: its keys are those of its model's ``SPEC`` (``NAME_UNIT``, ``zeta``)."""
    if not isinstance(rec, dict):
        raise ValueError(f"{where}: expected a table of keys, got {rec!r}")
    name, model = rec.get("name"), rec.get("model", DEFAULT_MODEL)
    if not isinstance(name, str) or not name:
        raise ValueError(f"{where}: name must be a non-empty string, got {name!r}")
    try:
        spec = get_spec(MODEL_ALIASES.get(model, model) if isinstance(model, str) else "")
    except ValueError as exc:
        raise ValueError(f"{where}: model: {exc}") from None
    keys = vehicle_keys(spec)
    ratio = spec.damping_ratio
    allowed = ("name", "model", *(("zeta",) if ratio is not None else ()), *keys)
    unknown = sorted(set(rec) - set(allowed))
    if unknown:
        raise ValueError(
            f"{where}: unknown key {unknown[0]!r} for model {spec.name}; allowed: {', '.join(allowed)}"
        )
    damping_key = next((k for k, p in keys.items() if ratio is not None and p == ratio["damping"]), None)
    if "zeta" in rec and damping_key in rec:
        raise ValueError(f"{where}: give zeta or {damping_key}, not both")
    values = []
    for key, pname in keys.items():
        if key in rec:
            value = _number(rec, key, 0.0, where)
            p = spec.parameter(pname)
            if not (value > 0 if p.strictly_positive else value >= 0):
                raise ValueError(f"{where}: {key} must be {p.allowed}, got {value:g}")
            values.append((pname, value))
    zeta = _number(rec, "zeta", DEFAULT_ZETA, where)
    if zeta < 0:
        raise ValueError(f"{where}: zeta must be >= 0, got {zeta:g}")
    try:
        return Vehicle(name, spec.name, tuple(values), zeta_default=zeta)
    except ValueError as exc:  # the vehicle's own message names it already: say where once
        raise ValueError(f"{where}: {str(exc).removeprefix(f'vehicle {name!r}: ')}") from None


def read_vehicles(path: str | os.PathLike) -> list[Vehicle]:
    """Read the vehicles file (JSON or TOML, see the module docstring).

    Parameters
    ----------
    path : str or path-like
        ``.json`` or ``.toml`` file with a list ``vehicles``.

    Returns
    -------
    list of Vehicle

    Raises
    ------
    ValueError
        One line naming the file, the vehicle and the key.
    """
    name = os.fspath(path)
    data = _load_mapping(name)
    records = data.get("vehicles") if isinstance(data, dict) else data
    if not isinstance(records, list) or not records:
        raise ValueError(f"{name}: expected a non-empty list 'vehicles'")
    vehicles = []
    for i, rec in enumerate(records, start=1):
        label = rec.get("name") if isinstance(rec, dict) else None
        vehicles.append(_vehicle(rec, f"{name}: vehicle {i}" + (f" ({label!r})" if label else "")))
    names = [v.name for v in vehicles]
    dup = next((n for n in names if names.count(n) > 1), None)
    if dup is not None:
        raise ValueError(f"{name}: vehicle name {dup!r} appears more than once")
    return vehicles


# ---------------------------------------------------------------------------------------------
# section files: the recording reader (wrdyn.excitations.recording), resampled per piece
# ---------------------------------------------------------------------------------------------
def _section(piece: RecordedPiece, step: float | None) -> Section:
    label = f"{piece.source}: section {piece.section}"
    # the grid and its values only: the reconstruction is built per chunk by the simulation
    x, values = uniform_samples(piece.position_m, piece.values_m, step, label)
    speed_kmh, speed_grid = grid_speeds(piece, x)
    return Section(
        piece.section,
        piece.source,
        float(x[0]),
        grid_step(x),
        values,
        speed_kmh,
        channel=piece.channel,
        piece=piece.piece,
        reversed=piece.reversed,
        gaps=piece.gaps,
        speed_m_s=speed_grid,
        flags=piece.flags,
    )


def read_sections(
    path: str | os.PathLike,
    unit: str | None = None,
    *,
    step: float | None = None,
    max_gap: float | None = None,
    fmt: RecordingFormat | None = None,
    max_step_m: float = MAX_STEP_M,
    on_warning: Callable[[str], None] | None = None,
) -> list[Section]:
    """Read the sections of one recording: one :class:`Section` per section, channel and piece.

    The reader is :func:`wrdyn.excitations.read_recording` (columns, units, delimiter, decimal
    comma, several channels, falling chainage, NaN gaps); each piece is resampled onto its uniform
    grid (:func:`wrdyn.excitations.measured.uniform_samples`, linear, ``step`` default its
    median spacing).

    Parameters
    ----------
    path : str or path-like
    unit : {"m", "mm"}, optional
        Irregularity unit (default: the header's, else m; must agree with the header).
    step : float, optional
        Grid step [m].
    max_gap : float, optional
        Reject a spacing larger than this [m].
    fmt : RecordingFormat, optional
        Delimiter, decimal mark, columns and the other units.
    max_step_m : float
        Report a change between consecutive samples beyond this [m].
    on_warning : callable, optional
        ``on_warning(line)`` for each gap and each plausibility warning (one line each).

    Returns
    -------
    list of Section

    Raises
    ------
    ValueError
        ``"<file> line <n>: <problem>"``: the whole file is rejected.
    """
    fmt = dataclasses.replace(fmt or RecordingFormat(), **({"unit": unit} if unit is not None else {}))
    rec = read_recording(path, fmt, max_gap_m=max_gap, max_step_m=max_step_m)
    if on_warning is not None:
        for line in rec.warnings:
            on_warning(line)
    return [_section(p, step) for p in rec.pieces]
