"""How one vehicle runs at one speed over a grid: computation step, 20 Hz low-pass and warm-up.

Computation step: the grid step is divided into ``substeps`` so that every period of the fastest
model mode has at least :data:`SAMPLES_PER_PERIOD` samples (the input is one polynomial per grid step,
the stated reconstruction, and the solver is exact for it at any sub-division).

Start-up: every section starts from static equilibrium at its first value, and its first
``warmup_points`` grid steps are its lead-in: the start-up transient decays there like a seam's
mismatch, and no statistic counts before it (``assessed_from_m`` in the table).

Chunks and seams: a long section is cut into chunks of ``chunk_points`` grid steps. Each chunk is
simulated from a warm-up start ``warmup_points`` grid steps before its core, from static
equilibrium, and only its core enters the statistics. The mismatch of the initial state decays
as a free response of the cascade solver + filter; the warm-up is the number of steps after
which the output-weighted modal bound on the force and the filtered force is at most
``TRANSIENT_TOL`` of the mismatch's force scale, every state scaled by its stationary size
(:mod:`wrdyn.timedomain.leadin`), so every seam changes the reported force by at most
``TRANSIENT_TOL`` times the mismatch's force scale. The undamped model
(``c_t = 0``) never forgets its start and is refused.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property, lru_cache

import numpy as np

from ..excitations.reconstruct import DEFAULT_RECONSTRUCTION, check_reconstruction
from ..scenarios.measured_speed import varying_steps
from ..timedomain.grid import (
    LOWPASS_HZ,
    LOWPASS_ORDER,
    SAMPLES_PER_PERIOD,
    SPEED_RESOLUTION_KMH,
    TRANSIENT_TOL,
    grid_steps,
    lowpass,
    transient_steps,
)
from ..timedomain.hold_wheels import wheel_extent, wheel_inputs
from ..validation import positive
from .vehicles import Vehicle

__all__ = [
    "LOWPASS_HZ",
    "LOWPASS_ORDER",
    "SAMPLES_PER_PERIOD",
    "TRANSIENT_TOL",
    "RunPlan",
    "SPEED_RESOLUTION_KMH",
    "run_plan",
    "speed_profile_plan",
]


@dataclass(frozen=True, eq=False)  # holds arrays: compared by identity
class RunPlan:
    """How one vehicle runs at one speed over a grid of one step.

    Attributes
    ----------
    vehicle : Vehicle
    speed_m_s : float
        V [m/s].
    step_m : float
        Grid step of the section [m].
    substeps : int
        Computation samples per grid step.
    dt_s : float
        Computation step ``step_m / (substeps V)`` [s].
    warmup_points : int
        Grid steps simulated before a chunk's core and discarded.
    sos : ndarray
        The 20 Hz low-pass as second-order sections at ``1/dt_s``.
    reconstruction : str
        The profile between grid points (:mod:`wrdyn.excitations.reconstruct`).
    step_speeds_m_s : ndarray or None
        A speed that varies along the section (:func:`speed_profile_plan`): the speed of each of
        its grid steps [m/s], rounded to ``SPEED_RESOLUTION_KMH``; ``speed_m_s`` is then the mean
        speed (length / running time) and ``dt_s`` the smallest step. None: one speed.
    """

    vehicle: Vehicle
    speed_m_s: float
    step_m: float
    substeps: int
    dt_s: float
    warmup_points: int
    sos: np.ndarray = field(repr=False)
    reconstruction: str = DEFAULT_RECONSTRUCTION
    step_speeds_m_s: np.ndarray | None = field(default=None, repr=False)

    @property
    def speed_range_m_s(self) -> tuple[float, float]:
        """Smallest and largest speed [m/s] (the one speed twice where it does not vary)."""
        if self.step_speeds_m_s is None:
            return self.speed_m_s, self.speed_m_s
        return float(self.step_speeds_m_s.min()), float(self.step_speeds_m_s.max())

    @property
    def warmup_m(self) -> float:
        """Warm-up length [m]."""
        return self.warmup_points * self.step_m

    @cached_property
    def wheel_extent(self) -> tuple[int, int]:
        """``(rear, front)``: grid steps the vehicle's rear-most wheel lies behind its reference
        point and the front-most ahead (:func:`wrdyn.timedomain.hold_wheels.wheel_extent`; ``(0,
        0)`` for one wheel). Computed once: every chunk asks for it."""
        return wheel_extent(self.vehicle.wheel_systems()[0], self.step_m)


@lru_cache(maxsize=256)
def run_plan(
    vehicle: Vehicle,
    speed_m_s: float,
    step_m: float,
    tol: float = TRANSIENT_TOL,
    reconstruction: str = DEFAULT_RECONSTRUCTION,
) -> RunPlan:
    """Computation step, filter and warm-up of ``vehicle`` at ``speed_m_s`` on a grid of ``step_m``.

    Parameters
    ----------
    vehicle : Vehicle
    speed_m_s : float
        V [m/s], > 0.
    step_m : float
        Grid step [m], > 0.
    tol : float
        Seam tolerance (see the module docstring), in (0, 1).
    reconstruction : {"cubic", "linear"}
        The profile between grid points (:mod:`wrdyn.excitations.reconstruct`).
    """
    check_reconstruction(reconstruction)
    V = float(positive(speed_m_s, "speed_m_s"))
    step = float(positive(step_m, "step_m"))
    systems = vehicle.wheel_systems()[1]
    ss = systems[0]
    substeps, dt = grid_steps(ss, V, step)
    sos = lowpass(dt)
    warm = transient_steps(ss, dt, sos, float(tol), wheel_inputs(systems))
    return RunPlan(vehicle, V, step, substeps, dt, math.ceil(warm / substeps), sos, reconstruction)


def speed_profile_plan(
    vehicle: Vehicle,
    step_speeds_m_s: np.ndarray,
    step_m: float,
    tol: float = TRANSIENT_TOL,
    reconstruction: str = DEFAULT_RECONSTRUCTION,
    resolution_kmh: float = SPEED_RESOLUTION_KMH,
) -> RunPlan:
    """The plan of ``vehicle`` over a section whose speed varies from grid step to grid step.

    Each grid step runs at its speed rounded to ``resolution_kmh`` (piecewise constant per step);
    the substeps per grid step are those of the slowest speed (so every speed has at least
    :data:`SAMPLES_PER_PERIOD` samples per period and the samples stay uniform in chainage); the
    warm-up is the longer of those at the slowest and the fastest speed. A vehicle with several
    wheels runs grid step ``j`` at the speed of its reference point there, every wheel at its own
    position (:mod:`wrdyn.timedomain.varying_wheels`; the substeps raised where needed to put every
    wheel on a computation step, else one ValueError).

    Parameters
    ----------
    vehicle : Vehicle
    step_speeds_m_s : ndarray
        Speed of each grid step of the section [m/s], > 0.
    step_m : float
        Grid step [m], > 0.
    tol : float
        Seam tolerance (module docstring), in (0, 1).
    reconstruction : {"cubic", "linear"}
    resolution_kmh : float
        Speed resolution [km/h], > 0.
    """
    check_reconstruction(reconstruction)
    step = float(positive(step_m, "step_m"))
    positions, systems = vehicle.wheel_systems()
    wheels = dict(inputs=wheel_inputs(systems), positions_m=positions) if len(systems) > 1 else {}
    try:
        speeds, substeps, warm = varying_steps(
            systems[0], step_speeds_m_s, step, tol, resolution_kmh, **wheels
        )
    except ValueError as exc:
        if not wheels:
            raise
        raise ValueError(f"vehicle {vehicle.name}: {exc}") from None
    dt = step / (substeps * float(speeds.max()))
    mean = speeds.size / float(np.sum(1.0 / speeds))  # length / running time
    return RunPlan(vehicle, mean, step, substeps, dt, warm, lowpass(dt), reconstruction, speeds)
