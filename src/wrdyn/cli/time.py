"""Time-domain commands: ``wrdyn joint``, ``isolated`` and ``random`` (``profile``: :mod:`.profile`).

Each runs every combination of ``--speed-kmh`` and the system flags (``--zeta`` / ``--c-t`` lists)
and prints a table, or ``{"cases": [...]}`` with ``--json``; JSON keys name their units. Forces
are the paper's dynamic wheel-rail force ``dq = m_w z''`` [N] (``*_force_N``) and, beside them,
the wheel-load change in the physical reading (``*_load_increase_N``, ``max_load_decrease_N``):
z and eta point downwards, so a dip is eta > 0 and the load increase is ``-dq``
(:data:`wrdyn.units.SIGN_CONVENTION`).
"""

from __future__ import annotations

import argparse
import itertools
import math
from collections.abc import Callable, Iterator

from ..excitations.random import OVERSAMPLE, grid_points
from ..scenarios.isolated import ISOLATED_SHAPES, isolated_response
from ..scenarios.joints import joint_steady_state, joint_transient
from ..scenarios.response import ProfileResponse
from ..units import unit_key
from ..validation import max_samples
from .budget import work_budget
from .commands import COMMANDS, Command
from .domains import MIN_SPECTRAL_LINES, domain
from .grid import speed_grid, speed_pairs
from .joint_sweep import COLUMNS_MIN_CASES, steady_columns
from .options import (
    add_output_options,
    add_speed_option,
    add_system_options,
    add_track_options,
    check_in_band,
    spectrum_from_args,
    spectrum_keys,
    speed_keys,
    system_cases,
)
from .parsing import CliError, check_plot_path, flag_value, flag_values, optional_value
from .results import checked_case, mark_nonfinite, undamped_reason
from .writer import CaseWriter


def _value(args: argparse.Namespace, dest: str, flag: str) -> float:
    return flag_value(getattr(args, dest), flag, domain(flag))


def _combinations(args: argparse.Namespace, *more: list[float]) -> Iterator[tuple]:
    """``(case, model, (km/h, m/s), *more)`` for every combination, the speeds never held as a list."""
    speeds = speed_pairs(speed_grid(args))
    for case in system_cases(args):
        model = case.model()
        for speed in speeds:
            for extra in itertools.product(*more):
                yield (case, model, speed, *extra)


def _extremes(r: ProfileResponse) -> dict[str, float]:
    return {
        "max_force_N": r.max_force,
        "min_force_N": r.min_force,
        "time_of_max_s": r.time_of_max,
        "time_of_min_s": r.time_of_min,
        "position_of_max_m": r.position_of_max,
        "position_of_min_m": r.position_of_min,
        # The physical reading (z, eta downwards): the load increase is -dq.
        "max_load_increase_N": r.max_load_increase,
        "time_of_max_load_increase_s": r.time_of_min,
        "position_of_max_load_increase_m": r.position_of_max_load_increase,
        "max_load_decrease_N": r.max_load_decrease,
        "position_of_max_load_decrease_m": r.position_of_max_load_decrease,
    }


def _wheel_extremes(model, r: ProfileResponse) -> dict[str, float]:
    """Several wheels: every output's refined max and min (the worst wheelset), keys with units."""
    if r.history.wheel_eta is None:
        return {}
    row = {}
    for o in model.spec.outputs:
        ext, unit = r.history.peaks[o.name], unit_key(o.unit) or "1"
        row |= {f"max_{o.name}_{unit}": ext.max_value, f"time_of_max_{o.name}_s": ext.max_time}
        row |= {f"min_{o.name}_{unit}": ext.min_value, f"time_of_min_{o.name}_s": ext.min_time}
    return row


def _plot(args: argparse.Namespace, make_figure: Callable[[], object]) -> None:
    if args.plot:
        from ..plots.time import save_figure  # matplotlib only when a plot is asked for

        save_figure(make_figure(), args.plot)


# --- joint ---------------------------------------------------------------------------------------
def _add_joint(p: argparse.ArgumentParser) -> None:
    add_system_options(p)
    add_speed_option(p, default="40,80,120")
    p.add_argument("--rail-length-m", default="15", metavar="M", help="rail length L [m] (15)")
    p.add_argument("--H0-m", dest="H0_m", default="0.01", metavar="M", help="joint dip depth H0 [m] (0.01)")
    p.add_argument(
        "--H1-m",
        dest="H1_m",
        default="0.0035",
        metavar="M[,M...]",
        help="amplitude H1 of the cos(4 pi x/L) term [m], list allowed, e.g. 0.0025:0.0045:5 (0.0035)",
    )
    p.add_argument(
        "--transient",
        action="store_true",
        help="time history from rest over --rails rails instead of the steady-state periodic force",
    )
    p.add_argument("--rails", default="4", metavar="N", help="rails passed with --transient (4)")
    add_output_options(p)


def _run_joint(args: argparse.Namespace) -> int:
    check_plot_path(args)
    L = _value(args, "rail_length_m", "--rail-length-m")
    H0 = _value(args, "H0_m", "--H0-m")
    H1s = flag_values(args.H1_m, "--H1-m", domain("--H1-m"))
    n_rails = int(_value(args, "rails", "--rails"))  # checked with or without --transient
    cases, drawn = [], []  # kept for --plot only: the table streams
    writer = CaseWriter(args)
    grid = speed_grid(args)
    by_columns = not (args.transient or args.plot) and len(grid) * len(H1s) >= COLUMNS_MIN_CASES
    for case, model, (kmh, v), H1 in _joint_cases(args, grid, H1s, by_columns, writer, L, H0):
        s = joint_steady_state(model, v, L, H0, H1)
        row = {**case.inputs(), **speed_keys(kmh, v), "rail_length_m": L, "H0_m": H0, "H1_m": H1}
        row |= {"H1_over_H0": H1 / H0, "excitation_frequency_Hz": s.omega / (2 * math.pi)}
        label = f"{kmh:g} km/h, {case.label('g').replace(' = ', '=')}, H1={H1 * 1e3:g} mm"
        if args.transient:
            with work_budget(args, kmh, "--rails"):
                r = joint_transient(model, v, L, H0, H1, n_rails=n_rails)
            row |= {"mode": "transient", "n_rails": n_rails, **_extremes(r), "rms_force_N": r.rms_force}
            row |= _wheel_extremes(model, r)
            if args.plot:
                drawn.append((label, r.history))
        else:
            row |= {
                "mode": "steady-state",
                "max_force_N": s.max_force,
                "min_force_N": s.min_force,
                "time_of_max_s": s.time_of_max,
                "time_of_min_s": s.time_of_min,
                "max_load_increase_N": s.max_load_increase,
                "time_of_max_load_increase_s": s.time_of_min,
                "max_load_decrease_N": s.max_load_decrease,
                "joint_harmonic_amplitude_N": s.joint_amplitude,
                "rail_harmonic_amplitude_N": s.rail_amplitude,
            }
            if args.plot:
                drawn.append((label, s))
        row = checked_case(mark_nonfinite(row, undamped_reason(model, case.inputs())))
        writer.row(row)
        if args.plot:
            cases.append(row)
    writer.close()
    _plot(args, lambda: _joint_figure(args, cases, drawn, H1s))
    return 0


def _joint_cases(args, grid, H1s, by_columns: bool, writer, L: float, H0: float) -> Iterator[tuple]:
    """``(case, model, (km/h, m/s), H1)`` to write row by row; a damped system's steady-state
    sweep of many cases is written here by columns instead (:func:`.joint_sweep.steady_columns`)."""
    speeds = speed_pairs(grid)
    for case in system_cases(args):
        model = case.model()
        if by_columns and undamped_reason(model, case.inputs()) is None:
            steady_columns(writer, case, model, grid, L, H0, H1s)
            continue
        for speed in speeds:
            for H1 in H1s:
                yield case, model, speed, H1


def _joint_figure(args, cases, drawn, H1s):
    from ..plots import time as plots_time

    if args.transient:
        return plots_time.history_figure(drawn, title="track with joints, from rest")
    if len(H1s) > 1:  # Fig. 9: max force against H1 per speed and damping
        curves: dict[str, list[float]] = {}
        for row in cases:
            key = f"{row['speed_kmh']:g} km/h, ζ={row['zeta']:g}"
            curves.setdefault(key, []).append(row["max_force_N"])
        return plots_time.h1_sweep_figure([c["H1_over_H0"] for c in cases[: len(H1s)]], curves)
    return plots_time.joint_period_figure(drawn, title="track with joints, steady state")


# --- isolated ------------------------------------------------------------------------------------
def _add_isolated(p: argparse.ArgumentParser) -> None:
    add_system_options(p)
    add_speed_option(p, default="100,200")
    p.add_argument(
        "--depth-m", default="0.009", metavar="M", help="depth eta0 (ramp/step: height) [m] (0.009)"
    )
    p.add_argument("--length-m", default="9", metavar="M", help="length L of the error [m] (9)")
    p.add_argument(
        "--shape",
        default="sin2",
        choices=list(ISOLATED_SHAPES),
        help="sin2: eq. 26; cosine: (depth/2)(1 - cos 2 pi x/L), the same curve; ramp; step (half cosine)",
    )
    p.add_argument("--tail-s", default="0.2", metavar="S", help="free decay after the error [s] (0.2)")
    add_output_options(p)


def _run_isolated(args: argparse.Namespace) -> int:
    check_plot_path(args)
    depth = _value(args, "depth_m", "--depth-m")
    length = _value(args, "length_m", "--length-m")
    tail = _value(args, "tail_s", "--tail-s")
    drawn = []  # for --plot only: the table streams
    with CaseWriter(args) as writer:
        for case, model, (kmh, v) in _combinations(args):
            with work_budget(args, kmh, "--length-m"):
                r = isolated_response(model, v, depth, length, args.shape, tail_s=tail)
            shape = {"shape": args.shape, "depth_m": depth, "length_m": length}
            row = {
                **case.inputs(),
                **speed_keys(kmh, v),
                **shape,
                **_extremes(r),
                **_wheel_extremes(model, r),
            }
            writer.row(checked_case(mark_nonfinite(row, undamped_reason(model, case.inputs()))))
            if args.plot:
                drawn.append((f"{kmh:g} km/h, {case.label('g').replace(' = ', '=')}", r.history))
    _plot(args, lambda: _history_figure(drawn, f"isolated error ({args.shape})"))
    return 0


def _history_figure(drawn, title: str):
    from ..plots.time import history_figure

    return history_figure(drawn, title=title)


# --- random --------------------------------------------------------------------------------------
def _add_random(p: argparse.ArgumentParser) -> None:
    add_system_options(p)
    add_speed_option(p, default="200")
    add_track_options(p)
    p.add_argument(
        "--track-length-m", default="20000", metavar="M", help="length of the realisation [m] (20000)"
    )
    p.add_argument("--seed", default="1", metavar="N", help="random seed (1)")
    from ..scenarios.random_track import DEFAULT_WAVELENGTH_BAND_M  # here: `wrdyn profile` shares this module

    lo, hi = DEFAULT_WAVELENGTH_BAND_M
    p.add_argument(
        "--wavelength-min-m",
        default=None,
        metavar="M",
        help=f"shortest wavelength [m] (the spectrum's validity band; {lo:g} m if it has none)",
    )
    p.add_argument(
        "--wavelength-max-m",
        default=None,
        metavar="M",
        help=f"longest wavelength [m] (validity band, else {hi:g} m; at most the track length)",
    )
    p.add_argument(
        "--gaussian-amplitudes",
        action="store_true",
        help="random (Gaussian) line amplitudes instead of deterministic ones with random phases",
    )
    add_output_options(p)


def _run_random(args: argparse.Namespace) -> int:
    check_plot_path(args)
    spectrum = spectrum_from_args(args)
    length = _value(args, "track_length_m", "--track-length-m")
    seed = int(_value(args, "seed", "--seed"))
    lam_min = optional_value(args.wavelength_min_m, "--wavelength-min-m", domain("--wavelength-min-m"))
    lam_max = optional_value(args.wavelength_max_m, "--wavelength-max-m", domain("--wavelength-max-m"))
    _check_band(args, spectrum, length, lam_min, lam_max)
    from ..scenarios.random_track import random_track_response  # here: `wrdyn profile` shares this module

    results = []  # for --plot only: the table streams
    writer = CaseWriter(args)
    for case, model, (kmh, v) in _combinations(args):
        with work_budget(args, kmh, "--track-length-m"):
            r = random_track_response(
                model,
                v,
                spectrum,
                length,
                seed,
                wavelength_min_m=lam_min,
                wavelength_max_m=lam_max,
                random_amplitudes=args.gaussian_amplitudes,
            )
        w_lo, w_hi = r.omega_band
        steady = r.steady
        row = {
            **case.inputs(),
            **speed_keys(kmh, v),
            **spectrum_keys(spectrum),
            "track_length_m": length,
            "seed": seed,
            "wavelength_min_m": r.wavelength_band[0],
            "wavelength_max_m": r.wavelength_band[1],
            "frequency_min_Hz": w_lo / (2 * math.pi),
            "frequency_max_Hz": w_hi / (2 * math.pi),
            "rms_force_N": r.rms_force,
            "rms_force_frequency_domain_N": r.rms_force_frequency_domain,
            "rms_force_ratio": r.rms_force / r.rms_force_frequency_domain,
            "max_force_N": float(r.history.dq[steady].max()),
            "min_force_N": float(r.history.dq[steady].min()),
            "max_load_increase_N": float(r.history.load_increase[steady].max()),
            "rms_irregularity_m": r.rms_irregularity,
            "rms_irregularity_spectrum_m": r.rms_irregularity_spectrum,
            "time_step_s": r.history.response.dt,
            "n_samples": int(steady.sum()),
        }
        writer.row(checked_case(mark_nonfinite(row, undamped_reason(model, case.inputs()))))
        if args.plot:
            results.append((f"{kmh:g} km/h, {case.label('g').replace(' = ', '=')}", r))
    writer.close()
    _plot(args, lambda: _random_figure(results, spectrum.name))
    return 0


def _check_band(args, spectrum, length: float, lam_min: float | None, lam_max: float | None) -> None:
    """The band's order, its longest wavelength against the track, and enough spectral lines."""
    from ..scenarios.random_track import default_wavelength_band  # here: `wrdyn profile` shares this module

    lo_def, hi_def = default_wavelength_band(spectrum, length)
    lo = lo_def if lam_min is None else lam_min
    hi = hi_def if lam_max is None else lam_max
    flag = "--wavelength-max-m" if lam_max is not None else "--track-length-m"
    if hi > length:
        raise CliError(
            f"{flag}: the longest wavelength ({hi:g} m) must not exceed the track length ({length:g} m)"
        )
    if not hi > lo:
        flag = "--wavelength-min-m" if lam_min is not None else flag
        raise CliError(f"{flag}: the band must have wavelength max ({hi:g} m) > min ({lo:g} m)")
    given = [f for f, t in (("--wavelength-min-m", lam_min), ("--wavelength-max-m", lam_max)) if t]
    check_in_band(spectrum, [2 * math.pi / hi, 2 * math.pi / lo], "/".join(given) or "--spectrum")
    points = grid_points(length, lo)
    if points > max_samples():
        flag = "--wavelength-min-m" if lam_min is not None else "--track-length-m"
        raise CliError(
            f"{flag}: the realisation's grid would need {points:.3g} points ({length:g} m at {lo:g} m / "
            f"{OVERSAMPLE:g}), above the budget of {max_samples():.3g} (WRDYN_MAX_SAMPLES)"
        )
    lines = length * (1.0 / lo - 1.0 / hi)  # the line spacing is 1/length cycle/m
    if lines < MIN_SPECTRAL_LINES:
        given = [f for f, t in (("--wavelength-min-m", lam_min), ("--wavelength-max-m", lam_max)) if t]
        flag = "/".join(given) if given else "--track-length-m"
        raise CliError(
            f"{flag}: the band {lo:g}..{hi:g} m over {length:g} m of track holds {lines:.3g} spectral lines "
            f"(track length x (1/min - 1/max)); at least {MIN_SPECTRAL_LINES} are needed for the RMS to "
            "estimate the spectrum's (widen the band or lengthen --track-length-m)"
        )


def _random_figure(results, name: str):
    from ..plots.time import history_figure

    drawn = [(label, r.history) for label, r in results]
    return history_figure(drawn, axis="distance", title=f"random track ({name})")


COMMANDS.extend(
    [
        Command(
            "joint",
            "dynamic force on a track with joints (eqs. 10-11): steady state or from rest",
            _add_joint,
            _run_joint,
        ),
        Command(
            "isolated",
            "dynamic force over an isolated error (eq. 26 and other shapes)",
            _add_isolated,
            _run_isolated,
        ),
        Command(
            "random",
            "random track realisation: time-domain RMS force vs the closed form",
            _add_random,
            _run_random,
        ),
    ]
)
