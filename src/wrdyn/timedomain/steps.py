"""One of each: the time-step rule and the "is this matrix safely diagonalisable" guard.

Every time-domain path of wrdyn takes its step and its modal decompositions from here:

* :func:`fastest_angular_frequency` and :func:`slowest_decay_rate`, read off the eigenvalues of a
  model's ``A`` [rad/s, 1/s];
* :func:`time_step`, the one step rule: the smallest of the profile's shortest wavelength over
  (points per wavelength * V), the fastest model period over points per period, and a requested
  step [s];
* :func:`modes`, ``M = V diag(lam) V^-1``, refused with one :class:`ValueError` that says why
  (non-finite eigenvectors, repeated eigenvalues, ill-conditioned eigenvectors: typically a
  critically damped mode, where ``M`` is defective).

Each caller keeps its own numbers (points per period, thresholds) as arguments.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

__all__ = ["COND_MAX", "fastest_angular_frequency", "modes", "slowest_decay_rate", "time_step"]

#: Default largest condition number of the eigenvector matrix accepted by :func:`modes` [1].
COND_MAX = 1e6


def _matrix(state_space: object) -> np.ndarray:
    """``state_space.A``, or ``state_space`` itself when it is the matrix."""
    return np.asarray(getattr(state_space, "A", state_space))


def fastest_angular_frequency(state_space: object) -> float:
    """The largest eigenvalue modulus ``max |lam(A)|`` [rad/s] of a state space (or of ``A``).

    Parameters
    ----------
    state_space : StateSpace or array_like, shape (n, n)
        A model's realisation (its ``A`` is used) or the matrix ``A`` [1/s].

    Returns
    -------
    float
        The fastest angular frequency [rad/s] (the natural frequency of an underdamped mode,
        the decay rate of a real one).
    """
    A = np.ascontiguousarray(_matrix(state_space))
    return _fastest_of(A.tobytes(), A.dtype.str, A.shape)


@lru_cache(maxsize=256)
def _fastest_of(a: bytes, dtype: str, shape: tuple[int, ...]) -> float:
    """:func:`fastest_angular_frequency` of ``A`` given as bytes, once per matrix (every file,
    chunk and speed of a run asks it of the same few models)."""
    A = np.frombuffer(a, dtype=np.dtype(dtype)).reshape(shape)
    return float(np.max(np.abs(np.linalg.eigvals(A))))


def slowest_decay_rate(state_space: object) -> float:
    """``-max Re lam(A)`` [1/s]: the decay rate of the slowest mode (<= 0 if one does not decay).

    Parameters
    ----------
    state_space : StateSpace or array_like, shape (n, n)
        A model's realisation (its ``A`` is used) or the matrix ``A`` [1/s].

    Returns
    -------
    float
        Decay rate [1/s]; its inverse is the slowest time constant [s].
    """
    return float(-np.max(np.linalg.eigvals(_matrix(state_space)).real))


def _positive(value: object, name: str) -> float:
    v = float(value)
    if not (v > 0.0 and math.isfinite(v)):
        raise ValueError(f"{name} must be finite and > 0, got {value!r}")
    return v


def time_step(
    state_space: object,
    *,
    points_per_period: float,
    shortest_wavelength_m: float | None = None,
    speed_m_s: float | None = None,
    points_per_wavelength: float | None = None,
    requested_s: float | None = None,
    fastest_rad_s: float | None = None,
) -> float:
    """The largest time step [s] the rule allows: the smallest of the bounds that are given.

    * ``(shortest_wavelength_m / speed_m_s) / points_per_wavelength``: the profile's shortest
      wavelength (as a time) over points per wavelength;
    * ``2 pi / (w * points_per_period)``: the fastest model period over points per period, ``w``
      = :func:`fastest_angular_frequency` (or ``fastest_rad_s``); no bound when ``w = 0``;
    * ``requested_s``.

    Parameters
    ----------
    state_space : StateSpace or array_like or None
        The model (its ``A``); None when ``fastest_rad_s`` is given.
    points_per_period : float
        Samples per period of the fastest mode [1], > 0.
    shortest_wavelength_m : float, optional
        The profile's shortest wavelength [m]; with ``speed_m_s``.
    speed_m_s : float, optional
        Running speed V [m/s], > 0.
    points_per_wavelength : float, optional
        Samples per shortest wavelength [1]; default ``points_per_period``.
    requested_s : float, optional
        A requested largest step [s], > 0.
    fastest_rad_s : float, optional
        The fastest angular frequency [rad/s] to use instead of the eigenvalues of ``A`` (the
        dipped joint counts the undamped natural frequencies).

    Returns
    -------
    float
        The step [s]; ``inf`` when nothing bounds it (a model without dynamics, no profile and
        no request).
    """
    ppp = _positive(points_per_period, "points_per_period")
    step = math.inf
    w = fastest_angular_frequency(state_space) if fastest_rad_s is None else float(fastest_rad_s)
    if w > 0:
        step = 2.0 * math.pi / (w * ppp)
    if (shortest_wavelength_m is None) != (speed_m_s is None):
        raise ValueError("give shortest_wavelength_m and speed_m_s together")
    if shortest_wavelength_m is not None:
        ppw = (
            ppp
            if points_per_wavelength is None
            else _positive(points_per_wavelength, "points_per_wavelength")
        )
        lam = _positive(shortest_wavelength_m, "shortest_wavelength_m")
        # (lam / V) / ppw as random_track always had it: its steps per period, ceil(period / step),
        # land on an integer in exact arithmetic, so the rounding of this quotient is kept bit for bit
        step = min(step, lam / _positive(speed_m_s, "speed_m_s") / ppw)
    if requested_s is not None:
        step = min(step, _positive(requested_s, "requested_s"))
    return step


def modes(
    matrix: np.ndarray,
    *,
    what: str,
    cond_max: float = COND_MAX,
    min_relative_gap: float | None = None,
    advice: str | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``matrix = V diag(lam) V^-1``, or one ValueError saying why it is not safely diagonalisable.

    Refused when the eigenvectors are not finite; when two eigenvalues are closer than
    ``min_relative_gap * max |lam|`` (if given); when ``cond(V)`` is not finite or exceeds
    ``cond_max``. Both tests catch a critically damped mode (a double, defective eigenvalue).

    Parameters
    ----------
    matrix : ndarray, shape (n, n)
        A continuous ``A`` [1/s] or a discrete transition matrix ``Phi`` [1].
    what : str
        What the matrix is, for the message (e.g. ``"Phi"``).
    cond_max : float
        Largest accepted 2-norm condition number of ``V`` [1]; ``inf`` accepts any finite one.
    min_relative_gap : float, optional
        Smallest accepted distance between two eigenvalues relative to the largest modulus [1].
    advice : str, optional
        What to do instead, appended to the message.

    Returns
    -------
    (lam, V, V_inv) : ndarrays, shapes (n,), (n, n), (n, n)
        Eigenvalues (in the matrix's units), eigenvectors (unit columns) and the inverse of ``V``.
    """
    lam, V = np.linalg.eig(matrix)
    why = None
    if not np.all(np.isfinite(V)):
        why = "its eigenvectors are not finite"
    elif min_relative_gap is not None and np.min(
        np.where(np.eye(lam.size, dtype=bool), np.inf, np.abs(lam[:, None] - lam[None, :]))
    ) <= min_relative_gap * np.max(np.abs(lam)):
        why = (
            f"repeated eigenvalues (closer than {min_relative_gap:g} of the largest modulus), "
            "e.g. the system is (nearly) critically damped"
        )
    else:
        cond = float(np.linalg.cond(V))
        if not math.isfinite(cond) or cond > cond_max:
            why = (
                f"ill-conditioned eigenvectors (cond {cond:.3g} > {cond_max:g}): (nearly) repeated "
                "eigenvalues, e.g. the system is (nearly) critically damped"
            )
    if why is not None:
        raise ValueError(f"{what} is not safely diagonalisable: {why}" + (f"; {advice}" if advice else ""))
    return lam, V, np.linalg.inv(V)
