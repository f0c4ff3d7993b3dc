"""The allowed range of every flag that is not a model parameter, stated once.

A model parameter's range comes from its ``SPEC`` unit and sign
(:func:`wrdyn.validation.parameter_domain`); every other flag's is here. Each range says where the
model or the computation stops making sense, and that reason is part of the refusal:
``wrdyn: error: --speed-kmh: must be in (0, 1000] km/h (faster than any wheel-rail vehicle ...),
got 1e+308`` (exit 2). ``docs/cli.md`` lists them (``tests/test_cli_guard.py`` checks that it does).
"""

from __future__ import annotations

import math

from ..validation import Domain
from .budget import MAX_CASE_POINTS

__all__ = ["FLAG_DOMAINS", "MIN_SPECTRAL_LINES", "TEXT_FLAGS", "domain"]

_FREQ = "above 10 kHz lies beyond the contact dynamics the lumped models describe"
_WAVE = "wavelengths of 1 mm to 10 km: outside them no track irregularity spectrum is defined"
_COLUMN = "columns are numbered from 1; a header name is taken too"

#: Flag -> its allowed range. A flag of several commands has one range in every one.
FLAG_DOMAINS: dict[str, Domain] = {
    "--speed-kmh": Domain(1e-3, 1000.0, "km/h", "a wheel-rail vehicle: the speed record is 575 km/h"),
    "--zeta": Domain(
        1e-6,
        10.0,
        "",
        "0 for undamped; measured track damping is 0.05 to 0.5, 10 is ten times critical",
        zero=True,
    ),
    "--f-max-hz": Domain(0.0, 1e4, "Hz", _FREQ, low_open=True),
    "--f-max-hz (rms)": Domain(0.0, math.inf, "Hz", "inf: the whole frequency axis", low_open=True),
    "--f-min-hz": Domain(0.0, 1e4, "Hz", _FREQ),
    "--f-hz": Domain(0.0, 1e4, "Hz", _FREQ),
    "--points": Domain(
        2, MAX_CASE_POINTS, "", "at least 2 frequencies; at most the work budget", integer=True
    ),
    "--wavenumber-rad-m": Domain(2 * math.pi / 1e4, 2 * math.pi / 1e-3, "rad/m", _WAVE),
    "--wavenumber-cycle-m": Domain(1e-4, 1e3, "cycle/m", _WAVE),
    "--A": Domain(
        0.0,
        1e-3,
        "rad m",
        "the German roughness A is 4e-7 rad m on high-quality and 1e-6 rad m on low-quality track",
        low_open=True,
    ),
    "--omega-c": Domain(1e-3, 100.0, "rad/m", "the German corner wavenumber Omega_c is 0.8246 rad/m"),
    "--omega-r": Domain(1e-4, 100.0, "rad/m", "the German corner wavenumber Omega_r is 0.0206 rad/m"),
    "--rail-length-m": Domain(1.0, 1000.0, "m", "the length of one rail"),
    "--H0-m": Domain(
        0.0,
        0.1,
        "m",
        "deeper, the wheel would leave the rail: the linear contact model stops making sense",
        low_open=True,
    ),
    "--H1-m": Domain(0.0, 0.1, "m", "deeper, the wheel would leave the rail"),
    "--rails": Domain(1, 10_000, "", "150 km of 15 m rails", integer=True),
    "--depth-m": Domain(
        -0.1,
        0.1,
        "m",
        "deeper or higher, the wheel would leave the rail: the linear contact model stops making sense",
    ),
    "--length-m": Domain(0.01, 1000.0, "m", "the length of an isolated error"),
    "--tail-s": Domain(0.0, 100.0, "s", "free decay after the error"),
    "--track-length-m": Domain(1.0, 1e6, "m", "the length of one random realisation"),
    "--seed": Domain(0, 2**32 - 1, "", "a 32-bit seed", integer=True),
    "--wavelength-min-m": Domain(1e-3, 1e4, "m", _WAVE),
    "--wavelength-max-m": Domain(1e-3, 1e4, "m", _WAVE),
    "--step-m": Domain(1e-4, 10.0, "m", "a resampling step"),
    "--max-gap-m": Domain(1e-4, 1e4, "m", "a largest spacing of the measured points"),
    "--window-m": Domain(1.0, 1e6, "m", "a window of chainage for the statistics"),
    "--chunk-m": Domain(10.0, 1e6, "m", "the chunk length bounds the memory of one task"),
    "--speed-resolution-kmh": Domain(0.001, 10.0, "km/h", "the rounding of a speed column that varies"),
    "--top": Domain(1, 1_000_000, "", "sections in the summary", integer=True),
    "--max-step-mm": Domain(
        0.0,
        1000.0,
        "mm",
        "a jump between two samples; a measured irregularity is a few mm, a jump of 1 m is no irregularity",
        low_open=True,
    ),
    "--static-load-kN": Domain(
        1.0, 1000.0, "kN", "a static wheel load: 50-125 kN under 10-25 t axles, about 200 kN under 40 t"
    ),
    "--timeout-s": Domain(0.0, 86400.0, "s", "waiting for a Dask worker: at most a day", low_open=True),
    "--waveband": Domain(1e-3, 1e4, "m", f"LO and HI of LO:HI; {_WAVE}"),
    "--position-column": Domain(1, 10_000, "", _COLUMN, integer=True),
    "--section-column": Domain(1, 10_000, "", _COLUMN, integer=True),
    "--speed-column": Domain(1, 10_000, "", _COLUMN, integer=True),
    "--irregularity-column": Domain(1, 10_000, "", _COLUMN, integer=True),
    "--joint-angle-rad": Domain(
        0.0,
        0.2,
        "rad",
        "a dipped joint of at most 11 degrees: Jenkins' formula and the small-slope model stop there",
        low_open=True,
    ),
}

#: The flags whose value is not a number, and what it is instead (every other flag that takes a
#: value has a range above, or is a model parameter with the range of its SPEC unit; a test walks
#: every command's parser and fails on a flag in neither).
TEXT_FLAGS: dict[str, str] = {
    "--model": "a model's name (wrdyn models)",
    "--model-path": "folders",
    "--param": "NAME=V: the range of the parameter NAME's SPEC unit",
    "--spectrum": "a spectrum's name (wrdyn spectrum --list)",
    "--track": "high or low",
    "--plot": "a .png or .pdf file in an existing folder",
    "--plot-section": "a .png or .pdf file in an existing folder",
    "--out": "a file or folder",
    "--vehicles": "a .toml or .json file",
    "--scheduler": "in-process, local or tcp://HOST:PORT",
    "--equation": "an equation's key (h_z, h_dq, ...)",
    "--delimiter": ", ; tab | whitespace",
}

#: Fewest spectral lines a random realisation may have: with fewer, its RMS is that of a few
#: lines, not of the spectrum over the band (``--wavelength-min-m``/``--wavelength-max-m`` 299/300
#: over 300 m: one line, 17x the closed form).
MIN_SPECTRAL_LINES = 50


def domain(flag: str) -> Domain:
    """The allowed range of ``flag`` (a KeyError is a bug: every flag has one)."""
    return FLAG_DOMAINS[flag]
