"""The exact FOH response of a :class:`StateSpace` to a sampled irregularity (:func:`simulate_lti`).

The input derivative at samples
-------------------------------
A piecewise-linear input has two one-sided slopes at a sample.  ``slope="central"`` (default)
uses their mean ``(eta_{k+1} - eta_{k-1}) / (2 dt)``, i.e. the mean of the left and right limits
of the exact FOH output; it is second-order accurate for a smooth input.  ``slope="backward"``
uses the left slope ``(eta_k - eta_{k-1})/dt`` (the left limit ``y(t_k^-)`` of the exact FOH
response) and ``slope="forward"`` the right slope ``(eta_{k+1} - eta_k)/dt`` (``y(t_k^+)``); both
are only first-order accurate for smooth inputs.  The history starts on level track, so the
left slope at the first sample is 0; after the last sample nothing is known, so the right slope
at the last sample is taken equal to its left slope.  When the profile is analytic pass the exact
``deta`` array: it is then used for the ``E`` term and ``slope`` is ignored.

Initial state
-------------
By default the history starts from rest: ``x(t_0) = 0`` with level track (``eta = 0``) before
``t_0``.  ``x0="equilibrium"`` starts at the static equilibrium for the constant input
``eta_0`` (``A x0 = -B eta_0``), which is the rest state when ``eta_0 = 0``; an array sets the
state explicitly.  The state is continuous in time even if ``eta_0 != 0`` (a step), because
``eta'`` does not enter the state equation.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg

from ..validation import as_float_array
from .discretise import Discretisation, _propagate_modal, _propagate_scan, discretise
from .statespace import StateSpace, as_state_space
from .steps import COND_MAX, modes

if TYPE_CHECKING:  # pragma: no cover
    from ..models import Model

__all__ = ["Extrema", "LTIResponse", "refined_extrema", "simulate_lti"]


_SLOPES = ("central", "backward", "forward")
_METHODS = ("auto", "modal", "scan")


def _sample_slope(eta: np.ndarray, dt: float, slope: str) -> np.ndarray:
    """Input derivative at samples from the piecewise-linear input (module docstring)."""
    seg = np.diff(eta) / dt  # slope of segment k, between samples k and k+1
    left = np.concatenate(([0.0], seg))  # level track before t_0
    right = np.concatenate((seg, seg[-1:] if seg.size else [0.0]))
    if slope == "backward":
        return left
    if slope == "forward":
        return right
    return 0.5 * (left + right)


def _sample_curvature(deta: np.ndarray, dt: float) -> np.ndarray:
    """``eta''`` at the samples: central differences of the slopes (one-sided at the ends)."""
    if deta.size < 2:
        return np.zeros_like(deta)
    return np.gradient(deta, dt)


@dataclass(frozen=True)
class Extrema:
    """Maximum and minimum of one output, located between samples.

    Attributes
    ----------
    max_value, min_value : float
        Extreme values [output unit].
    max_time, min_time : float
        Their times [s].
    """

    max_value: float
    max_time: float
    min_value: float
    min_time: float

    @property
    def abs_max(self) -> float:
        """Largest absolute value ``max(|max_value|, |min_value|)`` [output unit]."""
        return max(abs(self.max_value), abs(self.min_value))


@dataclass(frozen=True)
class LTIResponse:
    """Sampled exact FOH response of a :class:`StateSpace` model.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Sample times [s], uniform step ``dt``.
    eta : ndarray, shape (N,)
        Input irregularity at the samples [m].
    deta : ndarray, shape (N,)
        Input derivative used for the ``E`` term [m/s] (exact if given, else per ``slope``).
    x : ndarray, shape (N, n)
        States at the samples (exact for the FOH input).
    y : ndarray, shape (N, p)
        Outputs at the samples.
    disc : Discretisation
        The discretisation (model, ``dt``, ``Phi``, ``Gamma0``, ``Gamma1``).
    method : str
        ``"modal"`` or ``"scan"``: how the recursion was run.
    """

    t: np.ndarray
    eta: np.ndarray
    deta: np.ndarray
    x: np.ndarray
    y: np.ndarray
    disc: Discretisation
    method: str

    @property
    def dt(self) -> float:
        """Time step [s]."""
        return self.disc.dt

    @cached_property
    def _modal(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
        """Eigen-decomposition of A for closed-form sub-step evaluation (None if ill conditioned)."""
        m = self.disc.model
        try:
            lam, W, Winv = modes(m.A, what="A", cond_max=COND_MAX)
        except ValueError:
            return None
        return lam, W, Winv, Winv @ m.B

    def _states_at(self, k: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Exact FOH states at ``t_k + tau`` (arrays of segment indices and offsets), shape (m, n).

        With ``A = W diag(lam) W^-1``: ``Phi = W e^{lam tau} W^-1``, ``G0 = tau W phi1 W^-1 B``,
        ``Gs = tau^2 W phi2 W^-1 B`` with ``phi1(z) = (e^z - 1)/z``, ``phi2(z) = (e^z - 1 - z)/z^2``
        (Taylor series for small ``|z|``); batched ``expm`` of the augmented matrix otherwise.
        """
        m = self.disc.model
        dt = self.disc.dt
        s = (self.eta[k + 1] - self.eta[k]) / dt
        modal = self._modal
        if modal is None:
            n = m.n_states
            F = np.zeros((n + 2, n + 2))
            F[:n, :n], F[:n, n], F[n, n + 1] = m.A, m.B, 1.0
            X = scipy.linalg.expm(F[None] * tau[:, None, None])
            return (
                np.einsum("mij,mj->mi", X[:, :n, :n], self.x[k])
                + X[:, :n, n] * self.eta[k][:, None]
                + X[:, :n, n + 1] * s[:, None]
            )
        lam, W, Winv, beta = modal
        z = lam[None, :] * tau[:, None]
        small = np.abs(z) < 1e-2
        zs = np.where(small, 1.0, z)
        ez = np.exp(z)
        phi1 = np.where(small, 1 + z / 2 + z**2 / 6 + z**3 / 24 + z**4 / 120, np.expm1(zs) / zs)
        phi2 = np.where(small, 0.5 + z / 6 + z**2 / 24 + z**3 / 120 + z**4 / 720, (np.expm1(zs) - zs) / zs**2)
        q = (
            ez * (self.x[k] @ Winv.T)
            + (tau[:, None] * phi1) * beta[None, :] * self.eta[k][:, None]
            + (tau[:, None] ** 2 * phi2) * beta[None, :] * s[:, None]
        )
        return (q @ W.T).real

    def _outputs_at(self, k: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Exact outputs at ``t_k + tau`` on segments ``k`` (0 <= tau <= dt), shape (m, p).

        The state is the exact FOH solution; ``eta`` is the FOH line and ``eta'`` (E term) the
        linear interpolation of the sample values ``deta``, so the result is continuous and
        equals ``y`` at both samples.
        """
        m = self.disc.model
        dt = self.disc.dt
        k = np.asarray(k, dtype=int)
        tau = np.asarray(tau, dtype=float)
        xs = self._states_at(k, tau)
        e = self.eta[k] + (self.eta[k + 1] - self.eta[k]) * (tau / dt)
        de = self.deta[k] + (self.deta[k + 1] - self.deta[k]) * (tau / dt)
        out = xs @ m.C.T + np.outer(e, m.D) + np.outer(de, m.E)
        if m.has_curvature_term:
            dd = _sample_curvature(self.deta, dt)
            out += np.outer(dd[k] + (dd[k + 1] - dd[k]) * (tau / dt), m.F)
        return out

    def evaluate(self, times: np.ndarray | float) -> np.ndarray:
        """Exact continuous FOH outputs at arbitrary times inside ``[t[0], t[-1]]``.

        Parameters
        ----------
        times : float or array_like
            Times [s].

        Returns
        -------
        ndarray, shape (len(times), p)
        """
        tq = np.atleast_1d(as_float_array(times, "times")).reshape(-1)
        t0, dt, N = self.t[0], self.disc.dt, self.t.size
        if np.any(tq < t0 - 1e-9 * dt) or np.any(tq > self.t[-1] + 1e-9 * dt):
            raise ValueError("times must lie within the simulated interval")
        if N == 1:
            return np.repeat(self.y[:1], tq.size, axis=0)
        k = np.clip(np.floor((tq - t0) / dt).astype(int), 0, N - 2)
        tau = np.clip(tq - self.t[k], 0.0, dt)
        return self._outputs_at(k, tau)

    def extrema(self, output: int | str, refine: bool = True) -> Extrema:
        """Max and min of one output, refined between samples.

        The best sample is found, then on each of the two adjacent segments the exact continuous
        response is maximised by bounded Brent search (``xatol = 1e-10 dt``).  A peak that does
        not lie next to the best sample (step much coarser than the response) is not sought.

        Parameters
        ----------
        output : int or str
            Output index or name.
        refine : bool
            If False return the best samples only.
        """
        i = self.disc.model.output_index(output) if isinstance(output, str) else int(output)
        return refined_extrema(
            self.t, self.y[:, i], self.disc.dt, lambda seg, tau: self._outputs_at([seg], [tau])[0, i], refine
        )


def refined_extrema(
    t: np.ndarray, y: np.ndarray, dt: float, value_at: Callable[[int, float], float], refine: bool = True
) -> Extrema:
    """Max and min of the samples ``y`` at ``t``, refined on the two segments beside the best sample.

    ``value_at(seg, tau)`` is the exact continuous output at ``t[seg] + tau``, ``0 <= tau <= dt``;
    bounded Brent search, ``xatol = 1e-10 dt`` (:meth:`LTIResponse.extrema`).
    """
    import scipy.optimize  # here: the measured route (and the CLI's start-up) never pays for it

    vals = []
    for sign in (1.0, -1.0):
        ys = sign * y
        k = int(np.argmax(ys))
        best_v, best_t = ys[k], t[k]
        if refine:
            for seg in (k - 1, k):
                if 0 <= seg < t.size - 1:
                    r = scipy.optimize.minimize_scalar(
                        lambda tau, seg=seg, sg=sign: -sg * value_at(seg, tau),
                        bounds=(0.0, dt),
                        method="bounded",
                        options={"xatol": 1e-10 * dt},
                    )
                    if -r.fun > best_v:
                        best_v, best_t = -float(r.fun), float(t[seg] + r.x)
        vals.append((sign * float(best_v), float(best_t)))
    (vmax, tmax), (vmin, tmin) = vals
    return Extrema(vmax, tmax, vmin, tmin)


def _initial_state(model: StateSpace, x0: object, eta0: float) -> np.ndarray:
    n = model.n_states
    if x0 is None or (isinstance(x0, str) and x0 == "rest"):
        return np.zeros(n)
    if isinstance(x0, str):
        if x0 != "equilibrium":
            raise ValueError(f"x0 must be None, 'rest', 'equilibrium' or an array, got {x0!r}")
        try:
            return np.linalg.solve(model.A, -model.B * eta0)
        except np.linalg.LinAlgError:
            raise ValueError("x0='equilibrium' needs a non-singular A") from None
    arr = as_float_array(x0, "x0").reshape(-1)
    if arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"x0 must be {n} finite numbers, got {x0!r}")
    return arr


def simulate_lti(
    model: StateSpace | Model,
    dt: float,
    eta: np.ndarray,
    deta: np.ndarray | None = None,
    *,
    t0: float = 0.0,
    x0: object = None,
    slope: str = "central",
    method: str = "auto",
) -> LTIResponse:
    """Exact FOH response of a linear model to a uniformly sampled irregularity.

    Parameters
    ----------
    model : StateSpace or Model
        Continuous model (a model gives its realisation, ``to_state_space()``).
    dt : float
        Sample step [s].
    eta : array_like, shape (N,)
        Irregularity at ``t_k = t0 + k dt`` [m]; piecewise linear in between.
    deta : array_like, shape (N,), optional
        Exact ``d eta/dt`` at the samples [m/s] (analytic profile); used for the ``E`` term.
    t0 : float
        Time of the first sample [s].
    x0 : None, "rest", "equilibrium" or array_like
        Initial state at ``t0`` (default rest, ``x = 0``).
    slope : {"central", "backward", "forward"}
        Sample slope when ``deta`` is not given (module docstring).
    method : {"auto", "modal", "scan"}
        Recursion algorithm; ``"auto"`` = modal, or scan if ``Phi`` is not well diagonalisable.

    Returns
    -------
    LTIResponse
    """
    model = as_state_space(model)
    if slope not in _SLOPES:
        raise ValueError(f"slope must be one of {_SLOPES}, got {slope!r}")
    if method not in _METHODS:
        raise ValueError(f"method must be one of {_METHODS}, got {method!r}")
    eta = as_float_array(eta, "eta")
    if eta.ndim != 1 or eta.size < 1 or not np.all(np.isfinite(eta)):
        raise ValueError("eta must be a non-empty 1-D array of finite numbers [m]")
    disc = discretise(model, dt)
    t0 = float(as_float_array(t0, "t0"))
    if deta is None:
        deta_s = _sample_slope(eta, disc.dt, slope)
    else:
        deta_s = as_float_array(deta, "deta")
        if deta_s.shape != eta.shape or not np.all(np.isfinite(deta_s)):
            raise ValueError("deta must be finite and have the shape of eta")
    x0v = _initial_state(model, x0, float(eta[0]))

    b = disc.Phi @ disc.Gamma1 + disc.Gamma0 - disc.Gamma1
    xi0 = x0v - disc.Gamma1 * eta[0]
    xi = None
    used = method
    if method in ("auto", "modal"):
        xi = _propagate_modal(disc.Phi, b, eta, xi0)
        used = "modal"
        if xi is None and method == "modal":
            raise ValueError("Phi is not safely diagonalisable; use method='scan' or 'auto'")
    if xi is None:
        xi = _propagate_scan(disc.Phi, b, eta, xi0)
        used = "scan"
    x = xi
    x += disc.Gamma1[:, None] * eta  # (n, N)
    y = model.C @ x
    y += model.D[:, None] * eta
    y += model.E[:, None] * deta_s  # (p, N)
    if model.has_curvature_term:
        y += model.F[:, None] * _sample_curvature(deta_s, disc.dt)
    t = t0 + disc.dt * np.arange(eta.size)
    return LTIResponse(t, eta, deta_s, x.T, y.T, disc, used)
