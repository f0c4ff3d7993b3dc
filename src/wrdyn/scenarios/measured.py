"""Measured track profiles: a CSV of position [m] and irregularity run through the solver.

The file is read by :func:`wrdyn.excitations.read_profile_csv` (the recording reader). The run is
the one ``wrdyn assess`` makes of a section (:mod:`wrdyn.timedomain.grid`): the stated
reconstruction between grid points (default the cubic spline), the exact solver for it, so the
force is the model's force of that profile at any time; and no statistic depends on starting at
rest. ``lead_in="section"`` (default) counts from the end of the lead-in (the first
``lead_in_m`` of the profile, where the start-up transient decays to ``TRANSIENT_TOL``);
``lead_in="level"`` puts level track at the first value before the profile and counts from its
first point (right for an isolated defect recorded with level track before it).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

from ..excitations import MeasuredProfile, read_profile_csv
from ..excitations.reconstruct import DEFAULT_RECONSTRUCTION, check_reconstruction
from ..excitations.waveband import filter_waveband, waveband_label
from ..models import Model
from ..timedomain import StateSpace, TimeHistory, fastest_angular_frequency
from ..timedomain.grid import (
    SPEED_RESOLUTION_KMH,
    grid_response,
    grid_steps,
    lowpass,
    pad_lead_in,
    transient_steps,
)
from ..timedomain.hold_wheels import wheel_systems
from ..validation import nonnegative, positive
from .measured_speed import varying_sampled
from .measured_wheels import sampled_varying_wheels_response, sampled_wheels_response
from .response import ProfileResponse

__all__ = ["LEAD_INS", "MeasuredResponse", "coarse_sampling_warning", "measured_response", "sampled_response"]

LEAD_INS = ("section", "level")


@dataclass(frozen=True)
class MeasuredResponse:
    """The response to a measured profile and what was read.

    Attributes
    ----------
    profile : MeasuredProfile
        The resampled profile (``raw_x``, ``raw_values`` hold the data as read, in m).
    response : ProfileResponse
        Extremes and history of the dynamic force over the counted part.
    max_spacing : float
        Largest spacing between consecutive positions in the file [m].
    reconstruction : str
        How the profile was read between grid points.
    lead_in : str
        ``"section"`` or ``"level"`` (module docstring).
    lead_in_m : float
        Length of the lead-in [m] (level track before the profile, or its first part).
    assessed_from_m : float
        First position whose statistics count [m].
    warning : str or None
        One line when the grid is too coarse for the model's resonance at this speed.
    waveband : str
        The wavelength band the profile was filtered to before the simulation [m], or "none".
    output_extremes : dict
        A model with several wheels: ``{output: {max, position_of_max_m, min, position_of_min_m}}``
        of every output (in its unit; positions of the vehicle's reference point [m]); else empty.
    speed_m_s : float
        The speed [m/s]; where it varies along the profile, the mean (length / running time) of
        its grid steps' rounded speeds (:mod:`wrdyn.scenarios.measured_speed`); 0 if not given.
    speed_range_m_s : (float, float)
        Smallest and largest speed [m/s] (the one speed twice where it does not vary).
    """

    profile: MeasuredProfile
    response: ProfileResponse
    max_spacing: float
    reconstruction: str = DEFAULT_RECONSTRUCTION
    lead_in: str = "section"
    lead_in_m: float = 0.0
    assessed_from_m: float = 0.0
    warning: str | None = None
    waveband: str = "none"
    output_extremes: dict = field(default_factory=dict)
    speed_m_s: float = 0.0
    speed_range_m_s: tuple[float, float] = (0.0, 0.0)

    @property
    def varying_speed(self) -> bool:
        """Whether the speed varied along the profile (and was followed)."""
        return self.speed_range_m_s[0] != self.speed_range_m_s[1]


def coarse_sampling_warning(ss: StateSpace, speed_m_s: float, step_m: float) -> str | None:
    """One line if the grid has fewer than 4 samples per wavelength ``V / f`` of the fastest mode.

    At 0.25 m and 100 km/h the paper's wheelset resonates at a 0.8 m wavelength: no reconstruction
    then gets the unfiltered maximum within a few per cent.
    """
    f = fastest_angular_frequency(ss) / (2 * math.pi)
    wavelength = speed_m_s / f if f > 0 else math.inf
    if wavelength / step_m >= 4.0:
        return None
    return (
        f"grid step {step_m:g} m gives {wavelength / step_m:.2g} samples per resonance wavelength "
        f"({wavelength:.3g} m = V/f at {speed_m_s * 3.6:g} km/h, f = {f:.3g} Hz); fewer than 4: the "
        "unfiltered extremes are uncertain by several per cent"
    )


def sampled_response(
    model: Model | StateSpace,
    x0_m: float,
    step_m: float,
    values: np.ndarray,
    speed_m_s: float | np.ndarray,
    *,
    reconstruction: str = DEFAULT_RECONSTRUCTION,
    lead_in: str = "section",
    tail_s: float = 0.0,
    waveband_m: tuple[float, float] | None = None,
    speed_resolution_kmh: float = SPEED_RESOLUTION_KMH,
) -> tuple[ProfileResponse, float, float]:
    """Run ``model`` over grid values: ``(response, lead_in_m, assessed_from_m)``.

    A model with several wheels runs each wheel at its own position
    (:mod:`wrdyn.scenarios.measured_wheels`; positions are the vehicle's reference point's).

    Parameters
    ----------
    model : Model or StateSpace
    x0_m, step_m : float
        First grid position and grid step [m].
    values : ndarray
        Irregularity at the grid points [m].
    speed_m_s : float or ndarray
        V [m/s], > 0; or the speed at each grid point [m/s] (one per value), followed along the
        profile where it varies (:mod:`wrdyn.scenarios.measured_speed`; several wheels:
        :mod:`wrdyn.scenarios.measured_wheels`).
    reconstruction : {"cubic", "linear"}
    lead_in : {"section", "level"}
    tail_s : float
        Level track at the last value after the profile, as a time [s], counted.
    waveband_m : (float, float), optional
        Wavelength band [m]: the values are filtered to it (zero-phase) before the simulation.
    speed_resolution_kmh : float
        Where the speed varies: each grid step's speed is rounded to this [km/h].
    """
    args = (reconstruction, lead_in, tail_s, waveband_m, speed_resolution_kmh)
    return _sampled(model, x0_m, step_m, values, speed_m_s, *args)[:3]


def _one_speed(speed_m_s) -> float | None:
    """The one speed [m/s] of a scalar or of an array whose values are all equal; None if it varies."""
    if np.ndim(speed_m_s) == 0:
        return float(positive(speed_m_s, "speed_m_s"))
    sp = np.asarray(speed_m_s, dtype=float)
    if sp.ndim == 1 and sp.size > 0 and np.all(sp == sp[0]):
        return float(positive(float(sp[0]), "speed_m_s"))
    return None


def _sampled(model, x0_m, step_m, values, speed_m_s, reconstruction, lead_in, tail_s, waveband_m, resolution):
    """:func:`sampled_response`, the extremes of every output (those only with several wheels) and
    the rounded speed of each grid step where it varies (else None)."""
    check_reconstruction(reconstruction)
    if lead_in not in LEAD_INS:
        raise ValueError(f"lead_in must be one of {', '.join(LEAD_INS)}, got {lead_in!r}")
    positions, systems = wheel_systems(model)
    V = _one_speed(speed_m_s)
    if V is None:  # a speed that varies along the profile, grid step by grid step
        v = np.asarray(values, dtype=float)
        if waveband_m is not None:
            v = filter_waveband(v, step_m, waveband_m)
        kw = dict(reconstruction=reconstruction, lead_in=lead_in, tail_s=tail_s, resolution_kmh=resolution)
        if len(systems) > 1:  # every wheel at its own position, at the reference point's speeds
            return sampled_varying_wheels_response(positions, systems, x0_m, step_m, v, speed_m_s, **kw)
        *out, steps = varying_sampled(systems[0], x0_m, step_m, v, speed_m_s, **kw)
        return *out, {}, steps
    if len(systems) > 1:
        wheels = sampled_wheels_response(
            positions,
            systems,
            x0_m,
            step_m,
            values,
            V,
            reconstruction=reconstruction,
            lead_in=lead_in,
            tail_s=tail_s,
            waveband_m=waveband_m,
        )
        return *wheels, None
    ss = systems[0]
    substeps, dt = grid_steps(ss, V, step_m)
    lead = math.ceil(transient_steps(ss, dt, lowpass(dt)) / substeps)
    n_tail = math.ceil(float(nonnegative(tail_s, "tail_s")) * V / step_m - 1e-9)
    v = np.asarray(values, dtype=float)
    if waveband_m is not None:
        v = filter_waveband(v, step_m, waveband_m)
    v, x_start = pad_lead_in(v, lead_in, lead, x0_m, step_m, f"{lead * step_m:g} m at {V * 3.6:g} km/h")
    v = np.concatenate((v, np.full(n_tail, v[-1])))
    resp, i_dq, dq, _ = grid_response(
        ss,
        v,
        0,
        v.size,
        0,
        v.size - 1,
        step_m=step_m,
        speed_m_s=V,
        substeps=substeps,
        reconstruction=reconstruction,
        all_outputs=True,
    )
    c0 = lead * substeps
    h = step_m / substeps
    vmax, kmax, tmax = resp.extreme(i_dq, 1.0, c0, dq.size - 1)
    vmin, kmin, tmin = resp.extreme(i_dq, -1.0, c0, dq.size - 1)
    x = x_start + h * np.arange(dq.size)
    counted = slice(c0, None)
    outputs = {name: resp.y[i][counted] for i, name in enumerate(ss.output_names)}
    velocity = outputs.get("dz", outputs.get("v"))
    history = TimeHistory(
        t=x[counted] / V,
        distance=x[counted],
        speed=V,
        eta=resp.d[0, counted],
        deta=resp.d[1, counted],
        z=outputs.get("z"),
        dz=velocity,
        dq=dq[counted],
        outputs=outputs,
    )
    pmax, pmin = x_start + h * (kmax + tmax / dt), x_start + h * (kmin + tmin / dt)
    response = ProfileResponse(
        history=history,
        max_force=vmax,
        time_of_max=(pmax - x0_m) / V,
        position_of_max=pmax,
        min_force=vmin,
        time_of_min=(pmin - x0_m) / V,
        position_of_min=pmin,
        rms_force=float(np.sqrt(np.mean(dq[counted] ** 2))),
    )
    return response, lead * step_m, x_start + lead * step_m, {}, None


def measured_response(
    model: Model | StateSpace,
    path: str | os.PathLike | MeasuredProfile,
    speed_m_s: float | np.ndarray,
    *,
    unit: str | None = None,
    step_m: float | None = None,
    max_gap_m: float | None = None,
    tail_s: float = 0.2,
    reconstruction: str = DEFAULT_RECONSTRUCTION,
    lead_in: str = "section",
    waveband_m: tuple[float, float] | None = None,
    speed_resolution_kmh: float = SPEED_RESOLUTION_KMH,
) -> MeasuredResponse:
    """Read a measured profile and run ``model`` over it (module docstring).

    Parameters
    ----------
    model : Model or StateSpace
    path : str, path-like or MeasuredProfile
        A recording of one piece (see ``read_profile_csv``), or a profile already read.
    speed_m_s : float or ndarray
        V [m/s], > 0; or the speed at each grid point of the (resampled) profile [m/s], followed
        grid step by grid step where it varies (:mod:`wrdyn.scenarios.measured_speed`: each step
        at its first point's speed rounded to ``speed_resolution_kmh``; a model with several
        wheels: every wheel at its own position, at the reference point's speed).
    unit : {"m", "mm"}, optional
        Unit of the irregularity column (default: the header's, else m).
    step_m : float, optional
        Resampling step [m]; default the median spacing.
    max_gap_m : float, optional
        Reject a spacing larger than this [m] (error names the line); default: bridge gaps.
    tail_s : float
        Level track at the last value after the profile, as a time [s] (counted).
    reconstruction : {"cubic", "linear"}
        The profile between grid points (:mod:`wrdyn.excitations.reconstruct`).
    lead_in : {"section", "level"}
        How the start-up is kept out of the statistics (module docstring).
    waveband_m : (float, float), optional
        Wavelength band [m] to filter the profile to before the simulation (zero-phase,
        :mod:`wrdyn.excitations.waveband`); default the whole profile.
    speed_resolution_kmh : float
        Rounding of a varying speed [km/h], > 0 (default 0.1).

    Returns
    -------
    MeasuredResponse
    """
    if isinstance(path, MeasuredProfile):
        profile = path
    else:
        profile = read_profile_csv(path, unit, step=step_m, max_gap=max_gap_m)
    args = (profile.start, profile.step, profile.values, speed_m_s, reconstruction, lead_in, tail_s)
    try:
        response, lead_m, start, extremes, steps = _sampled(model, *args, waveband_m, speed_resolution_kmh)
    except ValueError as exc:
        raise ValueError(f"{profile.source or 'profile'}: {exc}") from None
    if steps is None:
        V = _one_speed(speed_m_s)
        mean, span = V, (V, V)
    else:  # length / running time of the profile's grid steps
        mean, span = steps.size / float(np.sum(1.0 / steps)), (float(steps.min()), float(steps.max()))
    # every wheel's system has the model's A: the resonances of the whole vehicle; the fastest speed
    warning = coarse_sampling_warning(wheel_systems(model)[1][0], span[1], profile.step)
    return MeasuredResponse(
        profile,
        response,
        float(np.max(np.diff(profile.raw_x))),
        reconstruction,
        lead_in,
        lead_m,
        start,
        warning,
        waveband_label(waveband_m),
        extremes,
        mean,
        span,
    )
