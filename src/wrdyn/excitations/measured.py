"""Measured profiles on a uniform grid and the resampling onto it (the reader is :mod:`.recording`)."""

from __future__ import annotations

import math

import numpy as np

from ..validation import as_float_array
from .base import Profile
from .reconstruct import DEFAULT_RECONSTRUCTION, check_reconstruction, segment_polynomials

__all__ = ["MeasuredProfile", "grid_step", "resample_uniform", "uniform_samples"]


class MeasuredProfile(Profile):
    """Measured profile on a uniform grid, read between grid points by the stated reconstruction.

    ``eta`` and ``deta`` are the value and the exact slope of the reconstruction
    (:mod:`wrdyn.excitations.reconstruct`: ``"cubic"``, the default, or ``"linear"``; a linear
    slope at a grid point is that of the step after it). Outside the data the track is level at
    the first / last value.  ``shortest_wavelength = 2 step``.

    Attributes
    ----------
    x : ndarray
        Uniform grid positions [m].
    values : ndarray
        Irregularity on the grid [m].
    step : float
        Grid step [m].
    raw_x, raw_values : ndarray
        The data as read (positions [m], irregularity [m]).
    source : str
        File name or description.
    reconstruction : str
        How the profile is read between grid points.
    """

    def __init__(
        self,
        x: np.ndarray,
        values: np.ndarray,
        *,
        raw_x=None,
        raw_values=None,
        source: str = "",
        reconstruction: str = DEFAULT_RECONSTRUCTION,
    ):
        x = as_float_array(x, "x")
        values = as_float_array(values, "values")
        if x.ndim != 1 or x.shape != values.shape or x.size < 2:
            raise ValueError("x and values must be 1-D arrays of the same length >= 2")
        self.x, self.values = x, values
        self.step = grid_step(x)
        self.start, self.end = float(x[0]), float(x[-1])
        self.level_before, self.level_after = float(values[0]), float(values[-1])
        self.shortest_wavelength = 2.0 * self.step
        self.pieces = x.size - 1
        self.reconstruction = check_reconstruction(reconstruction)
        self._coef = segment_polynomials(values, self.step, reconstruction)
        self.raw_x = x if raw_x is None else raw_x
        self.raw_values = values if raw_values is None else raw_values
        self.source = source

    def _piece(self, u):
        k = np.clip(np.floor(u / self.step).astype(int), 0, self.pieces - 1)
        return self._coef[k].T, u - k * self.step

    def _eta(self, u):
        (c0, c1, c2, c3), r = self._piece(u)
        return c0 + r * (c1 + r * (c2 + r * c3))

    def _deta(self, u):
        (_, c1, c2, c3), r = self._piece(u)
        return c1 + r * (2.0 * c2 + 3.0 * r * c3)


def grid_step(x: np.ndarray) -> float:
    """The step [m] of a uniform grid ``x`` [m], as :class:`MeasuredProfile` states it."""
    return float((x[-1] - x[0]) / (x.size - 1))


def uniform_samples(
    raw_x: np.ndarray, raw_values: np.ndarray, step: float | None, source: str
) -> tuple[np.ndarray, np.ndarray]:
    """``(grid, values)``: the uniform grid ``raw_x[0] + j*step`` [m] and the data at it.

    The values are the data interpolated linearly (``np.interp``). No reconstruction is built:
    this is the part of :func:`resample_uniform` that a reader needs, without the spline's
    coefficients (which ``wrdyn assess`` builds per chunk).

    Parameters
    ----------
    raw_x : ndarray
        Strictly increasing positions [m], at least 2.
    raw_values : ndarray
        Irregularity at ``raw_x`` [m].
    step : float or None
        Grid step [m], > 0; default the median spacing.
    source : str
        Name used in the error message.
    """
    rx, rv = raw_x, raw_values
    h = _median_spacing(rx) if step is None else step
    n = math.floor((rx[-1] - rx[0]) / h * (1 + 1e-12)) + 1
    if n < 2:
        raise ValueError(f"{source}: step {h} m is longer than the profile ({rx[-1] - rx[0]} m)")
    grid = rx[0] + h * np.arange(n)
    return grid, _interp(grid, rx, rv)


def _median_spacing(x: np.ndarray) -> float:
    """``median(diff(x))``; where every spacing is the same, that one (no partition needed)."""
    d = np.diff(x)
    lo, hi = d.min(), d.max()
    return float(lo) if lo == hi else float(np.median(d))


def _interp(grid: np.ndarray, x: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``np.interp(grid, x, v)``, without its search where the grid is ``x`` itself.

    There each value is the data at a node, which ``np.interp`` returns as is; the zeros are
    still taken from ``np.interp`` so that even the sign of a zero is its result.
    """
    if grid.size != x.size or not np.array_equal(grid, x):
        return np.interp(grid, x, v)
    out = v.copy()
    zeros = np.flatnonzero(v == 0.0)
    out[zeros] = np.interp(grid[zeros], x, v)
    return out


def resample_uniform(
    raw_x: np.ndarray, raw_values: np.ndarray, step: float | None, source: str
) -> MeasuredProfile:
    """Resample read data onto the uniform grid ``raw_x[0] + j*step`` by linear interpolation.

    Parameters
    ----------
    raw_x : ndarray
        Strictly increasing positions [m], at least 2.
    raw_values : ndarray
        Irregularity at ``raw_x`` [m].
    step : float or None
        Grid step [m], > 0; default the median spacing.
    source : str
        Name used in the error message and kept as ``MeasuredProfile.source``.
    """
    grid, values = uniform_samples(raw_x, raw_values, step, source)
    return MeasuredProfile(grid, values, raw_x=raw_x, raw_values=raw_values, source=source)
