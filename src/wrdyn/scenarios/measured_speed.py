"""A line speed that varies along a measured profile: the rule shared by ``wrdyn profile`` and
``wrdyn assess`` (issue 14 §1), and the one-wheel run of :mod:`wrdyn.scenarios.measured` with it.

* Grid step ``j`` runs at the speed of its first grid point, rounded to ``resolution_kmh``
  (:func:`wrdyn.timedomain.grid.quantised_speeds`); each run of one rounded speed is solved
  exactly and starts from the end state of the previous one
  (:func:`wrdyn.timedomain.grid.varying_grid_response`).
* The substeps per grid step are those of the slowest speed, so every speed keeps at least
  ``SAMPLES_PER_PERIOD`` samples per period and the samples stay uniform in chainage (the RMS is
  weighted by chainage); the lead-in is the longer of the rule at the slowest and the fastest
  speed (:func:`varying_steps`).
* ``--lead-in level`` runs its level track at the first step's speed, the tail at the last one's.
* A model with several wheels: :func:`wrdyn.scenarios.measured_wheels.sampled_varying_wheels_response`
  (every wheel at its own position, grid step j at the reference point's speed).
"""

from __future__ import annotations

import math

import numpy as np

from ..excitations import RecordedPiece
from ..timedomain import StateSpace, TimeHistory
from ..timedomain.grid import (
    SPEED_RESOLUTION_KMH,
    TRANSIENT_TOL,
    grid_steps,
    lowpass,
    pad_lead_in,
    quantised_speeds,
    transient_steps,
    varying_grid_response,
)
from ..units import KMH
from ..validation import check_samples, nonnegative, positive
from .response import ProfileResponse

__all__ = [
    "SPEED_STEPS_RULE",
    "grid_speeds",
    "speed_override_warning",
    "varying_sampled",
    "varying_steps",
]

#: How a varying speed is followed (the output states it, ``{resolution}`` in km/h).
SPEED_STEPS_RULE = (
    "each grid step at the speed of its first grid point, rounded to {resolution} km/h; the solver exact for "
    "each run of one speed, its state carried across; substeps of the slowest speed (samples uniform "
    "in chainage: statistics weighted by chainage)"
)


def grid_speeds(piece: RecordedPiece, x: np.ndarray) -> tuple[float | None, np.ndarray | None]:
    """``(constant speed [km/h] or None, speed at the grid points x [m/s] or None)`` of a recorded piece.

    The constant speed is given where every value of the speed column is the same (in its own
    unit); the grid speeds are the column interpolated linearly at ``x``.
    """
    if piece.speed is None:
        return None, None
    kmh = piece.speed if piece.speed_unit == "kmh" else piece.speed_m_s / KMH
    constant = float(kmh[0]) if np.all(kmh == kmh[0]) else None
    return constant, np.interp(x, piece.position_m, piece.speed_m_s)


def speed_override_warning(label: str, speeds_m_s: np.ndarray) -> str:
    """The line saying that ``--speed-kmh`` overrides a varying speed column (``label``: where)."""
    lo, hi = float(np.min(speeds_m_s)) / KMH, float(np.max(speeds_m_s)) / KMH
    return f"{label}: its speed column ({lo:.6g} to {hi:.6g} km/h) is overridden by --speed-kmh"


def varying_steps(
    ss: StateSpace,
    step_speeds_m_s: np.ndarray,
    step_m: float,
    tol: float = TRANSIENT_TOL,
    resolution_kmh: float = SPEED_RESOLUTION_KMH,
    inputs: np.ndarray | None = None,
    positions_m: np.ndarray | None = None,
) -> tuple[np.ndarray, int, int]:
    """``(rounded speed of each grid step [m/s], substeps, lead-in [grid steps])`` (module docstring).

    Parameters
    ----------
    ss : StateSpace
    step_speeds_m_s : ndarray
        Speed of each grid step [m/s], > 0.
    step_m : float
        Grid step [m], > 0.
    tol : float
        Start-up / seam tolerance (:data:`wrdyn.timedomain.grid.TRANSIENT_TOL`).
    resolution_kmh : float
        Speed resolution [km/h], > 0.
    inputs : ndarray, optional
        Every wheel's input column, (n, wheels), for the lead-in of a model with several wheels.
    positions_m : ndarray, optional
        The wheels' positions [m] of a model with several wheels: the substeps are raised to put
        every wheel on a computation step (:func:`wrdyn.timedomain.varying_wheels.wheel_substeps`).
    """
    step = float(positive(step_m, "step_m"))
    raw = np.asarray(step_speeds_m_s, dtype=float)
    if raw.ndim != 1 or raw.size < 1 or not np.all(np.isfinite(raw) & (raw > 0.0)):
        raise ValueError("step_speeds_m_s must be speeds > 0 [m/s], one per grid step")
    speeds = quantised_speeds(raw, float(positive(resolution_kmh, "resolution_kmh")))
    v_lo, v_hi = float(speeds.min()), float(speeds.max())
    substeps, _ = grid_steps(ss, v_lo, step)
    if positions_m is not None:
        from ..timedomain.varying_wheels import wheel_substeps

        substeps = wheel_substeps(positions_m, step, substeps)
    warm = 0
    for V in {v_lo, v_hi}:
        dt_v = step / (substeps * V)
        warm = max(warm, math.ceil(transient_steps(ss, dt_v, lowpass(dt_v), float(tol), inputs) / substeps))
    return speeds, substeps, warm


def varying_sampled(
    ss: StateSpace,
    x0_m: float,
    step_m: float,
    values: np.ndarray,
    point_speeds_m_s: np.ndarray,
    *,
    reconstruction: str,
    lead_in: str,
    tail_s: float,
    resolution_kmh: float = SPEED_RESOLUTION_KMH,
) -> tuple[ProfileResponse, float, float, np.ndarray]:
    """One wheel over grid values at the speed of each grid point: ``(response, lead-in [m],
    first counted position [m], rounded speed of each profile grid step [m/s])``.

    ``values`` are already filtered to the waveband; ``point_speeds_m_s`` has one speed per value.
    The times of the history and of the extremes are from the profile's first point.
    """
    v = np.asarray(values, dtype=float)
    sp = np.asarray(point_speeds_m_s, dtype=float)
    if sp.shape != v.shape:
        raise ValueError(f"speed_m_s must be one speed or {v.size} speeds [m/s], one per grid point")
    steps, m, lead = varying_steps(ss, sp[:-1], step_m, resolution_kmh=resolution_kmh)
    n_tail = math.ceil(float(nonnegative(tail_s, "tail_s")) * float(steps[-1]) / step_m - 1e-9)
    v, x_start = pad_lead_in(v, lead_in, lead, x0_m, step_m, f"{lead * step_m:g} m at its speeds")
    n_pre = lead if lead_in == "level" else 0
    run_steps, c_x0 = np.concatenate((np.full(n_pre, steps[0]), steps)), n_pre * m
    v = np.concatenate((v, np.full(n_tail, v[-1])))
    run_steps = np.concatenate((run_steps, np.full(n_tail, steps[-1])))
    duration = float(np.sum(step_m / run_steps))
    check_samples(duration, duration / (run_steps.size * m))  # the work budget, before allocating
    resp, i_dq, dq, _ = varying_grid_response(
        ss,
        v,
        0,
        v.size,
        0,
        v.size - 1,
        step_m=step_m,
        step_speeds_m_s=run_steps,
        substeps=m,
        reconstruction=reconstruction,
        filtered=False,
        all_outputs=True,
    )
    response = _summary(ss, resp, i_dq, dq, x_start, step_m / m, lead * m, c_x0)
    return response, lead * step_m, x_start + lead * step_m, steps


def _summary(ss, resp, i_dq, dq, x_start, h, c0, c_x0) -> ProfileResponse:
    """Extremes, RMS and history of the counted samples ``c0:`` of a varying-speed response
    (its ``sampled``, ``extreme`` and ``dt_steps``)."""
    t = np.concatenate(([0.0], np.cumsum(resp.dt_steps)))
    t -= t[c_x0]  # from the profile's first point
    x = x_start + h * np.arange(dq.size)
    vmax, kmax, tmax = resp.extreme(i_dq, 1.0, c0, dq.size - 1)
    vmin, kmin, tmin = resp.extreme(i_dq, -1.0, c0, dq.size - 1)
    d, y = resp.sampled(range(len(ss.output_names)))
    counted = slice(c0, None)
    outputs = {name: y[i][counted] for i, name in enumerate(ss.output_names)}
    distance = x[counted]
    history = TimeHistory(
        t=t[counted],
        distance=distance,
        speed=float((distance[-1] - distance[0]) / (t[-1] - t[c0])) if distance.size > 1 else 0.0,
        eta=d[0, counted],
        deta=d[1, counted],
        z=outputs.get("z"),
        dz=outputs.get("dz", outputs.get("v")),
        dq=dq[counted],
        outputs=outputs,
    )
    return ProfileResponse(
        history=history,
        max_force=vmax,
        time_of_max=float(t[kmax] + tmax),
        position_of_max=x_start + h * (kmax + tmax / resp.dt_steps[kmax]),
        min_force=vmin,
        time_of_min=float(t[kmin] + tmin),
        position_of_min=x_start + h * (kmin + tmin / resp.dt_steps[kmin]),
        rms_force=float(np.sqrt(np.mean(dq[counted] ** 2))),
    )
