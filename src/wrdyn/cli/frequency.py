"""Frequency-domain commands: ``wrdyn spectrum``, ``psd`` and ``rms`` (``frf``: :mod:`.frf`).

``frf``, ``psd`` and ``rms`` take the system flags (``--zeta`` / ``--c-t`` lists); ``psd`` and
``rms`` also ``--speed-kmh`` and ``--track high|low`` or ``--spectrum NAME``, and run every
combination. ``--json`` prints ``{"cases": [...]}`` with unit-named keys; ``--plot FILE`` writes
the matching figure. PSDs follow the paper's eq. 25: per rad/s two-sided, per Hz = 2 pi x that.
"""

from __future__ import annotations

import argparse
import itertools
import math

import numpy as np

from .. import frequency as fr
from ..spectra import ALIASES, SPECTRA, list_spectra
from ..units import KMH
from .budget import check_case_points
from .commands import COMMANDS, Command
from .domains import domain
from .grid import ValueGrid, speed_grid, speed_pairs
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
    track_flags_given,
)
from .output import emit
from .parsing import CliError, check_domain, check_plot_path, flag_values
from .results import (
    UNBOUNDED,
    checked_case,
    mark_unbounded,
    mean_square_or_unbounded,
    undamped_reason,
)
from .writer import CaseWriter

TWO_PI = 2.0 * math.pi
_DEFAULT_WAVENUMBERS = "0.02,0.05,0.1,0.2,0.5,1,2,5"


def _f_max(text: str, *, allow_inf: bool) -> float:
    try:
        value = math.inf if text.strip().lower() in ("inf", "infinity") else float(text)
    except ValueError:
        raise CliError(
            f"--f-max-hz: expected a number{' or inf' if allow_inf else ''}, got {text!r}"
        ) from None
    rule = domain("--f-max-hz (rms)" if allow_inf else "--f-max-hz")
    if not rule.contains(value):
        raise CliError(f"--f-max-hz: {rule.message(value)}")
    return value


def _save(fig, args: argparse.Namespace) -> None:
    from ..plots.frequency import save_figure  # matplotlib only when a plot is asked for

    save_figure(fig, args.plot)


# --- spectrum --------------------------------------------------------------------------------
def _add_spectrum(p: argparse.ArgumentParser) -> None:
    p.add_argument("--list", action="store_true", help="list the built-in spectra and their aliases")
    add_track_options(p)
    waves = p.add_mutually_exclusive_group()
    waves.add_argument(
        "--wavenumber-rad-m",
        default=None,
        metavar="OMEGA",
        help=f"wavenumbers [rad/m]: a value, a comma list or start:stop:count ({_DEFAULT_WAVENUMBERS})",
    )
    waves.add_argument(
        "--wavenumber-cycle-m", default=None, metavar="N", help="spatial frequencies [cycle/m] instead"
    )
    p.add_argument(
        "--speed-kmh",
        dest="speed_kmh",
        default=None,
        metavar="V",
        help="optional speed(s) [km/h]: adds the frequency V*Omega and the temporal PSD G = S/V (eq. 5)",
    )
    add_output_options(p)


def _wavenumbers(args: argparse.Namespace) -> ValueGrid:
    """The wavenumbers [rad/m] of ``--wavenumber-rad-m`` or ``--wavenumber-cycle-m`` (x 2 pi)."""
    if args.wavenumber_cycle_m is not None:
        n = ValueGrid.parse(args.wavenumber_cycle_m, "--wavenumber-cycle-m")
        check_domain(n.ends(), "--wavenumber-cycle-m", domain("--wavenumber-cycle-m"))
        return n.scaled(TWO_PI)
    text = args.wavenumber_rad_m if args.wavenumber_rad_m is not None else _DEFAULT_WAVENUMBERS
    values = ValueGrid.parse(text, "--wavenumber-rad-m")
    check_domain(values.ends(), "--wavenumber-rad-m", domain("--wavenumber-rad-m"))
    return values


def _run_spectrum(args: argparse.Namespace) -> int:
    check_plot_path(args)
    # Every flag is checked, --list or not: a value that is given is never silently ignored.
    spec, grid = spectrum_from_args(args), _wavenumbers(args)
    speeds = speed_pairs(speed_grid(args)) if args.speed_kmh is not None else [None]
    flag = "--wavenumber-cycle-m" if args.wavenumber_cycle_m is not None else "--wavenumber-rad-m"
    check_in_band(spec, grid.ends(), flag)
    if args.list:
        if args.plot or track_flags_given(args) or args.speed_kmh is not None:
            raise CliError("--list: lists the spectra; give it alone (with --json)")
        rows = []
        for n, t in list_spectra(include_aliases=True):
            target = ALIASES.get(n, n)
            rows.append({"name": n, "title": t, "alias_of": None if target == n else target})
            rows[-1] |= SPECTRA[target].describe()
        columns = None if args.json else ["name", "form", "native_units", "conversion", "source"]
        emit(rows, args, columns)
        return 0
    with CaseWriter(args) as writer:
        for speed in speeds:
            for w in grid.blocks():
                cols = {
                    "wavenumber_rad_per_m": w,
                    "wavenumber_cycle_per_m": w / TWO_PI,
                    "wavelength_m": TWO_PI / w,
                    "psd_m2_per_rad_per_m": np.asarray(spec.psd_rad(w), dtype=float),
                    "psd_m2_per_cycle_per_m": np.asarray(spec.psd_cycle(w / TWO_PI), dtype=float),
                    "in_band": np.broadcast_to(np.asarray(spec.in_band(w), dtype=bool), w.shape),
                }
                const: dict[str, object] = dict(spectrum_keys(spec))
                order = [*const, *cols]
                if speed is not None:
                    kmh, v = speed
                    const |= speed_keys(kmh, v)
                    g = np.asarray(spec.temporal_psd(v * w, v), dtype=float)
                    cols |= {"frequency_Hz": v * w / TWO_PI, "temporal_psd_m2_s_per_rad": g}
                    cols |= {"temporal_psd_m2_per_Hz": TWO_PI * g}
                    order += [*speed_keys(kmh, v), *list(cols)[6:]]
                writer.columns(const, cols, order)
    if args.plot:
        from ..plots.frequency import spectrum_figure

        _save(spectrum_figure([spec], marks_rad_per_m=list(grid)), args)
    return 0


# --- psd -------------------------------------------------------------------------------------
def _add_psd(p: argparse.ArgumentParser) -> None:
    add_system_options(p)
    add_speed_option(p)
    add_track_options(p)
    p.add_argument(
        "--f-hz",
        default=None,
        metavar="F",
        help="also evaluate G_dq at these frequencies [Hz] (a value, a list or start:stop:count)",
    )
    p.add_argument("--f-max-hz", default="100", metavar="HZ", help="highest frequency of the plot [Hz] (100)")
    p.add_argument(
        "--ignore-band",
        action="store_true",
        help="search the whole axis, not only the spectrum's validity band",
    )
    add_output_options(p)


def _run_psd(args: argparse.Namespace) -> int:
    check_plot_path(args)
    systems, spec = system_cases(args), spectrum_from_args(args)
    speeds = speed_pairs(speed_grid(args))
    f_eval = None
    if args.f_hz is not None:
        f_eval = flag_values(args.f_hz, "--f-hz", domain("--f-hz"))
        check_case_points(len(f_eval), "--f-hz")
        for kmh, v in speeds:
            check_in_band(spec, TWO_PI * np.asarray(f_eval) / v, "--f-hz", f" (f/V at {kmh:g} km/h)")
    f_max = _f_max(args.f_max_hz, allow_inf=False)
    if args.ignore_band:
        check_in_band(spec, [0.0], "--ignore-band", " (the whole axis from 0)")

    def write(writer) -> None:  # nested loops, not itertools.product: that would hold every speed at once
        for case in systems:
            model = case.model()
            undamped = undamped_reason(model, case.inputs())
            for kmh_block in speeds.grid.blocks():  # the peaks of a block at once (psd_peak)
                v_block = kmh_block * KMH  # as speed_pairs: kmh * KMH
                peak = fr.psd_peak(model, v_block, spec, clip_to_band=not args.ignore_band)
                if f_eval is None and undamped is None:  # the usual sweep: by columns
                    const = checked_case({**case.inputs(), **spectrum_keys(spec)})
                    order = [*case.inputs(), "speed_kmh", "speed_m_per_s", *spectrum_keys(spec), *_PEAK_KEYS]
                    writer.columns(
                        const,
                        {"speed_kmh": kmh_block, "speed_m_per_s": v_block, **_peak_columns(peak)},
                        order,
                    )
                    continue
                pairs = zip(kmh_block.tolist(), v_block.tolist(), strict=True)
                writer.rows(
                    _psd_case(case, model, kmh, v, peak, j, undamped) for j, (kmh, v) in enumerate(pairs)
                )

    def _psd_case(case, model, kmh, v, peak, j, undamped):
        out = {
            **case.inputs(),
            **speed_keys(kmh, v),
            **spectrum_keys(spec),
            "peak_psd_N2_s_per_rad": float(peak.psd_N2_s_per_rad[j]),
            "peak_frequency_Hz": float(peak.frequency_hz[j]),
            "peak_angular_frequency_rad_per_s": float(peak.omega_rad_s[j]),
            "peak_psd_N2_per_Hz": float(peak.psd_N2_per_Hz[j]),
            "peak_at_band_edge": bool(peak.at_band_edge[j]),
        }
        if f_eval is not None:
            f = np.asarray(f_eval)
            out["frequency_Hz"] = f
            out["psd_N2_s_per_rad"] = fr.force_psd(model, TWO_PI * f, v, spec)
            out["psd_N2_per_Hz"] = fr.force_psd_hz(model, f, v, spec)
        if undamped is not None:
            for key in ("peak_psd_N2_s_per_rad", "peak_psd_N2_per_Hz", "psd_N2_s_per_rad", "psd_N2_per_Hz"):
                if key in out and not np.all(np.isfinite(out[key])):
                    mark_unbounded(out, key, undamped)
        return checked_case(out)

    with CaseWriter(args) as writer:
        write(writer)
    if args.plot:
        from ..plots.frequency import psd_figure

        curves = [
            (f"{c.label()}, {kmh:g} km/h", c.model(), v) for c, (kmh, v) in itertools.product(systems, speeds)
        ]
        _save(psd_figure(curves, spec, np.linspace(0.0, f_max, 801)), args)
    return 0


_PEAK_KEYS = (
    "peak_psd_N2_s_per_rad",
    "peak_frequency_Hz",
    "peak_angular_frequency_rad_per_s",
    "peak_psd_N2_per_Hz",
    "peak_at_band_edge",
)


def _peak_columns(peak) -> dict[str, np.ndarray]:
    """The psd command's peak keys of a block of speeds (:class:`~wrdyn.frequency.PsdPeak`)."""
    values = (
        peak.psd_N2_s_per_rad,
        peak.frequency_hz,
        peak.omega_rad_s,
        peak.psd_N2_per_Hz,
        peak.at_band_edge,
    )
    return dict(zip(_PEAK_KEYS, values, strict=True))


# --- rms -------------------------------------------------------------------------------------
def _add_rms(p: argparse.ArgumentParser) -> None:
    add_system_options(p)
    add_speed_option(p)
    add_track_options(p)
    p.add_argument(
        "--f-max-hz", default="100", metavar="HZ", help="upper limit of eq. 25 [Hz], 'inf' allowed (100)"
    )
    p.add_argument("--f-min-hz", default="0", metavar="HZ", help="lower limit [Hz] (0)")
    p.add_argument(
        "--ignore-band", action="store_true", help="integrate outside the spectrum's validity band too"
    )
    add_output_options(p)


def _run_rms(args: argparse.Namespace) -> int:
    check_plot_path(args)
    systems, grid, spec = system_cases(args), speed_grid(args), spectrum_from_args(args)
    f_max = _f_max(args.f_max_hz, allow_inf=True)
    f_min = _f_min(args.f_min_hz, f_max)
    clip = not args.ignore_band
    if not clip:
        for kmh in grid.ends():
            band = TWO_PI * np.array([f_min, f_max]) / (kmh * KMH)
            check_in_band(spec, band, "--ignore-band", f" (at {kmh:g} km/h)")
    drawn = []  # (system, rms array) for --plot only: the sweep itself streams
    with CaseWriter(args) as writer:
        for case in systems:
            model = case.model()
            undamped = undamped_reason(model, case.inputs())
            const = {**case.inputs(), **spectrum_keys(spec), "f_min_Hz": f_min, "f_max_Hz": f_max}
            if math.isinf(f_max):
                mark_unbounded(const, "f_max_Hz", "--f-max-hz inf: the band has no upper limit")
            const = checked_case(const)
            order = [*case.inputs(), "speed_kmh", "speed_m_per_s", *spectrum_keys(spec)]
            order += ["f_min_Hz", "f_max_Hz", "mean_square_force_N2", "rms_force_N"]
            order += [UNBOUNDED] if UNBOUNDED in const else []
            rms_all = []
            for kmh in grid.blocks():
                v = np.asarray(kmh * KMH, dtype=float).reshape(-1)
                w_min, w_max = TWO_PI * f_min, TWO_PI * f_max
                ms = mean_square_or_unbounded(model, v, spec, w_min, w_max, clip)
                rms = np.sqrt(np.maximum(ms, 0.0))
                cols = {"speed_kmh": kmh, "speed_m_per_s": v, "mean_square_force_N2": ms, "rms_force_N": rms}
                if np.all(np.isfinite(ms)):
                    writer.columns(const, cols, order)
                else:  # a block with unbounded cases (rare: undamped): row by row, null with the reason
                    _unbounded_rows(writer, const, cols, undamped)
                if args.plot:
                    rms_all.append(rms)
            if args.plot:
                drawn.append((case, np.concatenate(rms_all)))
    if args.plot:
        from ..plots.frequency import rms_figure

        kmh_all = np.concatenate(list(grid.blocks()))
        series = [(c.label(), kmh_all, rms) for c, rms in drawn]
        _save(rms_figure(series, title=f"{spec.name}, 0-{f_max:g} Hz"), args)
    return 0


def _unbounded_rows(writer, const: dict, cols: dict, reason: str | None) -> None:
    """Write a block of rms cases one by one, marking an unbounded sigma (null, with ``reason``)."""
    for i in range(len(cols["rms_force_N"])):
        row = {**const, **{k: float(np.asarray(c)[i]) for k, c in cols.items()}}
        if reason is not None and not math.isfinite(row["mean_square_force_N2"]):
            row[UNBOUNDED] = dict(const.get(UNBOUNDED, {}))
            for key in ("mean_square_force_N2", "rms_force_N"):
                mark_unbounded(row, key, reason)
        writer.row(checked_case(row))


def _f_min(text: str, f_max: float) -> float:
    values = flag_values(text, "--f-min-hz", domain("--f-min-hz"))
    if len(values) != 1:
        raise CliError(f"--f-min-hz: expected one value, got {text!r}")
    if values[0] >= f_max:
        raise CliError(f"--f-min-hz: must be below --f-max-hz ({f_max:g}), got {values[0]:g}")
    return values[0]


COMMANDS.append(
    Command(
        "spectrum",
        "track irregularity spectrum S(Omega) per rad/m and per cycle/m; --list names the spectra",
        _add_spectrum,
        _run_spectrum,
    )
)
COMMANDS.append(
    Command(
        "psd", "force PSD G_dq: its maximum over frequency and where (Figs. 5-6, Table 1)", _add_psd, _run_psd
    )
)
COMMANDS.append(
    Command("rms", "RMS dynamic force sigma_dq (eq. 25, Fig. 7), closed form", _add_rms, _run_rms)
)
