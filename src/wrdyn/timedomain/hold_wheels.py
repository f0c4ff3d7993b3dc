"""The exact response of a model with several wheels to a reconstructed profile (measured route).

A model with wheels at ``a_i`` (forward positive, ``SPEC["wheels"]``) has one input column per
wheel: ``x' = A x + sum_i B_i eta(x_v + a_i)``, ``y = C x + sum_i (D_i eta_i + E_i eta_i' + F_i
eta_i'')``, ``x_v`` the position of the vehicle's reference point (``a = 0``). By linearity the
response is the sum over wheels of the single-input responses ``(A, B_i, C, D_i, E_i, F_i)``.

Wheel ``i`` meets the reconstructed profile ``S`` at ``x_v + a_i``. It is run by the exact
piecewise-cubic solver (:func:`wrdyn.timedomain.grid.grid_response`) on ITS OWN knot-aligned grid
(the same grid step and computation step, the start at the grid point at or behind the wheel), so
its input is exactly the spline. The vehicle's common samples lie a constant fraction of a
computation step ``tau_i`` after wheel ``i``'s samples; there the wheel's state is
``exp(A tau_i) x_k + Q(tau_i) d_k`` (:func:`wrdyn.timedomain.hold.hold_blocks` over ``tau_i``), its
outputs follow from the same cubic, and between samples :meth:`HoldResponse.output_at` is exact.
So every output, the wheel-rail force included, is the model's output of the trajectory on the
reconstructed profile with every wheel at its own position, at any time.

Positions: the vehicle's reference point runs on the section's grid (reference index ``j``: at
``x0 + j step``, wheel ``i`` at ``j + a_i / step`` grid steps); a wheel offset within
:data:`SNAP` of a whole number of grid (or computation) steps is taken as that number.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .grid import grid_response, lowpass_force
from .hold import HoldResponse, _by_output_at, hold_blocks
from .statespace import StateSpace, as_state_space

__all__ = ["WheelsResponse", "wheel_extent", "wheel_inputs", "wheel_systems", "wheels_grid_response"]

SNAP = 1e-9  # a wheel offset this close to a whole number of steps [steps] is that number
_BLOCK = 32768  # samples per block when the states are read back (bounds the memory)


def wheel_systems(model) -> tuple[np.ndarray, tuple[StateSpace, ...]]:
    """``(positions a_i [m], one single-input StateSpace per wheel)`` of a model.

    A model with one input (or a :class:`StateSpace`) gives ``([0.0], (its realisation,))``. A
    model with several wheels gives ``(A, B[:, i], C, D[:, i], E[:, i], F[:, i])`` for each wheel,
    its outputs named as in ``SPEC`` and its wheel-rail force marked.
    """
    realise = getattr(model, "state_space", None)
    if realise is None or not callable(realise):
        return np.zeros(1), (as_state_space(model),)
    A, B, C, D, E, F = (np.asarray(x, dtype=float) for x in realise())
    if B.ndim < 2 or B.shape[1] == 1:
        return np.zeros(1), (as_state_space(model),)
    from .wheels import wheel_positions

    positions = wheel_positions(model)
    if positions.size != B.shape[1]:
        raise ValueError(f"model {model.name!r}: {positions.size} wheel positions for {B.shape[1]} inputs")
    spec = model.spec
    systems = tuple(
        StateSpace(
            A, B[:, i], C, D[:, i], E[:, i], spec.output_names, F=F[:, i], force_output=spec.wheel_rail_force
        )
        for i in range(B.shape[1])
    )
    return positions, systems


def wheel_inputs(systems: tuple[StateSpace, ...]) -> np.ndarray:
    """Every wheel's input column ``B_i``, (n, wheels): what drives the lead-in's reference track
    (:func:`wrdyn.timedomain.grid.transient_steps`)."""
    return np.column_stack([np.asarray(s.B, dtype=float) for s in systems])


def _snap(x: np.ndarray | float) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    r = np.round(x)
    return np.where(np.abs(x - r) < SNAP, r, x)


def wheel_extent(positions_m: np.ndarray, step_m: float) -> tuple[int, int]:
    """``(rear, front)``: grid steps the rear-most wheel lies behind and the front-most ahead, >= 0.

    The reference point can run from grid point ``rear`` to ``n - 1 - front`` with every wheel on
    a grid of ``n`` points. One wheel at 0 gives ``(0, 0)``.
    """
    off = _snap(np.asarray(positions_m, dtype=float) / float(step_m))
    return max(0, math.ceil(-float(off.min()))), max(0, math.ceil(float(off.max())))


@dataclass(frozen=True)
class _Wheel:
    """One wheel's run: its response, and where the vehicle's samples lie in it."""

    response: HoldResponse
    shift: int  # the vehicle's sample k is this wheel's sample k + shift ...
    tau: float  # ... plus tau [s], 0 <= tau < dt


class WheelsResponse:
    """The summed response of every wheel at the vehicle's common samples (module docstring).

    The interface of :class:`~wrdyn.timedomain.hold.HoldResponse` that the measured route uses:
    ``dt``, ``model`` (the first wheel's system: the same ``A`` and ``C``), ``y`` and ``y_left``
    (outputs at the samples, by index), ``output_at`` and ``extreme``; ``wheel_inputs`` gives each
    wheel's ``(eta, eta')`` at the samples.
    """

    # One peak search for both: it reads only dt, model.A, y, y_left and output_at.
    extreme = HoldResponse.extreme
    _local = _by_output_at  # the peak search's evaluator, by output_at

    def __init__(self, wheels: list[_Wheel], n_samples: int, outputs: tuple[int, ...]):
        self.wheels = wheels
        self.model = wheels[0].response.model
        self.dt = wheels[0].response.dt
        self.n_samples = int(n_samples)
        self.y = {o: np.zeros(self.n_samples) for o in outputs}
        self.y_left = {o: np.zeros(self.n_samples) for o in outputs}
        for w in wheels:
            for o, (right, left) in self._sampled(w, outputs).items():
                self.y[o] += right
                self.y_left[o] += left

    def _sampled(self, w: _Wheel, outputs: tuple[int, ...]) -> dict[int, tuple[np.ndarray, np.ndarray]]:
        """Wheel ``w``'s share of each output at the vehicle's samples (right and left limits)."""
        r, k = w.response, slice(w.shift, w.shift + self.n_samples)
        if w.tau == 0.0:
            return {o: (r.y[o][k], r.y_left[o][k]) for o in outputs}
        m, t = r.model, w.tau
        P, Q = hold_blocks(m.A, m.B, t)  # the state tau after a sample, from the state and d there
        rows = list(outputs)
        direct = np.outer(m.D[rows], [1.0, t, t * t / 2, t**3 / 6])  # eta, eta', eta'' at tau from d
        direct += np.outer(m.E[rows], [0.0, 1.0, t, t * t / 2])
        if m.has_curvature_term:
            direct += np.outer(m.F[rows], [0.0, 0.0, 1.0, t])
        weights = m.C[rows] @ Q + direct
        out = np.stack([r.inputs.combine(wt)[k] for wt in weights])
        c_state = m.C[rows] @ P
        for b in range(0, self.n_samples, _BLOCK):
            ks = w.shift + np.arange(b, min(b + _BLOCK, self.n_samples))
            out[:, b : b + ks.size] += c_state @ r.states(ks).T
        # tau inside a computation step: no knot of the wheel's input there, the limits agree
        return {o: (out[i], out[i]) for i, o in enumerate(rows)}

    def output_at(self, k: np.ndarray, tau: np.ndarray, output: int) -> np.ndarray:
        """Exact summed output ``output`` at offsets ``tau`` in ``[0, dt]`` [s] after samples ``k``."""
        k = np.asarray(k, dtype=int).reshape(-1)
        tau = np.asarray(tau, dtype=float).reshape(-1)
        total = np.zeros(k.size)
        for w in self.wheels:
            kw, tw = k + w.shift, tau + w.tau
            carry = (tw > self.dt) & (kw < w.response.n_samples - 1)
            total += w.response.output_at(kw + carry, np.where(carry, tw - self.dt, tw), output)
        return total

    def wheel_inputs(self, wheel: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """``(eta [m], eta' [m/s])`` of wheel ``wheel`` at the vehicle's samples."""
        w = self.wheels[wheel]
        d = w.response.inputs.at(w.shift + np.arange(self.n_samples))
        t = w.tau
        return d[0] + t * d[1] + t * t / 2 * d[2] + t**3 / 6 * d[3], d[1] + t * d[2] + t * t / 2 * d[3]


def wheels_grid_response(
    systems: tuple[StateSpace, ...],
    positions_m: np.ndarray,
    values: np.ndarray,
    first: int,
    n_points: int,
    j0: int,
    j1: int,
    *,
    step_m: float,
    speed_m_s: float,
    substeps: int,
    reconstruction: str,
    sos: np.ndarray | None = None,
    all_outputs: bool = False,
) -> tuple[WheelsResponse, int, np.ndarray, np.ndarray | None]:
    """Exact response of a vehicle whose reference point runs over grid points ``j0..j1``.

    Each wheel starts from static equilibrium at its first value (the vehicle at its static
    equilibrium on the profile under its wheels). The arguments are those of
    :func:`~wrdyn.timedomain.grid.grid_response`, with one system and position per wheel:

    Parameters
    ----------
    systems : tuple of StateSpace
        One single-input system per wheel (:func:`wheel_systems`).
    positions_m : ndarray
        The wheels' positions ``a_i`` [m], forward positive.
    values : ndarray
        Section values [m] from grid index ``first``; they must cover every wheel's run
        (``j0 + a_min / step .. j1 + a_max / step``) widened by the reconstruction's reach.
    first, n_points : int
        Grid index of ``values[0]`` and grid points of the whole section.
    j0, j1 : int
        The reference point's first and last grid point; every wheel must stay on the section.
    step_m, speed_m_s, substeps, reconstruction, sos, all_outputs
        As for ``grid_response``: grid step [m], V [m/s], computation samples per grid step, the
        reconstruction, the 20 Hz low-pass of the summed force, every output or the force only.

    Returns
    -------
    (response, force output index, summed force [N] at the samples, its filtered force [N] or None)
    """
    m = int(substeps)
    off = _snap(np.asarray(positions_m, dtype=float) / step_m)
    n_common = (j1 - j0) * m + 1
    wheels = []
    for ss, o in zip(systems, off, strict=True):
        g = math.floor(j0 + o)
        frac = _snap((j0 + o - g) * m)  # computation steps into the wheel's first grid step
        shift = math.floor(frac)
        tau = float(frac - shift) * step_m / (m * speed_m_s)
        g1 = g + (j1 - j0) + (1 if shift or tau else 0)
        if g < 0 or g1 > n_points - 1:
            raise ValueError(
                f"a wheel at {o * step_m:g} m leaves the section (grid {g}..{g1} of 0..{n_points - 1})"
            )
        resp, _, _, _ = grid_response(
            ss,
            values,
            first,
            n_points,
            g,
            g1,
            step_m=step_m,
            speed_m_s=speed_m_s,
            substeps=m,
            reconstruction=reconstruction,
            all_outputs=True,
        )
        wheels.append(_Wheel(resp, shift, tau))
    ss0 = systems[0]
    i_dq = ss0.output_index(ss0.force_output)
    outputs = tuple(range(ss0.n_outputs)) if all_outputs else (i_dq,)
    resp = WheelsResponse(wheels, n_common, outputs)
    dq = resp.y[i_dq]
    filt = None
    if sos is not None:
        filt = lowpass_force(sos, dq)
    return resp, i_dq, dq, filt
