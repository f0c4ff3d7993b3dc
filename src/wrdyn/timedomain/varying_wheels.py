"""A model with several wheels at a line speed that varies from grid step to grid step.

The vehicle's reference point (``a = 0``) runs over the section's grid; its grid step ``j`` takes
``h / V_j`` (``V_j`` the speed there), and every wheel moves with it, so wheel ``i`` (at
``a_i``, forward positive) runs the stretch ``[x_j + a_i, x_{j+1} + a_i)`` in that time at
``V_j``. Where ``a_i`` is a whole number ``P_i`` of computation steps (``h / m``), each of the
wheel's computation steps lies inside one polynomial of the reconstruction, at one speed: the
one-wheel time-varying recursion (:func:`wrdyn.timedomain.varying.varying_response`) on the
reconstruction read ``P_i`` substeps further on, with the reference point's speeds, is exact
(its polynomials cut where the wheel's knots fall inside the reference point's grid steps). By
linearity the response is the sum over wheels (as :mod:`wrdyn.timedomain.hold_wheels` at one
speed); every wheel's samples are the vehicle's, so the sum is sample by sample, with both
limits where the speed (and a linear reconstruction's slope) jumps. The 20 Hz low-pass filters
the summed force at each step's ``dt`` (:func:`wrdyn.timedomain.varying.varying_lowpass`).

The substeps are raised, where needed, to the smallest number (at most :data:`MAX_FACTOR` times
the rule's) that makes every ``a_i`` a whole number of computation steps (:func:`wheel_substeps`:
vertical_vehicle's 7.5 m on a 0.2 m grid needs an even number). Wheel positions that no such
number fits are refused in one line, as is a model whose ``A`` has no safe modal form (the
recursion needs it).
"""

from __future__ import annotations

import numpy as np

from .grid import chunk_polynomials
from .hold_wheels import _snap
from .peaks import extreme
from .statespace import StateSpace
from .varying import varying_lowpass, varying_response

__all__ = [
    "MAX_FACTOR",
    "VaryingWheelsResponse",
    "varying_wheels_response",
    "wheel_offsets",
    "wheel_substeps",
]


MAX_FACTOR = 8  # the substeps may be raised up to this many times the rule's to fit the wheels


def _fits(positions_m: np.ndarray, step_m: float, substeps: int) -> bool:
    off = np.asarray(positions_m, dtype=float) * substeps / float(step_m)
    snapped = _snap(off)
    return bool(np.all(snapped == np.round(snapped)))


def wheel_substeps(positions_m: np.ndarray, step_m: float, substeps: int) -> int:
    """The smallest substeps ``>= substeps`` that put every wheel a whole number of computation
    steps from the reference point (module docstring), or one ValueError naming a wheel."""
    for m in range(int(substeps), MAX_FACTOR * int(substeps) + 1):
        if _fits(positions_m, step_m, m):
            return m
    pos = np.asarray(positions_m, dtype=float)
    alone = [
        any(_fits(a, step_m, m) for m in range(int(substeps), MAX_FACTOR * int(substeps) + 1)) for a in pos
    ]
    bad = pos[alone.index(False)] if False in alone else pos[0]
    raise ValueError(
        f"a speed that varies along the section needs every wheel a whole number of computation steps "
        f"from the reference point: a wheel at {bad:g} m is not, on the {step_m:g} m grid with "
        f"{substeps} to {MAX_FACTOR * substeps} substeps; give --speed-kmh, or resample to a step that "
        "divides the wheel positions"
    )


def wheel_offsets(positions_m: np.ndarray, step_m: float, substeps: int) -> np.ndarray:
    """The wheel offsets in whole computation steps (int), or one ValueError (:func:`wheel_substeps`)."""
    if not _fits(positions_m, step_m, substeps):
        wheel_substeps(positions_m, step_m, substeps)  # raises where no substeps fit
        raise ValueError(f"{substeps} substeps per grid step do not put every wheel on a computation step")
    return np.round(_snap(np.asarray(positions_m, dtype=float) * substeps / float(step_m))).astype(int)


class VaryingWheelsResponse:
    """The summed response of every wheel at the vehicle's samples, a ``dt`` per grid step.

    The interface the measured routes use: ``model`` (the first wheel's system: the same ``A``
    and ``C``), ``y`` / ``y_left`` (summed outputs by index), ``dt_steps``, ``dts``,
    ``dt_index``, ``n_samples``, ``extreme``, ``sampled`` and ``wheel_inputs``.
    """

    def __init__(self, wheels: list, outputs: tuple[int, ...]):
        self.wheels = wheels
        first = wheels[0]
        self.model, self.dt, self.dt_steps = first.model, first.dt, first.dt_steps
        self.dts, self.dt_index = first.dts, first.dt_index
        self.y = {o: sum(w.y[o] for w in wheels) for o in outputs}
        self.y_left = {o: sum(w.y_left[o] for w in wheels) for o in outputs}

    @property
    def n_samples(self) -> int:
        """Number of samples N."""
        return self.wheels[0].n_samples

    def _local(self, k: np.ndarray, output: int, points: int):
        """The exact summed output at offsets into the steps ``k`` (each wheel's evaluator, summed)."""
        parts = [w._local(k, output, points) for w in self.wheels]
        return lambda tau: sum(p(tau) for p in parts)

    def extreme(self, output: int, sign: float, c0: int, c1: int) -> tuple[float, int, float]:
        """Largest ``sign * output`` on the steps ``c0 .. c1 - 1``: ``(value, step, offset [s])``."""
        return extreme(self, output, sign, c0, c1, dt_steps=self.dt_steps)

    def sampled(self, outputs) -> tuple[np.ndarray, dict[int, np.ndarray]]:
        """``(d, y)``: the first wheel's input derivatives (4, N) and the summed ``outputs``."""
        return self.wheels[0].inputs.at(np.arange(self.n_samples)), {i: self.y[i] for i in outputs}

    def wheel_inputs(self, wheel: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """``(eta [m], eta' [m/s])`` of wheel ``wheel`` at the samples."""
        d = self.wheels[wheel].inputs.at(np.arange(self.n_samples))
        return d[0], d[1]


def varying_wheels_response(
    systems: tuple[StateSpace, ...],
    positions_m: np.ndarray,
    values: np.ndarray,
    first: int,
    n_points: int,
    j0: int,
    j1: int,
    *,
    step_m: float,
    step_speeds_m_s: np.ndarray,
    substeps: int,
    reconstruction: str,
    filtered: bool = True,
    all_outputs: bool = False,
) -> tuple[VaryingWheelsResponse, int, np.ndarray, np.ndarray | None]:
    """Exact response of a vehicle whose reference point runs over grid points ``j0..j1``, its grid
    step ``j`` at ``step_speeds_m_s[j - j0]`` [m/s] (module docstring).

    The arguments are those of :func:`wrdyn.timedomain.hold_wheels.wheels_grid_response`, with the
    speeds of the reference point's steps instead of one speed; each wheel starts from static
    equilibrium at its first value. Returns ``(response, force output index, summed force [N] at
    the samples, its 20 Hz filtered force [N] or None)``.
    """
    speeds = np.asarray(step_speeds_m_s, dtype=float)
    if speeds.shape != (j1 - j0,) or not np.all(speeds > 0.0):
        raise ValueError(f"step_speeds_m_s must be {j1 - j0} speeds > 0 [m/s], one per grid step")
    m = int(substeps)
    off = wheel_offsets(positions_m, step_m, m)
    ss0 = systems[0]
    i_dq = ss0.output_index(ss0.force_output)
    outputs = tuple(range(ss0.n_outputs)) if all_outputs else (i_dq,)
    wheels = []
    for ss, o in zip(systems, off, strict=True):
        g0, shift = divmod(j0 * m + int(o), m)  # the wheel's first grid step, substeps into it
        g1 = g0 + (j1 - j0) + (1 if shift else 0)
        if g0 < 0 or g1 > n_points - 1:
            raise ValueError(
                f"a wheel at {o * step_m / m:g} m leaves the section (grid {g0}..{g1} of 0..{n_points - 1})"
            )
        coef = chunk_polynomials(values, first, n_points, g0, g1, step_m, reconstruction)
        resp = varying_response(ss, coef, step_m, m, speeds, outputs, shift)
        if resp is None:
            raise ValueError(
                "a speed that varies along the section with several wheels needs a safe modal form of "
                "the model's A (distinct, well-conditioned modes); give --speed-kmh"
            )
        wheels.append(resp)
    resp = VaryingWheelsResponse(wheels, outputs)
    dq = resp.y[i_dq]
    if not filtered:
        return resp, i_dq, dq, None
    # the trapezoid of each step ends on the left limit where the speed changes (one-wheel rule)
    change = m * (np.flatnonzero(np.diff(speeds) != 0.0) + 1)
    end = dq[1:].copy()
    end[change - 1] = resp.y_left[i_dq][change]
    return resp, i_dq, dq, varying_lowpass(dq, resp.dts, resp.dt_index, end)
