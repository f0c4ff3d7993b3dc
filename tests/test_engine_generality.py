"""The engine is general: a model that is only a description runs through every public analysis.

``derive.models.two_mass_chain()`` (base -- k_1,c_1 -- m_1 -- k_2,c_2 -- m_2 -- k_3,c_3 -- ground;
outputs z1, z2 and the "wheel-rail force" f1 = m_1 z1'') is not in ``generated/`` and no file of
``src/wrdyn`` names it. It is derived here into a temporary folder, loaded with
:func:`wrdyn.load_model` at seeded random parameter values, and every analysis of the public API
is checked against the independent numpy assembly of ``tests/reference_lumped.py`` (M, C, K by
the direct stiffness method; frequency responses by a linear solve; histories by solve_ivp):
never against wrdyn itself.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate

import derive.models
import wrdyn
from derive.description import LumpedModel
from tests import reference_lumped as ref
from tests.derived_cache import two_mass_chain_sources
from wrdyn.frequency import force_psd, psd_peak, rms_force
from wrdyn.models import registry
from wrdyn.scenarios import isolated_response, joint_steady_state, measured_response, random_track_response
from wrdyn.spectra import get_spectrum

ROOT = Path(__file__).resolve().parents[1]
NAME = "two_mass_chain"
SEED = 3
# Log-uniform ranges of physically sensible values, by the unit of the parameter.
RANGES = {"kg": (200.0, 2000.0), "N/m": (1.0e6, 1.0e8), "N*s/m": (1.0e3, 5.0e4)}
OMEGA = np.geomspace(0.1, 5000.0, 400)
SPECTRA = ("high", "fra-4", "cn-hsr-ballastless")  # German and FRA: rational; TB/T 3352: not
RTOL_FREQUENCY = 1e-9
RTOL_SIGMA = 1e-8
QUAD_EPSREL = 1e-12


@dataclass(frozen=True)
class Chain:
    description: LumpedModel
    model: wrdyn.Model
    asm: ref.Assembly
    values: dict[str, float]
    path: Path


def random_values(description: LumpedModel, seed: int) -> dict[str, float]:
    rng = np.random.default_rng(seed)
    values = {}
    for p in description.parameters:
        lo, hi = RANGES[p.unit]
        values[p.name] = float(np.exp(rng.uniform(np.log(lo), np.log(hi))))
    return values


@pytest.fixture(scope="module")
def chain(tmp_path_factory) -> Iterator[Chain]:
    """two_mass_chain derived into a temporary folder and loaded; the registry is emptied after."""
    description = derive.models.two_mass_chain()
    folder = tmp_path_factory.mktemp("derived")
    for file_name, source in two_mass_chain_sources():
        (folder / file_name).write_text(source)
    path = folder / f"{NAME}.py"
    values = random_values(description, SEED)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(registry, "_LOADED", {})
        try:
            model = wrdyn.load_model(path, **values)
            yield Chain(description, model, ref.assemble(description, values), values, path)
        finally:
            sys.modules.pop(f"wrdyn._generated.{NAME}", None)


# -- the reference's answers, from reference_lumped only ------------------------------------------------
def h_ref(c: Chain, omega, output: str = "f1") -> np.ndarray:
    return ref.frequency_response(c.asm, output, omega)


def psd_ref(c: Chain, omega, V: float, spectrum) -> np.ndarray:
    """|H_ref(omega)|^2 times the spectrum's temporal PSD S(omega/V)/V."""
    return np.abs(h_ref(c, omega)) ** 2 * spectrum.temporal_psd(omega, V)


def rms_ref(c: Chain, V: float, spectrum, lo: float, hi: float) -> float:
    """sqrt((1/pi) int_lo^hi G_ref d omega) by scipy quad, split at the resonances and kinks."""
    marks = (*(2 * np.pi * ref.natural_frequencies_hz(c.asm)), *spectrum.kink_frequencies(V))
    cuts = sorted({lo, hi, *(float(w) for w in marks if lo < w < hi)})
    total = 0.0
    for a, b in zip(cuts[:-1], cuts[1:], strict=True):
        value, _ = scipy.integrate.quad(
            lambda w: float(psd_ref(c, w, V, spectrum)), a, b, epsabs=0.0, epsrel=QUAD_EPSREL, limit=500
        )
        total += value
    return math.sqrt(total / math.pi)


def foh_error(points_per_wavelength: float) -> float:
    """The FOH solver's stated relative step error, (2 pi / points per wavelength)^2 / 12.

    Its step is at most 1/ppw of the fastest model period and of the shortest profile
    wavelength; linear interpolation of the input between samples lowers a component of angular
    frequency omega by (omega dt)^2/12 to leading order (profile_response's docstring): by about
    this at most.
    """
    return (2 * np.pi / points_per_wavelength) ** 2 / 12


def max_rel(actual, desired) -> float:
    return float(np.max(np.abs(np.asarray(actual) - desired)) / np.max(np.abs(desired)))


# -- no code path ------------------------------------------------------------------------------------
def test_the_model_is_data_not_a_code_path(chain):
    named = [
        p for p in (ROOT / "src" / "wrdyn").rglob("*") if p.is_file() and NAME.encode() in p.read_bytes()
    ]
    assert named == []
    assert not (ROOT / "generated" / f"{NAME}.py").exists()
    assert Path(chain.model.module.__file__) == chain.path.resolve()
    assert chain.model.name == NAME and chain.model.spec.wheel_rail_force == "f1"
    assert {k: float(v) for k, v in chain.model.values.items()} == chain.values


# -- 1. frequency responses and modes -------------------------------------------------------------------
@pytest.mark.parametrize("output", ["z1", "z2", "f1"])
def test_frequency_response_of_every_output(chain, output):
    np.testing.assert_allclose(chain.model.h(output, OMEGA), h_ref(chain, OMEGA, output), rtol=RTOL_FREQUENCY)
    np.testing.assert_allclose(
        chain.model.h_abs2(output, OMEGA), np.abs(h_ref(chain, OMEGA, output)) ** 2, rtol=RTOL_FREQUENCY
    )
    if output == "f1":  # the wheel-rail force output
        np.testing.assert_allclose(chain.model.h_dq(OMEGA), h_ref(chain, OMEGA), rtol=RTOL_FREQUENCY)


def test_natural_frequencies(chain):
    np.testing.assert_allclose(
        chain.model.natural_frequencies_hz(), ref.natural_frequencies_hz(chain.asm), rtol=RTOL_FREQUENCY
    )


# -- 2. force PSD ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", SPECTRA)
@pytest.mark.parametrize("V", [100 / 3.6, 250 / 3.6])
def test_force_psd(chain, name, V):
    spectrum = get_spectrum(name)
    # 400 points: the generated expression (or |H|^2 G); 3000 points: the blockwise kernel of a
    # rational spectrum's closed form.
    for omega in (OMEGA, np.geomspace(0.1, 5000.0, 3000)):
        np.testing.assert_allclose(
            force_psd(chain.model, omega, V, name), psd_ref(chain, omega, V, spectrum), rtol=RTOL_FREQUENCY
        )


# -- 3. PSD peak -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", SPECTRA)
def test_psd_peak(chain, name):
    V, spectrum = 160 / 3.6, get_spectrum(name)
    peak = psd_peak(chain.model, V, name)
    w, g = float(peak.omega_rad_s), float(peak.psd_N2_s_per_rad)
    assert g == pytest.approx(float(psd_ref(chain, w, V, spectrum)), rel=RTOL_FREQUENCY)
    assert float(peak.psd_N2_per_Hz) == pytest.approx(2 * np.pi * g, rel=1e-15)
    # The searched band: the spectrum's validity band, else decades around the resonances.
    lo, hi = (V * b for b in spectrum.band_rad_per_m) if spectrum.band_rad_per_m else (1e-3, 1e6)
    grid = np.concatenate(
        [np.geomspace(lo, hi, 20001), np.linspace(max(lo, 0.98 * w), min(hi, 1.02 * w), 20001)]
    )
    assert np.max(psd_ref(chain, grid, V, spectrum)) <= g * (1 + RTOL_FREQUENCY)


# -- 4. sigma --------------------------------------------------------------------------------------------
# (spectrum, upper limit, clip to the validity band). Without a band closed form for a
# fourth-order denominator, wrdyn integrates a finite band by adaptive quadrature at rtol 1e-10
# (QUAD_RTOL), split at the resonances and breakpoints; over 0..inf of a rational spectrum it
# takes the exact H2 norm of the noise-to-force transfer function (Lyapunov equation). The
# reference is quad at epsrel 1e-12 of |H_ref|^2 G: 1e-8 on sigma covers both.
SIGMA_CASES = [
    ("high", 2 * np.pi * 100.0, True),  # quadrature
    ("high", np.inf, True),  # Lyapunov
    ("fra-4", 2 * np.pi * 100.0, True),  # quadrature over the FRA band within 0..100 Hz
    ("fra-4", np.inf, False),  # Lyapunov
    ("cn-hsr-ballastless", 2 * np.pi * 100.0, True),  # quadrature, split at the breakpoints
]


@pytest.mark.parametrize("name, omega_max, clip", SIGMA_CASES)
def test_rms_force(chain, name, omega_max, clip):
    V, spectrum = 160 / 3.6, get_spectrum(name)
    sigma = float(rms_force(chain.model, V, name, 0.0, omega_max, clip_to_band=clip))
    lo, hi = 0.0, omega_max
    if clip and spectrum.band_rad_per_m is not None:
        lo, hi = max(lo, V * spectrum.band_rad_per_m[0]), min(hi, V * spectrum.band_rad_per_m[1])
    assert sigma == pytest.approx(rms_ref(chain, V, spectrum, lo, hi), rel=RTOL_SIGMA)


# -- 5. isolated error -------------------------------------------------------------------------------
# isolated_response samples 400 points per model period and per dip length (_POINTS_PER_WAVELENGTH
# in scenarios/isolated.py), so its stated error is (2 pi/400)^2/12 = 2.1e-5, taken relative to
# the largest force of the history. It is the leading term per frequency component, not a strict
# bound: the step is 1/400 of the fastest mode's period, and where that mode dominates f1 the
# worst error of a history comes close to it (0.79 and 0.86 of it at this seed; up to 1.01 at
# other seeds). The reference is solve_ivp (DOP853, rtol 1e-10) restarted at both ends of the
# dip, where eta'' jumps.
ISOLATED_ERROR = foh_error(400.0)


@pytest.mark.parametrize("V", [100 / 3.6, 200 / 3.6])
def test_isolated_error(chain, V):
    d, L = 0.009, 9.0
    result = isolated_response(chain.model, V, d, L)
    history = result.history
    t, f = history.t, history.outputs["f1"]
    assert np.array_equal(history.dq, f)
    T, W = L / V, 2 * np.pi * V / L

    def on(s):
        return 0.0 <= s <= T

    def eta(s):
        return d * math.sin(math.pi * s / T) ** 2 if on(s) else 0.0

    def deta(s):
        return d * W / 2 * math.sin(W * s) if on(s) else 0.0

    def dd_eta(s):
        return d * W**2 / 2 * math.cos(W * s) if on(s) else 0.0

    f_ref = ref.simulate(chain.asm, "f1", eta, deta, dd_eta, t, breaks=(0.0, T))
    # The reference's maximum: fine grids (1/100 step) around wrdyn's maximum and the reference's
    # best sample.
    dt = t[1] - t[0]
    fine = np.sort(
        np.concatenate([s + dt * np.linspace(-2, 2, 401) for s in (result.time_of_max, t[np.argmax(f_ref)])])
    )
    y_max = max(float(np.max(f_ref)), float(np.max(ref.simulate(chain.asm, "f1", eta, deta, dd_eta, fine))))
    assert max_rel(f, f_ref) <= ISOLATED_ERROR  # measured 0.79 / 0.86 of it
    assert abs(result.max_force - y_max) <= ISOLATED_ERROR * y_max  # measured 0.15 / 0.29 of it


# -- 6. joints -----------------------------------------------------------------------------------------
def test_joint_steady_state(chain):
    V, L, H0, H1 = 80 / 3.6, 15.0, 0.01, 0.0035
    js = joint_steady_state(chain.model, V, L, H0, H1)
    # eta = H0/2 - (H0/2) cos(w t) + H1 cos(2 w t): the force is Re of H_ref times each harmonic.
    w = 2 * np.pi * V / L
    c0, c1, c2 = 0.5 * H0 * h_ref(chain, 0.0), -0.5 * H0 * h_ref(chain, w), H1 * h_ref(chain, 2 * w)
    t = (L / V) * np.arange(2**18) / 2**18
    force = (c0 + c1 * np.exp(1j * w * t) + c2 * np.exp(2j * w * t)).real
    assert js.omega == pytest.approx(w, rel=1e-15)
    assert js.joint_amplitude == pytest.approx(abs(c1), rel=RTOL_FREQUENCY)
    assert js.rail_amplitude == pytest.approx(abs(c2), rel=RTOL_FREQUENCY)
    assert js.max_force == pytest.approx(np.max(force), rel=1e-6)
    assert js.min_force == pytest.approx(np.min(force), rel=1e-6)


# -- 7. random track -----------------------------------------------------------------------------------
# random_track_response samples 40 points per shortest wavelength and per fastest model period:
# it lowers each spectral line's amplitude by up to (2 pi/40)^2/12 = 2.1e-3 (its docstring). Over
# the one period after the lead-in the lines are orthogonal (Parseval), so the RMS of the error
# is within that fraction of the reference's RMS, and its largest value within that fraction of
# the sum of the lines' force amplitudes.
RANDOM_ERROR = foh_error(40.0)


def test_random_track(chain):
    V, spectrum = 100 / 3.6, get_spectrum("high")
    result = random_track_response(chain.model, V, "high", track_length_m=100.0, seed=11)
    # The lead-in is 10 time constants of the reference's slowest mode (the track is long enough).
    decay = -np.max(np.linalg.eigvals(ref.state_matrix(chain.asm)).real)
    assert result.settle_time * decay >= 10.0 * (1 - 1e-12)
    profile, history = result.profile, result.history
    steady = history.t >= 0.0
    t, f = history.t[steady], history.dq[steady]
    # eta(V t) = Re sum_k c_k exp(i Omega_k V t): the steady force is Re sum_k c_k H_ref(V Omega_k) ...
    amplitude = profile.coef * h_ref(chain, V * profile.omega)
    f_ref = np.concatenate(
        [
            (np.exp(1j * np.outer(t[i : i + 2048], V * profile.omega)) @ amplitude).real
            for i in range(0, t.size, 2048)
        ]
    )
    err = f - f_ref
    rms_lines = math.sqrt(np.sum(np.abs(amplitude) ** 2) / 2)
    assert np.sqrt(np.mean(f_ref**2)) == pytest.approx(rms_lines, rel=1e-9)
    assert np.sqrt(np.mean(err**2)) <= RANDOM_ERROR * rms_lines  # measured 0.62 of it
    assert np.max(np.abs(err)) <= RANDOM_ERROR * np.sum(np.abs(amplitude))  # measured 0.14 of it
    assert result.rms_force_lines == pytest.approx(rms_lines, rel=RTOL_FREQUENCY)
    assert abs(result.rms_force / rms_lines - 1) <= RANDOM_ERROR  # measured 0.47 of it
    # The frequency-domain sigma over the band it reports (quadrature in wrdyn, rtol 1e-10).
    lo, hi = result.omega_band
    assert result.rms_force_frequency_domain == pytest.approx(
        rms_ref(chain, V, spectrum, lo, hi), rel=RTOL_SIGMA
    )


# -- 8. measured profile -------------------------------------------------------------------------------
# measured_response samples 40 points per shortest wavelength (two grid steps) and per fastest
# model period: 20 samples per grid step, every kink of the piecewise-linear profile on a sample.
# Its stated error is (2 pi/40)^2/12 = 2.1e-3, relative to the largest force of the history; for
# a piecewise-linear input with its kinks on samples the FOH state is exact (timedomain.discretise).
MEASURED_ERROR = foh_error(40.0)
MEASURED_STEP = 0.05  # m
MEASURED_LENGTH = 24.0  # m


def measured_profile(x: np.ndarray) -> np.ndarray:
    """A smooth 3 mm dip over 24 m carrying 2.4 m and 1.1 m waves; level and flat at both ends."""
    waves = 3e-3 + 4e-4 * np.sin(2 * np.pi * x / 2.4) + 2e-4 * np.sin(2 * np.pi * x / 1.1)
    return np.sin(np.pi * x / MEASURED_LENGTH) ** 2 * waves


@dataclass(frozen=True, repr=False)
class Measured:
    history: object  # wrdyn's TimeHistory
    reference: dict[str, np.ndarray]
    on_grid: np.ndarray  # mask of the samples on a grid point of the profile (its kinks)

    def __repr__(self) -> str:
        return f"Measured({self.on_grid.size} samples, {int(self.on_grid.sum())} on grid points)"


@pytest.fixture(scope="module")
def measured(chain, tmp_path_factory) -> Measured:
    """wrdyn's response to the CSV profile, and the reference's to the same piecewise-linear profile.

    The linearly interpolated profile is sum_j v_j phi_j(x), phi_j the hat function of grid point
    j, so by linearity its response is the sum of the reference's response to one hat
    (solve_ivp restarted at the hat's three kinks), shifted by j grid steps. At a kink the
    force's direct eta' term jumps: there the reference takes the mean of its two limits.
    """
    x = MEASURED_STEP * np.arange(round(MEASURED_LENGTH / MEASURED_STEP) + 1)
    v = measured_profile(x)
    path = tmp_path_factory.mktemp("measured") / "profile.csv"
    path.write_text(
        "position_m,irregularity_m\n"
        + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(x, v, strict=True))
    )
    V = 100 / 3.6
    result = measured_response(chain.model, path, V, unit="m", reconstruction="linear", lead_in="level")
    history = result.response.history
    t = history.t
    n = t.size
    dt = (t[-1] - t[0]) / (n - 1)
    per_step = round(MEASURED_STEP / (V * dt))
    assert t[0] == 0.0 and abs(MEASURED_STEP / (V * dt) - per_step) < 1e-9  # kinks on samples
    tau = dt * per_step
    kinks = (tau, 2 * tau)

    def hat(s):
        return max(0.0, 1.0 - abs(s / tau - 1.0))

    def dhat(s):
        if s in (0.0, *kinks):
            return {0.0: 0.5, kinks[0]: 0.0, kinks[1]: -0.5}[s] / tau
        return 1.0 / tau if 0.0 < s < tau else -1.0 / tau if tau < s < 2 * tau else 0.0

    outputs = ["f1", "z1", "z2"]
    # rtol 1e-12: at 1e-10 the reference's own error (~1e-8 of f1's peak) moved with the last bit
    # of dt (a different lead-in length rounds the route's times differently)
    one = ref.simulate(
        chain.asm, outputs, hat, dhat, lambda s: 0.0, dt * np.arange(n), breaks=kinks, rtol=1e-12
    )
    y_ref = np.zeros((n, len(outputs)))
    assert v[0] == 0.0 and abs(v[-1]) < 1e-30  # level 0 before and after: the inner hats only
    for j in range(1, v.size - 1):  # the hat of grid point j starts at grid point j - 1
        start = per_step * (j - 1)
        y_ref[start:] += v[j] * one[: n - start]
    on_grid = (np.arange(n) % per_step == 0) & (np.arange(n) <= per_step * (v.size - 1))
    return Measured(history, {name: y_ref[:, i] for i, name in enumerate(outputs)}, on_grid)


@pytest.mark.parametrize("output", ["z1", "z2"])
def test_measured_profile_displacements(measured, output):
    err = max_rel(measured.history.outputs[output], measured.reference[output])
    assert err <= 1e-8  # the FOH is exact for this input; measured 1.3e-10 and 9.8e-11


def test_measured_profile_force(measured, chain):
    """The force over a measured profile is the model's force of the reconstructed profile.

    With ``reconstruction="linear"`` eta is linear between the samples and eta' the slope of each
    step (issue 14: the force used to take an interpolated nodal central-difference slope, off by
    1.0e-2 of the peak here). At a grid point the force jumps with the slope; wrdyn's sample holds
    the right limit, the reference the mean of both, so there the reference is corrected by
    ``E V (right - mean)`` with ``E`` (f1's eta' coefficient) from the reference assembly.
    """
    asm = chain.asm
    form = ref.output_form(asm, "f1")
    e_coef = float(form.a @ np.linalg.solve(asm.M, asm.b_c) + form.deta)  # f1's eta' coefficient [N s/m]
    h = measured.history
    x_grid = MEASURED_STEP * np.arange(round(MEASURED_LENGTH / MEASURED_STEP) + 1)
    v = measured_profile(x_grid)
    steps = np.diff(v) / MEASURED_STEP
    node = measured.on_grid
    j = np.rint(h.distance / MEASURED_STEP).astype(int)
    left = np.where(j > 0, steps[np.clip(j - 1, 0, steps.size - 1)], 0.0)
    right = np.where(j < steps.size, steps[np.clip(j, 0, steps.size - 1)], 0.0)  # level tail after
    f, f_ref = h.outputs["f1"], measured.reference["f1"]
    expected = f_ref + np.where(node, e_coef * h.speed * (right - 0.5 * (left + right)), 0.0)
    err = float(np.max(np.abs(f - expected)) / np.max(np.abs(f_ref)))
    assert err <= 1e-8, f"f1 off by {err:.3g} of its peak"  # exact: measured ~1e-10
