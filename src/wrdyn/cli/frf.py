"""``wrdyn frf``: |H| of every output of a model against frequency (the paper's Fig. 4).

With ``--speed-kmh`` it adds the wavelength of each frequency and, with a track, the track and
force PSDs (per rad/s, two-sided, eq. 25); a model with several wheels needs the speed. The
shared frequency flags (``--f-max-hz``, the figure) are those of :mod:`.frequency`.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Iterable

import numpy as np

from .. import frequency as fr
from ..frequency.psd import _FEW_POINTS
from ..spectra import TrackSpectrum
from ..units import KMH, unit_key
from .commands import COMMANDS, Command
from .domains import domain
from .frequency import TWO_PI, _f_max, _save
from .grid import speed_grid, speed_pairs
from .options import (
    SystemCase,
    add_output_options,
    add_system_options,
    add_track_options,
    check_in_band,
    spectrum_from_args,
    spectrum_keys,
    speed_keys,
    system_cases,
    track_flags_given,
)
from .parsing import CliError, check_plot_path, flag_value
from .results import UNBOUNDED, checked_case, frf_unbounded, mark_unbounded, undamped_reason
from .writer import CaseWriter, output_format


def _add_frf(p: argparse.ArgumentParser) -> None:
    add_system_options(p)
    p.add_argument("--f-max-hz", default="100", metavar="HZ", help="highest frequency [Hz] (100)")
    p.add_argument("--points", default="201", metavar="N", help="number of frequencies from 0 (201)")
    p.add_argument(
        "--speed-kmh",
        dest="speed_kmh",
        default=None,
        metavar="V",
        help="optional speed(s) [km/h]: adds the excited wavelength V/f and, with the track, "
        "the track and force PSDs at each frequency",
    )
    add_track_options(p)
    add_output_options(p)


def _points(text: str) -> int:
    return int(flag_value(text, "--points", domain("--points")))


def _frf_speed_keys(model, f_hz: np.ndarray, kmh: float, v: float, spec: TrackSpectrum) -> dict[str, object]:
    """What a speed adds to the FRF: the wavelength each frequency comes from, and the PSDs."""
    omega = TWO_PI * f_hz
    with np.errstate(divide="ignore"):
        wavelength = np.where(f_hz > 0, v / np.where(f_hz > 0, f_hz, 1.0), np.inf)
    # A density that diverges at Omega = 0 (the FRA form) is inf there, by design: frf_unbounded
    # marks it at 0 Hz only; anywhere else a non-finite value is still an internal error.
    with np.errstate(divide="ignore", invalid="ignore"):
        track = fr.track_temporal_psd(omega, v, spec)
        force = fr.force_psd(model, omega, v, spec)
    return {
        **speed_keys(kmh, v),
        **spectrum_keys(spec),
        "wavelength_m": wavelength,  # inf at f = 0: null with its reason (results.frf_unbounded)
        "track_psd_m2_s_per_rad": track,
        "force_psd_N2_s_per_rad": force,
    }


def _frf_response(case: SystemCase, model, f_hz: np.ndarray, v: float | None, undamped: str | None) -> dict:
    """|H| of every output at speed ``v`` [m/s] (None: a one-wheel model, the same at every speed).

    The resonance peak (inf where ``undamped``, marked unbounded by :func:`frf_unbounded`): of a
    one-wheel model the first local maximum of ``|H_dq|`` near its natural frequency
    (:func:`~wrdyn.frequency.frf_peak`); of a model with several wheels, at each speed, the
    largest ``|H_dq|`` over the command's band (:func:`~wrdyn.frequency.frf_band_peak`; null
    with the reason where it lies at the band's end or the ripple is too fine to search).
    """
    resp = fr.frequency_response(model, f_hz, speed_m_s=v)
    reason = None
    if undamped is not None:
        f_peak = h_peak = math.inf
    elif model.spec.response_needs_speed:
        band = fr.frf_band_peak(model, v, TWO_PI * float(f_hz[-1]))
        f_peak, h_peak, reason = band.frequency_hz, band.abs_h_dq, band.reason
    else:
        f_peak, h_peak = fr.frf_peak(model)
    out = {
        **case.inputs(),
        "natural_frequency_Hz": float(model.natural_frequency_hz),
        "resonance_peak_frequency_Hz": f_peak,
        "resonance_peak_abs_H_dq_N_per_m": h_peak,
        "frequency_Hz": resp.frequency_hz,
        **({} if resp.abs_h_z is None else {"abs_H_z_m_per_m": resp.abs_h_z}),
        "abs_H_dq_N_per_m": resp.abs_h_dq,
        **_other_outputs(model, resp),
    }
    if reason is not None:
        for key in ("resonance_peak_frequency_Hz", "resonance_peak_abs_H_dq_N_per_m"):
            mark_unbounded(out, key, reason)
    return out


def _run_frf(args: argparse.Namespace) -> int:
    check_plot_path(args)
    f_hz = np.linspace(0.0, _f_max(args.f_max_hz, allow_inf=False), _points(args.points))
    systems = system_cases(args)
    speeds: Iterable[tuple[float, float] | None] = [None]
    spec = spectrum_from_args(args)  # checked whether or not a speed uses it
    if args.speed_kmh is not None:
        speeds = speed_pairs(speed_grid(args))
        check_in_band(spec, [0.0], "--spectrum", " (frf's frequencies start at 0 Hz)")
    elif track_flags_given(args):
        flag = track_flags_given(args)[0]
        raise CliError(f"{flag}: frf needs --speed-kmh to turn a spectrum into frequencies")

    def models():
        for case in systems:
            model = case.model()
            if model.spec.response_needs_speed and args.speed_kmh is None:
                raise CliError(
                    f"--speed-kmh: model {model.name!r} has several wheels, its responses depend on the "
                    "speed; give --speed-kmh (> 0)"
                )
            yield case, model, undamped_reason(model, case.inputs())

    def cases(case, model, undamped):
        delayed = model.spec.response_needs_speed
        # A one-wheel response is the same at every speed: computed once per case.
        base = None if delayed else _frf_response(case, model, f_hz, None, undamped)
        for speed in speeds:
            one = base if base is not None else _frf_response(case, model, f_hz, speed[1], undamped)
            extra = {} if speed is None else _frf_speed_keys(model, f_hz, *speed, spec)
            yield frf_unbounded({**one, **extra}, undamped)

    if output_format(args) == "table":
        _print_frf_table(c for m in models() for c in cases(*m))
    else:
        with CaseWriter(args) as writer:
            for case, model, undamped in models():
                if _by_columns(model, undamped, speeds):
                    base = _frf_response(case, model, f_hz, None, undamped)
                    _speed_columns(writer, base, model, f_hz, speeds.grid, spec)
                else:
                    writer.rows(map(checked_case, cases(case, model, undamped)))
    if args.plot:
        from ..plots.frequency import frf_figure

        v = next(iter(speeds))[1] if args.speed_kmh is not None else None  # several wheels: first speed
        _save(frf_figure([(c.label(), c.model()) for c in systems], f_hz, speed_m_s=v), args)
    return 0


# --- a sweep over many speeds, by columns ---------------------------------------------------
COLUMNS_MIN_SPEEDS = 64  # a one-wheel sweep of at least so many speeds is written by columns


def _by_columns(model, undamped: str | None, speeds) -> bool:
    """By columns: a damped one-wheel model (|H| the same at every speed) over many speeds."""
    if undamped is not None or model.spec.response_needs_speed or not isinstance(speeds, speed_pairs):
        return False
    return len(speeds) >= COLUMNS_MIN_SPEEDS


def _speed_arrays(model, f_hz: np.ndarray, kmh: np.ndarray, v: np.ndarray, spec) -> dict[str, np.ndarray]:
    """:func:`_frf_speed_keys` of a block of speeds: a row a speed, the same values element by element."""
    omega = TWO_PI * f_hz
    with np.errstate(divide="ignore"):
        wavelength = np.where(f_hz > 0, v[:, None] / np.where(f_hz > 0, f_hz, 1.0), np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        track = fr.track_temporal_psd(omega[None, :], v[:, None], spec)
        if f_hz.size >= _FEW_POINTS:  # one speed at a time takes the blocked kernel: the same, so here
            force = np.array([fr.force_psd(model, omega, x, spec) for x in v.tolist()])
        else:  # the generated expression, element by element as for one speed
            force = fr.force_psd(model, omega[None, :], v[:, None], spec)
    return {
        "speed_kmh": kmh,
        "speed_m_per_s": v,
        **spectrum_keys(spec),
        "wavelength_m": wavelength,
        "track_psd_m2_s_per_rad": track,
        "force_psd_N2_s_per_rad": force,
    }


def _speed_columns(writer: CaseWriter, base: dict, model, f_hz: np.ndarray, grid, spec) -> None:
    """Every speed of ``grid`` for one system (``base``: its speed-independent keys), by columns.

    The keys, their order and the reasons under ``unbounded`` are those :func:`frf_unbounded`
    gives the first speed of a block; a block where another speed has non-finite values
    elsewhere goes case by case (which refuses or marks them as the per-case path does)."""
    for kmh in grid.blocks(_SPEED_BLOCK):
        v = kmh * KMH  # as speed_pairs: kmh * KMH
        part = _speed_arrays(model, f_hz, kmh, v, spec)
        varying = {k: c for k, c in part.items() if isinstance(c, np.ndarray)}
        probe = frf_unbounded({**base, **{k: c[0] if k in varying else c for k, c in part.items()}}, None)
        reasons = probe.get(UNBOUNDED, {})
        if not all(_same_nonfinite(c) for c in varying.values()):
            for j in range(kmh.size):
                row = {k: c[j] if k in varying else c for k, c in part.items()}
                writer.row(checked_case(frf_unbounded({**base, **row}, None)))
            continue
        const = checked_case({k: val for k, val in probe.items() if k not in varying})
        writer.columns(const, varying, list(probe), nullable=set(reasons) & set(varying))


_SPEED_BLOCK = 2048  # speeds computed at once (the writer formats them in smaller blocks)


def _same_nonfinite(values: np.ndarray) -> bool:
    """Whether every row of ``values`` has its non-finite elements where the first row has them."""
    bad = ~np.isfinite(values)
    return not bad.any() or bool(np.all(bad == bad[:1]))


_FRF_COLUMNS = (
    "frequency_Hz",
    "abs_H_z_m_per_m",
    "abs_H_dq_N_per_m",
    "wavelength_m",
    "force_psd_N2_s_per_rad",
)


def _other_outputs(model, resp) -> dict[str, np.ndarray]:
    """``abs_H_<output>_<unit>_per_m`` of every output but ``z`` and the wheel-rail force."""
    skip = {"z", model.spec.wheel_rail_force}
    return {
        f"abs_H_{o.name}_{unit_key(o.unit) or '1'}_per_m": resp.abs_h[o.name]
        for o in model.spec.outputs
        if o.name not in skip
    }


def _frf_header(case: dict) -> str:
    """The paper's parameters where the model has them; otherwise every scalar input."""
    if not all(k in case for k in ("zeta", "c_t_N_s_per_m", "m_w_kg", "k_t_N_per_m")):
        return ", ".join(
            f"{k} = {v}" if isinstance(v, str) else f"{k} = {v:.6g}"
            for k, v in case.items()
            if isinstance(v, str | int | float) and not k.startswith(("resonance", "natural"))
        )
    speed = f", V = {case['speed_kmh']:.6g} km/h, track {case['spectrum']}" if "speed_kmh" in case else ""
    model = f"model {case['model']}, " if "model" in case else ""
    m_t = f", m_t = {case['m_t_kg']:.6g} kg" if "m_t_kg" in case else ""
    more = "".join(f", {k} = {case[k]:.6g}" for k in case if k[:4] in ("k_H_", "m_b_", "k_p_", "c_p_"))
    return (
        f"{model}zeta = {case['zeta']:.6g}, c_t = {case['c_t_N_s_per_m']:.6g} N s/m, "
        f"m_w = {case['m_w_kg']:.6g} kg, k_t = {case['k_t_N_per_m']:.6g} N/m"
        f"{m_t}{more}{speed}"
    )


def _print_frf_table(cases: Iterable[dict]) -> None:
    for case in cases:
        print(_frf_header(case))
        columns = [c for c in _FRF_COLUMNS if c in case]
        print("  ".join(f"{c:>22}" for c in columns))
        for row in zip(*(case[c] for c in columns), strict=True):
            print("  ".join(f"{v:22.6g}" for v in row))
        print()


COMMANDS.append(
    Command("frf", "frequency response |H_z|, |H_dq| against frequency (Fig. 4)", _add_frf, _run_frf)
)
