"""Random track: a seeded realisation of a track spectrum run through the time-domain solver.

The realisation is :class:`wrdyn.excitations.RandomProfile` (spectral representation on the lines
``Omega_k = k 2 pi / track_length`` inside the chosen wavelength band, paper convention
``sigma^2 = (1/pi) int S dOmega``). Its force history gives the time-domain RMS force, which is
compared with the frequency-domain ``sigma_dq`` over the SAME band, ``omega = V Omega`` in
``[2 pi V / wavelength_max, 2 pi V / wavelength_min]``: the cross-check tying the two halves of
wrdyn together.

Why the two agree: with deterministic amplitudes (the default) the realisation is a sum of
sinusoids of fixed power, so its steady-state mean-square force over the whole track (one period)
is exactly ``sum_k |c_k|^2/2 |H_dq(V Omega_k)|^2`` -- a Riemann sum of the closed-form integral.
The only differences are that quadrature error (lines ``2 pi/track_length`` apart) and the
solver's error (within 6e-3 of the RMS at the default 40 points per wavelength, over 200 random
cases of ``scripts/bench_random_accuracy.py``). The start-up transient is kept out by a lead-in of
10 decay time constants of the slowest mode over the end of the same (periodic) realisation; the
statistics then cover exactly one period of the steady state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..excitations import RandomProfile
from ..frequency import force_mean_square
from ..models import Model
from ..spectra import TrackSpectrum, get_spectrum
from ..timedomain import StateSpace, TimeHistory, simulate, slowest_decay_rate, time_step
from ..timedomain.wheels import wheel_state_spaces
from ..validation import check_samples, positive

__all__ = [
    "DEFAULT_WAVELENGTH_BAND_M",
    "RandomTrackResult",
    "band_force_mean_square",
    "default_wavelength_band",
    "random_track_response",
    "welch_psd",
]

#: Wavelength band [m] for spectra that give no validity band (the paper's German spectrum):
#: 0.5 m is the paper's 100 Hz limit at 180 km/h; 300 m is 2 pi / Omega_r of eq. 4.
DEFAULT_WAVELENGTH_BAND_M = (0.5, 300.0)

_SETTLING_TIME_CONSTANTS = 10.0  # e^-10 = 4.5e-5 of the start-up transient is left


def default_wavelength_band(spectrum: TrackSpectrum, track_length_m: float) -> tuple[float, float]:
    """Default (shortest, longest) wavelength [m]: the spectrum's validity band, else
    :data:`DEFAULT_WAVELENGTH_BAND_M`; the longest is capped at the track length. A band open at the
    short end (the Sato spectrum's, shortest wavelength 0) takes the default shortest wavelength."""
    band = spectrum.band_wavelength_m or DEFAULT_WAVELENGTH_BAND_M
    shortest = band[0] if band[0] > 0 else DEFAULT_WAVELENGTH_BAND_M[0]
    return shortest, min(band[1], float(track_length_m))


def band_force_mean_square(
    model: Model, speed_m_s: float, spectrum: TrackSpectrum, omega_min: float, omega_max: float
) -> float:
    """Frequency-domain mean-square force (1/pi) int G_dq d omega over [omega_min, omega_max] [N^2].

    The shared :func:`wrdyn.frequency.force_mean_square` (closed form where there is one), over
    exactly the requested band: not clipped to the spectrum's validity band, because the
    realisation uses the spectrum over the same band.

    Parameters
    ----------
    model : Model
    speed_m_s : float
        V [m/s].
    spectrum : TrackSpectrum
        Any built-in spectrum.
    omega_min, omega_max : float
        Band [rad/s].
    """
    ms = force_mean_square(model, speed_m_s, spectrum, omega_min, omega_max, clip_to_band=False)
    return float(ms)


def welch_psd(signal: np.ndarray, dt_s: float, segment_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Welch PSD of a sampled signal in the paper convention, sigma^2 = (1/pi) int G d omega.

    Parameters
    ----------
    signal : ndarray
        Samples [unit].
    dt_s : float
        Sample step [s].
    segment_s : float
        Welch segment length [s] (Hann window, 50 % overlap); sets the resolution 1/segment_s Hz.

    Returns
    -------
    omega : ndarray
        Angular frequency [rad/s].
    G : ndarray
        PSD [unit^2/(rad/s)] (= one-sided per-Hz estimate / 2).
    """
    import scipy.signal  # here: the measured route (and the CLI's start-up) never pays for it

    nperseg = min(int(round(float(positive(segment_s, "segment_s")) / dt_s)), np.size(signal))
    f, P = scipy.signal.welch(signal, fs=1.0 / dt_s, nperseg=nperseg)
    return 2.0 * np.pi * f, P / 2.0


@dataclass(frozen=True)
class RandomTrackResult:
    """Time-domain and frequency-domain RMS force for one random track realisation.

    Attributes
    ----------
    model : Model
    spectrum : TrackSpectrum
    speed, track_length : float
        V [m/s] and length of the realisation [m].
    wavelength_band : tuple of float
        (shortest, longest) wavelength [m] of the realisation.
    omega_band : tuple of float
        The same band as angular frequency V 2 pi / wavelength [rad/s].
    profile : RandomProfile
    history : TimeHistory
    settle_time : float
        Length of the lead-in [s]: the run starts at ``t = -settle_time`` on the end of the
        (periodic) realisation, so that ``t >= 0`` is one period of the steady state.
    rms_force : float
        Time-domain RMS of dq over one period, ``t >= 0`` [N].
    rms_force_frequency_domain : float
        Closed-form sigma_dq over ``omega_band`` [N].
    rms_force_lines : float
        sqrt(sum |c_k|^2/2 |H_dq(V Omega_k)|^2) [N]: the exact steady-state RMS of this
        realisation's spectral lines.
    rms_irregularity, rms_irregularity_spectrum : float
        RMS of eta over the track [m] and sqrt of the spectrum's variance in the band [m].
    """

    model: Model
    spectrum: TrackSpectrum
    speed: float
    track_length: float
    wavelength_band: tuple[float, float]
    omega_band: tuple[float, float]
    profile: RandomProfile
    history: TimeHistory
    settle_time: float
    rms_force: float
    rms_force_frequency_domain: float
    rms_force_lines: float
    rms_irregularity: float
    rms_irregularity_spectrum: float

    @property
    def steady(self) -> np.ndarray:
        """Mask of the samples used for the statistics: one period, after the lead-in."""
        return self.history.t >= 0.0

    def force_psd(self, segment_s: float = 4.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Welch PSD of dq after settling and the model's ``|H_dq|^2 G`` at the same frequencies.

        Returns ``(omega [rad/s], Welch [N^2/(rad/s)], model [N^2/(rad/s)])``, paper convention.
        """
        omega, G = welch_psd(self.history.dq[self.steady], self.history.response.dt, segment_s)
        model_psd = self.model.h_dq_abs2(omega, self.speed) * self.spectrum.temporal_psd(omega, self.speed)
        return omega, G, model_psd


def _settle_time(model: StateSpace, period: float) -> float:
    """10 time constants of the slowest mode, at most one period (0 if undamped)."""
    decay = slowest_decay_rate(model)
    return min(_SETTLING_TIME_CONSTANTS / decay, period) if decay > 0 else 0.0


def _run_periodic(model: Model, profile: RandomProfile, V: float, ppw: float) -> tuple[TimeHistory, float]:
    """Run over one full period of the (periodic) realisation, after a settling lead-in.

    The lead-in is the end of the same realisation (periodic continuation), so after it the
    response is the periodic steady state, and the samples ``t >= 0`` cover exactly one period:
    their mean square is that of the spectral lines, free of start-up and window effects. With
    several wheels, wheel ``i`` reads the one realisation at ``x + a_i`` (its own position).
    """
    positions, systems = wheel_state_spaces(model)
    ss = systems[0]  # every wheel's part has the model's A: its step and its slowest decay
    dt_max = time_step(
        ss, points_per_period=ppw, shortest_wavelength_m=profile.shortest_wavelength, speed_m_s=V
    )
    period = profile.length / V
    check_samples(len(systems) * (period + _settle_time(ss, period)), dt_max)  # before allocating
    n_period = math.ceil(period / dt_max)
    dt = period / n_period
    settle = _settle_time(ss, period)
    k = np.arange(-math.ceil(settle / dt), n_period)
    x = profile.start + np.mod(V * dt * k[:, None] + positions[None, :], profile.length)
    if len(systems) == 1:
        x = x[:, 0]
    source = ss if len(systems) == 1 else model
    history = simulate(source, dt * k, profile.eta(x), V * profile.deta(x), speed=V, x0="equilibrium")
    return history, settle


def random_track_response(
    model: Model,
    speed_m_s: float,
    spectrum: str | TrackSpectrum = "high",
    track_length_m: float = 20000.0,
    seed: int | None = 1,
    *,
    wavelength_min_m: float | None = None,
    wavelength_max_m: float | None = None,
    random_amplitudes: bool = False,
    points_per_wavelength: float = 40.0,
) -> RandomTrackResult:
    """Run ``model`` over a seeded random track and compare the RMS force with the closed form.

    Parameters
    ----------
    model : Model
    speed_m_s : float
        V [m/s], > 0.
    spectrum : str or TrackSpectrum
        Registry name (``"high"``, ``"low"``, ``"fra-4"``, ...) or spectrum object.
    track_length_m : float
        Length of the realisation [m] (also its period and line spacing 2 pi / length).
    seed : int or None
        Random seed (phases; amplitudes too if ``random_amplitudes``).
    wavelength_min_m, wavelength_max_m : float, optional
        Band [m]; default :func:`default_wavelength_band`.
    random_amplitudes : bool
        Gaussian line amplitudes (a Gaussian process) instead of deterministic ones.
    points_per_wavelength : float
        Samples per shortest wavelength and per fastest model period. At the default 40 the
        RMS force is within 6e-3 of the closed form: -2.4e-3 to +5.1e-3 over 200 random cases
        (``scripts/bench_random_accuracy.py``; the largest positive, near zeta = 1), the
        simple estimate (2 pi/40)^2/12 = 2e-3 does not bound it.

    Returns
    -------
    RandomTrackResult
    """
    spec = get_spectrum(spectrum) if isinstance(spectrum, str) else spectrum
    V = float(positive(speed_m_s, "speed_m_s"))
    length = float(positive(track_length_m, "track_length_m"))
    lo_def, hi_def = default_wavelength_band(spec, length)
    lam_min = float(positive(lo_def if wavelength_min_m is None else wavelength_min_m, "wavelength_min_m"))
    lam_max = float(positive(hi_def if wavelength_max_m is None else wavelength_max_m, "wavelength_max_m"))
    if not lam_max > lam_min:
        raise ValueError(f"wavelength_max_m must be > wavelength_min_m, got {lam_max:g} <= {lam_min:g}")
    if lam_max > length:
        raise ValueError(f"wavelength_max_m ({lam_max:g} m) must not exceed the track length ({length:g} m)")
    Om_min, Om_max = 2.0 * np.pi / lam_max, 2.0 * np.pi / lam_min
    profile = RandomProfile(spec.psd_rad, length, Om_min, Om_max, seed, random_amplitudes=random_amplitudes)
    history, settle = _run_periodic(model, profile, V, float(positive(points_per_wavelength, "ppw")))
    steady = history.t >= 0.0
    lines = np.sum(np.abs(profile.coef) ** 2 / 2.0 * model.h_dq_abs2(V * profile.omega, V))
    band = (V * Om_min, V * Om_max)
    return RandomTrackResult(
        model=model,
        spectrum=spec,
        speed=V,
        track_length=length,
        wavelength_band=(lam_min, lam_max),
        omega_band=band,
        profile=profile,
        history=history,
        settle_time=settle,
        rms_force=float(np.sqrt(np.mean(history.dq[steady] ** 2))),
        rms_force_frequency_domain=math.sqrt(band_force_mean_square(model, V, spec, *band)),
        rms_force_lines=float(np.sqrt(lines)),
        rms_irregularity=float(np.std(history.eta[steady])),
        rms_irregularity_spectrum=math.sqrt(spec.variance(Om_min, Om_max)),
    )
