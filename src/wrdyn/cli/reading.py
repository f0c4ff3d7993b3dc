"""The reading flags of ``wrdyn profile`` and ``wrdyn assess``: one set, one reader.

They become a :class:`wrdyn.excitations.RecordingFormat` (delimiter, decimal mark, columns,
units) and the plausibility limits; the reader itself is :mod:`wrdyn.excitations.recording`.
"""

from __future__ import annotations

import argparse
import sys

from .domains import domain
from .parsing import CliError, check_domain, flag_value, optional_value

__all__ = ["add_reading_options", "force_flag", "reading_format", "static_load_N", "warn"]

_DELIMITERS = {",": ",", ";": ";", "tab": "\t", "\\t": "\t", "\t": "\t", "|": "|", "whitespace": "whitespace"}


def add_reading_options(p: argparse.ArgumentParser) -> None:
    """The flags that say how to read a recording (docs/assess.md, "Inputs")."""
    g = p.add_argument_group("reading the recording")
    g.add_argument(
        "--unit",
        default=None,
        choices=("m", "mm"),
        help="irregularity unit where the header names none (m); a header that disagrees is an error",
    )
    g.add_argument(
        "--chainage-unit",
        default=None,
        choices=("m", "km"),
        help="position unit where the header names none (m); a header that disagrees is an error",
    )
    g.add_argument(
        "--speed-unit",
        default=None,
        choices=("kmh", "m_per_s"),
        help="unit of a speed column whose header names none (kmh)",
    )
    g.add_argument(
        "--delimiter",
        default=None,
        metavar="D",
        help="field delimiter: , ; tab | or whitespace (runs of spaces/tabs); guessed",
    )
    g.add_argument(
        "--decimal",
        default=None,
        choices=(".", ","),
        help="decimal mark (guessed: ',' where the delimiter is not a comma and the data hold commas)",
    )
    for role, what in (
        ("position", "position (chainage)"),
        ("section", "section id"),
        ("speed", "line speed"),
    ):
        g.add_argument(
            f"--{role}-column",
            default=None,
            metavar="COL",
            help=f"{what} column: header name or 1-based number",
        )
    g.add_argument(
        "--irregularity-column",
        default=None,
        metavar="COL[,COL...]",
        help="irregularity channels, each a header name or 1-based number (default: by header name)",
    )
    g.add_argument(
        "--max-step-mm",
        default="5",
        metavar="MM",
        help="warn where the irregularity changes by more than MM between two samples (5)",
    )
    g.add_argument(
        "--static-load-kN",
        dest="static_load_kN",
        default=None,
        metavar="KN",
        help="static wheel load [kN]: warn and flag where the dynamic force exceeds it (contact lost)",
    )


def reading_format(args: argparse.Namespace):
    """``RecordingFormat`` of the reading flags (bad values: one line naming the flag)."""
    from ..excitations import RecordingFormat

    delimiter = args.delimiter
    if delimiter is not None:
        if delimiter not in _DELIMITERS:
            raise CliError(f"--delimiter: expected one of , ; tab | whitespace, got {delimiter!r}")
        delimiter = _DELIMITERS[delimiter]
    channels = ()
    if args.irregularity_column is not None:
        channels = tuple(c.strip() for c in args.irregularity_column.split(",") if c.strip())
        if not channels:
            raise CliError("--irregularity-column: expected one or more column names or numbers")
        channels = tuple(_column(c, "--irregularity-column") for c in channels)
    columns = {}
    for dest in ("position_column", "section_column", "speed_column"):
        value, flag = getattr(args, dest), f"--{dest.replace('_', '-')}"
        if value is not None and not value.strip():
            raise CliError(f"{flag}: expected a column name or number, got ''")
        columns[dest] = None if value is None else _column(value, flag)
    return RecordingFormat(
        delimiter=delimiter,
        decimal=args.decimal,
        position=columns["position_column"],
        channels=channels,
        section=columns["section_column"],
        speed=columns["speed_column"],
        unit=args.unit,
        chainage_unit=args.chainage_unit,
        speed_unit=args.speed_unit,
    )


def _column(text: str, flag: str) -> str:
    """A column's header name, or its number (a whole number in the flag's range) as digits."""
    try:
        number = float(text)
    except ValueError:
        return text.strip()  # a header name
    check_domain([number], flag, domain(flag))
    return str(int(number))


def max_step_m(args: argparse.Namespace) -> float:
    """``--max-step-mm`` in metres."""
    return flag_value(args.max_step_mm, "--max-step-mm", domain("--max-step-mm")) * 1e-3


def static_load_N(args: argparse.Namespace) -> float | None:
    """``--static-load-kN`` in newtons, or None."""
    kn = optional_value(args.static_load_kN, "--static-load-kN", domain("--static-load-kN"))
    return None if kn is None else kn * 1e3


def force_flag(max_force_N: float, min_force_N: float, static_N: float | None) -> bool:
    """Whether a dynamic force exceeds the static wheel load (the linear model's contact is lost
    where ``-min_force_N`` does; a load increase beyond it is flagged as well)."""
    return static_N is not None and max(max_force_N, -min_force_N) > static_N


def warn(command: str, line: str) -> None:
    """One warning line on stderr."""
    print(f"wrdyn {command}: warning: {line}", file=sys.stderr)
