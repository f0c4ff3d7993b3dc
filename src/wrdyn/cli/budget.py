"""The work budget, in the user's words: the flag that made the work large.

Sweeps: :func:`check_case_budget` (cases) before any case is computed; the cases stream, so their
number is bounded only by it. One case's arrays are held at once: :func:`check_case_points` bounds
them (``--points``, ``psd --f-hz``). Time histories: the library refuses a history above the sample budget
before allocating it (:class:`wrdyn.validation.WorkTooLarge`: samples = duration / step); this names the
flag behind the larger of the two factors: the duration (a low ``--speed-kmh``, a long track)
or the step (a fast mode of the system: the stiffness, mass or damping flags given).
"""

from __future__ import annotations

import argparse
import contextlib
from collections.abc import Iterator

from ..validation import WorkTooLarge
from .parsing import CliError

__all__ = [
    "MAX_CASE_POINTS",
    "REFERENCE_DURATION_S",
    "REFERENCE_STEP_S",
    "check_case_budget",
    "check_case_points",
    "system_flags_given",
    "work_budget",
]

#: Largest number of points in one case's arrays (held at once, with their text): ``--points``
#: and ``psd --f-hz``. The cases of a sweep stream, so their number is bounded separately.
MAX_CASE_POINTS = 1_000_000

#: What an ordinary run has: a history of about a minute at a step of about 10 microseconds. The
#: factor of a refused history that exceeds its reference more is the one the message blames.
REFERENCE_DURATION_S = 60.0
REFERENCE_STEP_S = 1e-5


def system_flags_given(args: argparse.Namespace) -> list[str]:
    """The system flags on the command line as ``--flag VALUE`` (``--zeta``, ``--k-t``, ``--param``)."""
    given = [f"--zeta {args.zeta}"] if getattr(args, "zeta", None) is not None else []
    for pname in getattr(args, "_system_flags", ()):
        text = getattr(args, pname, None)
        if text is not None:
            given.append(f"--{pname.replace('_', '-')} {text}")
    given += [f"--param {p}" for p in getattr(args, "params", None) or ()]
    return given


@contextlib.contextmanager
def work_budget(
    args: argparse.Namespace, speed_kmh: float, length_flag: str, step_flag: str | None = None
) -> Iterator[None]:
    """Turn a :class:`WorkTooLarge` of the block into a one-line :class:`CliError` naming the flag.

    ``length_flag`` is the flag that lengthens the history besides the speed; ``step_flag`` one
    given on the command line that shortens its step (``profile --step-m``), if any.
    """
    try:
        yield
    except WorkTooLarge as exc:
        long_history = exc.duration_s / REFERENCE_DURATION_S >= REFERENCE_STEP_S / exc.step_s
        if long_history:
            flag = f"--speed-kmh {speed_kmh:g}"
            hint = f"raise --speed-kmh or shorten {length_flag}"
        elif step_flag is not None:
            flag, hint = step_flag, "a finer profile needs a shorter time step"
        else:
            flag = ", ".join(system_flags_given(args)) or f"--model {args.model}"
            hint = (
                "the system's fastest mode sets the step; a stiffer or more damped system needs more samples"
            )
        raise CliError(f"{flag}: {exc}; {hint}") from None


def check_case_points(n_points: int, flag: str) -> None:
    """Refuse, naming ``flag``, more than :data:`MAX_CASE_POINTS` points in one case's arrays."""
    if n_points > MAX_CASE_POINTS:
        raise CliError(
            f"{flag}: {n_points} points in one case, above the work budget of {MAX_CASE_POINTS:,} "
            "points a case (its arrays are held at once); ask for fewer points"
        )


def check_case_budget(n_systems: int, n_speeds: int) -> None:
    """Refuse more than ``MAX_VALUES`` cases (systems x speeds), naming ``--speed-kmh``."""
    from .parsing import MAX_VALUES

    if n_systems * n_speeds > MAX_VALUES:
        raise CliError(
            f"--speed-kmh: {n_systems} systems x {n_speeds} speeds = {n_systems * n_speeds:.3g} cases, "
            f"above the work budget of {MAX_VALUES:.3g}"
        )
