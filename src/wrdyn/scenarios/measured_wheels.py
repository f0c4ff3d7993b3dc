"""A measured profile under a model with several wheels: every wheel at its own position.

The multi-wheel branch of :func:`wrdyn.scenarios.measured.sampled_response` (the same rules, the
same reconstruction; :mod:`wrdyn.timedomain.hold_wheels` for the solver). Positions are the
vehicle's reference point's (``a = 0`` of the model's wheel positions, forward positive):

* ``lead_in="section"``: the run starts with the rear-most wheel on the profile's first point,
  the vehicle at its static equilibrium on the profile; statistics count once the rear-most wheel
  has also run the lead-in (``assessed_from_m`` = profile start + rear overhang + lead-in).
* ``lead_in="level"``: level track at the first value precedes the profile, long enough that the
  vehicle has run its lead-in before the front-most wheel reaches the profile's start.
* The run ends when the front-most wheel reaches the end of the profile and of its ``tail_s`` of
  level track at the last value (as ``wrdyn assess`` ends a section with the front-most wheel on
  its last point): every wheel reads only the recording and the stated level track. A defect in
  the last ``a_max - a_min`` of a profile passes under the rear wheels only with a tail that long.

The wheel-rail force is the model's (``SPEC`` ``wheel_rail_force``); every output's extremes are
located too (:func:`output_extremes`).
"""

from __future__ import annotations

import math

import numpy as np

from ..excitations.waveband import filter_waveband
from ..timedomain import TimeHistory
from ..timedomain.grid import grid_steps, lowpass, pad_lead_in, transient_steps
from ..timedomain.hold_wheels import WheelsResponse, wheel_extent, wheel_inputs, wheels_grid_response
from ..validation import check_samples, nonnegative
from .response import ProfileResponse

__all__ = ["output_extremes", "sampled_varying_wheels_response", "sampled_wheels_response"]


def output_extremes(
    resp: WheelsResponse, names, c0: int, x_first: float, h: float, dt_steps: np.ndarray | None = None
) -> dict[str, dict]:
    """``{output: {max, position_of_max_m, min, position_of_min_m}}`` of every output from sample ``c0``.

    Located between samples like the force's (``extreme``); positions of the reference point [m].
    ``dt_steps``: the step [s] of every computation step where the speed varies.
    """
    out = {}
    last = resp.n_samples - 1

    def dt(k: int) -> float:
        return resp.dt if dt_steps is None else float(dt_steps[k])

    for i, name in enumerate(names):
        vmax, kmax, tmax = resp.extreme(i, 1.0, c0, last)
        vmin, kmin, tmin = resp.extreme(i, -1.0, c0, last)
        out[name] = {
            "max": vmax,
            "position_of_max_m": x_first + h * (kmax + tmax / dt(kmax)),
            "min": vmin,
            "position_of_min_m": x_first + h * (kmin + tmin / dt(kmin)),
        }
    return out


def sampled_wheels_response(
    positions_m: np.ndarray,
    systems: tuple,
    x0_m: float,
    step_m: float,
    values: np.ndarray,
    speed_m_s: float,
    *,
    reconstruction: str,
    lead_in: str,
    tail_s: float,
    waveband_m: tuple[float, float] | None,
) -> tuple[ProfileResponse, float, float, dict[str, dict]]:
    """``(response, lead_in_m, assessed_from_m, output extremes)`` (module docstring).

    Parameters
    ----------
    positions_m : ndarray
        Wheel positions ``a_i`` [m] (``wheel_systems``).
    systems : tuple of StateSpace
        One single-input system per wheel.
    x0_m, step_m : float
        First grid position and grid step [m].
    values : ndarray
        Irregularity at the grid points [m].
    speed_m_s : float
        V [m/s], > 0 (checked by the caller).
    reconstruction, lead_in, tail_s, waveband_m
        As for :func:`wrdyn.scenarios.measured.sampled_response`.
    """
    ss, V = systems[0], float(speed_m_s)
    substeps, dt = grid_steps(ss, V, step_m)
    lead = math.ceil(transient_steps(ss, dt, lowpass(dt), inputs=wheel_inputs(systems)) / substeps)
    rear, front = wheel_extent(positions_m, step_m)
    n_tail = math.ceil(float(nonnegative(tail_s, "tail_s")) * V / step_m - 1e-9)
    v = np.asarray(values, dtype=float)
    if waveband_m is not None:
        v = filter_waveband(v, step_m, waveband_m)
    overhangs = (rear + front) * step_m
    needed = f"{lead * step_m:g} m and the wheels' overhangs {overhangs:g} m at {V * 3.6:g} km/h"
    n_pre = rear + lead + front
    v, x_start = pad_lead_in(v, lead_in, n_pre, x0_m, step_m, needed)
    v = np.concatenate((v, np.full(n_tail, v[-1])))
    j0, j1 = rear, v.size - 1 - front
    check_samples(len(systems) * (v.size - 1) * step_m / V, dt)  # one run per wheel: the work budget
    resp, i_dq, dq, _ = wheels_grid_response(
        systems,
        positions_m,
        v,
        0,
        v.size,
        j0,
        j1,
        step_m=step_m,
        speed_m_s=V,
        substeps=substeps,
        reconstruction=reconstruction,
        all_outputs=True,
    )
    c0, h = lead * substeps, step_m / substeps
    x_first = x_start + j0 * step_m
    extremes = output_extremes(resp, ss.output_names, c0, x_first, h)
    force = extremes[ss.output_names[i_dq]]
    x = x_first + h * np.arange(dq.size)
    counted = slice(c0, None)
    outputs = {name: resp.y[i][counted] for i, name in enumerate(ss.output_names)}
    eta, deta = resp.wheel_inputs(0)
    history = TimeHistory(
        t=x[counted] / V,
        distance=x[counted],
        speed=V,
        eta=eta[counted],
        deta=deta[counted],
        z=outputs.get("z"),
        dz=outputs.get("dz", outputs.get("v")),
        dq=dq[counted],
        outputs=outputs,
    )
    response = ProfileResponse(
        history=history,
        max_force=force["max"],
        time_of_max=(force["position_of_max_m"] - x0_m) / V,
        position_of_max=force["position_of_max_m"],
        min_force=force["min"],
        time_of_min=(force["position_of_min_m"] - x0_m) / V,
        position_of_min=force["position_of_min_m"],
        rms_force=float(np.sqrt(np.mean(dq[counted] ** 2))),
    )
    start = x_first + c0 * h
    lead_m = n_pre * step_m if lead_in == "level" else start - x0_m
    return response, lead_m, start, extremes


def sampled_varying_wheels_response(
    positions_m: np.ndarray,
    systems: tuple,
    x0_m: float,
    step_m: float,
    values: np.ndarray,
    point_speeds_m_s: np.ndarray,
    *,
    reconstruction: str,
    lead_in: str,
    tail_s: float,
    resolution_kmh: float,
) -> tuple[ProfileResponse, float, float, dict[str, dict], np.ndarray]:
    """:func:`sampled_wheels_response` at the speed of each grid point: ``(response, lead_in_m,
    assessed_from_m, output extremes, rounded speed of each profile grid step [m/s])``.

    The reference point's grid step ``j`` runs at the rounded speed of the profile's grid step
    under it (:func:`wrdyn.scenarios.measured_speed.varying_steps`; the level lead-in at the first
    step's speed, the tail at the last one's), every wheel at its own position
    (:mod:`wrdyn.timedomain.varying_wheels`). ``values`` are already filtered to the waveband.
    Times are from where the reference point is at the profile's first point (at the first
    step's speed where it starts beyond it).
    """
    from ..timedomain.varying_wheels import varying_wheels_response
    from .measured_speed import varying_steps

    v = np.asarray(values, dtype=float)
    sp = np.asarray(point_speeds_m_s, dtype=float)
    if sp.shape != v.shape:
        raise ValueError(f"speed_m_s must be one speed or {v.size} speeds [m/s], one per grid point")
    ss = systems[0]
    steps, m, lead = varying_steps(
        ss,
        sp[:-1],
        step_m,
        resolution_kmh=resolution_kmh,
        inputs=wheel_inputs(systems),
        positions_m=positions_m,
    )
    rear, front = wheel_extent(positions_m, step_m)
    n_tail = math.ceil(float(nonnegative(tail_s, "tail_s")) * float(steps[-1]) / step_m - 1e-9)
    overhangs = (rear + front) * step_m
    needed = f"{lead * step_m:g} m and the wheels' overhangs {overhangs:g} m at its speeds"
    n_pre = rear + lead + front
    v, x_start = pad_lead_in(v, lead_in, n_pre, x0_m, step_m, needed)
    pre = n_pre if lead_in == "level" else 0
    run_steps = np.concatenate((np.full(pre, steps[0]), steps, np.full(n_tail, steps[-1])))
    v = np.concatenate((v, np.full(n_tail, v[-1])))
    j0, j1 = rear, v.size - 1 - front
    ref_steps = run_steps[j0:j1]  # the reference point's grid steps
    duration = float(np.sum(step_m / ref_steps))
    check_samples(len(systems) * duration, duration / (ref_steps.size * m))  # one run per wheel
    resp, i_dq, dq, _ = varying_wheels_response(
        systems,
        positions_m,
        v,
        0,
        v.size,
        j0,
        j1,
        step_m=step_m,
        step_speeds_m_s=ref_steps,
        substeps=m,
        reconstruction=reconstruction,
        filtered=False,
        all_outputs=True,
    )
    c0, h = lead * m, step_m / m
    x_first = x_start + j0 * step_m
    extremes = output_extremes(resp, ss.output_names, c0, x_first, h, resp.dt_steps)
    force = extremes[ss.output_names[i_dq]]
    x = x_first + h * np.arange(dq.size)
    t = np.concatenate(([0.0], np.cumsum(resp.dt_steps))) + (x_first - x0_m) / float(ref_steps[0])

    def time_at(position: float) -> float:  # the reference point's time at a position [s]
        k = min(int((position - x_first) // h), dq.size - 2)
        return float(t[k] + (position - x[k]) / h * resp.dt_steps[k])

    counted = slice(c0, None)
    outputs = {name: resp.y[i][counted] for i, name in enumerate(ss.output_names)}
    eta, deta = resp.wheel_inputs(0)
    history = TimeHistory(
        t=t[counted],
        distance=x[counted],
        speed=float((x[-1] - x[c0]) / (t[-1] - t[c0])) if dq.size - c0 > 1 else float(ref_steps[-1]),
        eta=eta[counted],
        deta=deta[counted],
        z=outputs.get("z"),
        dz=outputs.get("dz", outputs.get("v")),
        dq=dq[counted],
        outputs=outputs,
    )
    response = ProfileResponse(
        history=history,
        max_force=force["max"],
        time_of_max=time_at(force["position_of_max_m"]),
        position_of_max=force["position_of_max_m"],
        min_force=force["min"],
        time_of_min=time_at(force["position_of_min_m"]),
        position_of_min=force["position_of_min_m"],
        rms_force=float(np.sqrt(np.mean(dq[counted] ** 2))),
    )
    start = x_first + c0 * h
    lead_m = n_pre * step_m if lead_in == "level" else start - x0_m
    return response, lead_m, start, extremes, steps
