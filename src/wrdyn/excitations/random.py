"""A seeded random irregularity of a given spectrum (spectral representation, paper convention)."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..validation import as_float_array, nonnegative, positive, real_scalar
from .base import Profile

__all__ = ["OVERSAMPLE", "RandomProfile", "grid_points"]

#: Default points of the fine grid per shortest wavelength [1].
OVERSAMPLE = 32.0


def grid_points(length_m: float, shortest_wavelength_m: float, oversample: float = OVERSAMPLE) -> float:
    """About how many points the fine grid of a realisation has: its work size, known before it is made."""
    return oversample * float(length_m) / float(shortest_wavelength_m)


class RandomProfile(Profile):
    """Seeded random irregularity with one-sided spectrum ``S_Omega`` in the PAPER convention.

    Convention: ``sigma^2 = (1/pi) int_0^inf S_Omega dOmega`` (eq. 25; equivalently the two-sided
    density).  The realisation is the spectral representation on the wavenumber grid
    ``Omega_k = k dOmega``, ``dOmega = 2 pi / length``, keeping the ``Omega_k`` in
    ``[omega_min, omega_max]``::

        eta(x) = sum_k a_k cos(Omega_k (x - start) + phi_k),   a_k = sqrt(2 S(Omega_k) dOmega / pi)

    with independent uniform phases ``phi_k`` (``random_amplitudes=False``, the default) so the
    variance over the support is exactly ``sum a_k^2 / 2``, the Riemann sum of
    ``(1/pi) int S dOmega`` over the band.  With ``random_amplitudes=True`` the complex
    coefficients are circular Gaussian with ``E|c_k|^2 = a_k^2`` (a Gaussian process).

    Evaluation: ``eta``, ``eta'`` and ``eta''`` are computed on a fine grid of step
    ``<= (2 pi/omega_max)/oversample`` by inverse real FFTs, and ``eta``/``deta`` at arbitrary
    ``x`` by cubic Hermite interpolation (error ~ ``(2 pi/oversample)^4/384`` relative for the
    shortest wavelength, 4e-6 at the default 32).  :meth:`eta_exact` sums the cosines directly.

    The profile is periodic with period ``length``, so ``eta(end) = eta(start)``; outside the
    support the level is that value.  ``taper`` [m] > 0 multiplies by a half-cosine window of that
    length at both ends so the profile starts and ends at level 0 (the variance then drops).

    Parameters
    ----------
    spectrum : callable
        Vectorised ``S_Omega(Omega)`` [m^2/(rad/m)] of ``Omega`` [rad/m].
    length : float
        Support length = period [m].
    omega_min, omega_max : float
        Wavenumber band [rad/m].
    seed : int, numpy.random.Generator or None
        Random source (``numpy.random.default_rng(seed)``).
    start : float
        Start of the support [m].
    random_amplitudes : bool
        Gaussian amplitudes instead of deterministic ones.
    oversample : float
        Fine-grid points per shortest wavelength (>= 8).
    taper : float
        End taper length [m] (0 = none).
    """

    def __init__(
        self,
        spectrum: Callable[[np.ndarray], np.ndarray],
        length: float,
        omega_min: float,
        omega_max: float,
        seed: int | np.random.Generator | None = None,
        *,
        start: float = 0.0,
        random_amplitudes: bool = False,
        oversample: float = OVERSAMPLE,
        taper: float = 0.0,
    ):
        if not callable(spectrum):
            raise TypeError("spectrum must be a callable S_Omega(Omega)")
        self.start = real_scalar(start, "start")
        length = float(positive(length, "length"))
        self.end = self.start + length
        omin = float(nonnegative(omega_min, "omega_min"))
        omax = float(positive(omega_max, "omega_max"))
        if not omax > omin:
            raise ValueError(f"omega_max must be > omega_min, got {omega_min!r}, {omega_max!r}")
        oversample = float(positive(oversample, "oversample"))
        if oversample < 8:
            raise ValueError(f"oversample must be >= 8, got {oversample!r}")
        self.taper = float(nonnegative(taper, "taper"))
        if 2 * self.taper > length:
            raise ValueError("taper must be at most half the length")
        self.d_omega = 2.0 * np.pi / length
        k = np.arange(
            max(1, math.ceil(omin / self.d_omega - 1e-9)), math.floor(omax / self.d_omega + 1e-9) + 1
        )
        if k.size == 0:
            raise ValueError(
                f"no wavenumber k*2pi/length in [{omin}, {omax}] rad/m: band too narrow for length {length} m"
            )
        # k is taken within 1e-9 of the band's ends: keep each line inside the band, not an ulp out
        self.omega = np.clip(k * self.d_omega, omin, omax)
        S = np.broadcast_to(np.asarray(spectrum(self.omega), dtype=float), self.omega.shape)
        if not np.all(np.isfinite(S)) or np.any(S < 0):
            raise ValueError("spectrum must return finite values >= 0 on the band")
        self.amplitude = np.sqrt(2.0 * S * self.d_omega / np.pi)
        rng = np.random.default_rng(seed)
        if random_amplitudes:
            g = rng.standard_normal((2, k.size))
            self.coef = self.amplitude * (g[0] + 1j * g[1]) / np.sqrt(2.0)
        else:
            self.coef = self.amplitude * np.exp(1j * rng.uniform(0.0, 2.0 * np.pi, k.size))
        self.shortest_wavelength = 2.0 * np.pi / self.omega[-1]
        import scipy.fft  # here: the measured route (and the CLI's start-up) never pays for them
        import scipy.interpolate

        # fine grid by inverse real FFT
        n = scipy.fft.next_fast_len(
            int(max(math.ceil(length / (self.shortest_wavelength / oversample)), 2 * k[-1] + 2)), real=True
        )
        n += n % 2
        X = np.zeros(n // 2 + 1, dtype=complex)
        X[k] = self.coef * (n / 2.0)
        xg = self.start + np.arange(n + 1) * (length / n)
        vals = []
        for order in range(3):
            v = scipy.fft.irfft(X * (1j * np.arange(n // 2 + 1) * self.d_omega) ** order, n)
            vals.append(np.append(v, v[0]))
        self._grid = xg
        self._g_eta, self._g_d1, self._g_d2 = vals
        self._sp0 = scipy.interpolate.CubicHermiteSpline(xg, vals[0], vals[1])
        self._sp1 = scipy.interpolate.CubicHermiteSpline(xg, vals[1], vals[2])
        self.level_before = self.level_after = 0.0 if self.taper > 0 else float(vals[0][0])

    @property
    def variance(self) -> float:
        """Variance of the untapered realisation over the support ``sum |c_k|^2 / 2`` [m^2]."""
        return float(np.sum(np.abs(self.coef) ** 2) / 2.0)

    def _window(self, u):
        T = self.taper
        if T == 0:
            return np.ones(u.shape), np.zeros(u.shape)
        L = self.length
        w, dw = np.ones(u.shape), np.zeros(u.shape)
        for m, d, sgn in ((u < T, u, 1.0), (u > L - T, L - u, -1.0)):
            w[m] = 0.5 * (1.0 - np.cos(np.pi * d[m] / T))
            dw[m] = sgn * 0.5 * (np.pi / T) * np.sin(np.pi * d[m] / T)
        return w, dw

    def _eta(self, u):
        w, _ = self._window(u)
        return w * self._sp0(u + self.start)

    def _deta(self, u):
        w, dw = self._window(u)
        x = u + self.start
        return w * self._sp1(x) + dw * self._sp0(x)

    def eta_exact(self, x: object) -> np.ndarray:
        """Untapered ``eta`` on the support by direct summation of the cosines [m] (slow)."""
        u = np.atleast_1d(as_float_array(x, "x")) - self.start
        out = np.empty(u.shape)
        for i in range(0, u.size, 4096):
            ph = np.exp(1j * np.outer(u[i : i + 4096], self.omega))
            out[i : i + 4096] = (ph @ self.coef).real
        return out

    def grid(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The untapered realisation on its FFT grid: ``(x [m], eta [m], deta [m/m])``."""
        return self._grid.copy(), self._g_eta.copy(), self._g_d1.copy()
