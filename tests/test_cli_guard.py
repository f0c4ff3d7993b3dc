"""Issue 16: every flag's range checked at the edge, no exception escapes, numbers stay numbers,
a work budget. Each example of the issue is here, with what it gives now."""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import pytest

from wrdyn.cli import EXIT_STATUSES, main
from wrdyn.cli.domains import FLAG_DOMAINS
from wrdyn.validation import PARAMETER_RANGES, Domain, WorkTooLarge, check_samples, parameter_domain

ROOT = Path(__file__).resolve().parents[1]
PROFILE = str(ROOT / "examples" / "measured_profile.csv")


def _strict(text: str):
    def refuse(token):
        raise ValueError(token)

    return json.loads(text, parse_constant=refuse)


def _refused(capsys, argv: list[str], flag: str) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("wrdyn: error: ") and flag in err, err
    assert "Traceback" not in err
    return err


@pytest.mark.parametrize(
    ("argv", "flag"),
    [
        # work that exploded: refused before anything is allocated, naming the flag
        ("joint --transient --rails 2 --speed-kmh 80 --zeta 1e6 --json", "--zeta"),
        ("joint --transient --rails 2 --speed-kmh 80 --c-t 1e10 --json", "--c-t 1e10"),
        ("isolated --speed-kmh 1e-6 --json", "--speed-kmh"),
        ("isolated --speed-kmh 0.001 --json", "--speed-kmh 0.001"),
        ("joint --transient --rails 2 --speed-kmh 0.001 --json", "--speed-kmh 0.001"),
        ("random --track-length-m 300 --speed-kmh 0.0001,200 --json", "--speed-kmh"),
        ("random --track-length-m 300 --speed-kmh 0.01,200 --json", "--speed-kmh 0.01"),
        ("rms --speed-kmh 1:2:10000000000 --json", "--speed-kmh"),
        ("psd --f-hz 0:100:2000000 --json", "--f-hz"),  # one case's arrays, held at once
        # Python exceptions that reached the user
        ("spectrum --omega-c 1e308 --json", "--omega-c"),
        ("frf --points inf --json", "--points"),
        ("random --track-length-m 300 --omega-c 1e-308", "--omega-c"),
        ("joint --transient --rails 2 --m-w 1e-300 --k-t 1e-300", "--m-w"),
        # NaN as a result
        ("rms --speed-kmh 1e308 --json", "--speed-kmh"),
        # library words: now the flag's
        ("psd --f-hz inf --json", "--f-hz"),
        ("frf --f-max-hz 1e308 --json", "--f-max-hz"),
        # other traps
        ("random --seed inf", "--seed"),
        (f"assess {PROFILE} --top inf", "--top"),
        (f"assess {PROFILE} --scheduler tls://127.0.0.1:1", "--scheduler"),
        ("random --wavelength-min-m 299 --wavelength-max-m 300", "--wavelength-min-m"),
        # wrong values that were accepted without a word
        ("frf --A abc --json", "--A"),
        ("frf --omega-c -1 --json", "--omega-c"),
        ("isolated --depth-m -1", "--depth-m"),
        ("info --param k_H=1e9", "--param k_H"),
        # a spectrum that refuses wavenumbers outside its band (Sato): the flag that asked for them
        ("spectrum --spectrum sato-lower --wavenumber-rad-m 0.001", "--wavenumber-rad-m"),
        ("rms --spectrum sato-lower --ignore-band", "--ignore-band"),
        ("frf --spectrum sato-upper --speed-kmh 100", "--spectrum"),
        ("psd --spectrum sato-upper --f-hz 0.1", "--f-hz"),
        ("random --spectrum sato-lower --wavelength-max-m 2", "--wavelength-max-m"),
        # found by scripts/fuzz_cli.py: memory exhausted (MemoryError of 4.8 GiB, or the OOM killer)
        ("random --wavelength-min-m 0.001", "--wavelength-min-m"),
    ],
)
def test_issue_examples_refused_naming_the_flag(capsys, argv: str, flag: str) -> None:
    _refused(capsys, argv.split(), flag)


@pytest.mark.parametrize(
    ("argv", "flag"),
    [
        (["frf", "--zeta", "", "--json"], "--zeta"),
        (["spectrum", "--wavenumber-rad-m", "", "--json"], "--wavenumber-rad-m"),
        # a value that is given is checked whether or not this call uses it
        (["frf", "--A", "1e-6"], "--A"),
        (["spectrum", "--list", "--A", "abc"], "--A"),
        (["joint", "--rails", "0"], "--rails"),
        (["psd", "--f-max-hz", "-1"], "--f-max-hz"),
        (["rms", "--spectrum", "fra-4", "--omega-c", "1"], "--omega-c"),
        (["rms", "--out-of-range-flag", "1"], "--out-of-range-flag"),
    ],
)
def test_a_given_value_is_never_ignored(capsys, argv: list[str], flag: str) -> None:
    _refused(capsys, argv, flag)


def test_random_lines_stay_inside_a_refusing_band(capsys) -> None:
    # the line k 2 pi / L at the band's end was an ulp outside Sato's band: "Omega: ... got 6.28319"
    assert main(["random", "--spectrum", "sato-lower", "--track-length-m", "300", "--json"]) == 0
    (case,) = _strict(capsys.readouterr().out)["cases"]
    assert case["rms_force_ratio"] == pytest.approx(1.0, abs=0.01)


def test_assess_rejects_a_task_above_the_budget(capsys) -> None:
    # one task of 6.4e8 samples (a 4.8 GiB array): the file is rejected naming --chunk-m (exit 1)
    assert main(["assess", PROFILE, "--speed-kmh", "0.001", "--quiet"]) == 1
    assert "--chunk-m" in capsys.readouterr().err


def test_found_by_the_fuzz_run(capsys) -> None:
    # FRA's density is unbounded at Omega = 0: null at 0 Hz with the reason (was a RuntimeWarning)
    assert main(["frf", "--spectrum", "fra-4", "--speed-kmh", "1", "--points", "3", "--json"]) == 0
    (case,) = _strict(capsys.readouterr().out)["cases"]
    assert case["track_psd_m2_s_per_rad"][0] is None and case["track_psd_m2_s_per_rad"][1] > 0
    assert "0 Hz" in case["unbounded"]["track_psd_m2_s_per_rad"]
    # a heavily damped system has no resonance peak: null with the reason, not NaN (exit 3)
    assert main(["frf", "--zeta", "10", "--points", "3", "--json"]) == 0
    (case,) = _strict(capsys.readouterr().out)["cases"]
    assert case["resonance_peak_frequency_Hz"] is None
    assert "no resonance peak" in case["unbounded"]["resonance_peak_frequency_Hz"]
    # the peak search stepped an ulp outside Sato's band: "omega (as Omega = omega/V): ..."
    assert main(["psd", "--spectrum", "sato-lower", "--k-t", "1", "--m-t", "1", "--json"]) == 0
    (case,) = _strict(capsys.readouterr().out)["cases"]
    assert case["peak_at_band_edge"] and case["peak_psd_N2_s_per_rad"] > 0


def test_the_refusal_names_value_range_and_why(capsys) -> None:
    err = _refused(capsys, ["rms", "--speed-kmh", "1e308"], "--speed-kmh")
    assert "[0.001, 1000] km/h" in err and "575 km/h" in err and "1e+308" in err
    err = _refused(capsys, ["rms", "--m-w", "1e-300"], "--m-w")
    assert "[0.001, 1e+07] kg" in err and "1e-300" in err


def test_negative_numbers_are_values(capsys) -> None:
    assert main(["isolated", "--depth-m", "-9e-3", "--speed-kmh", "100", "--json"]) == 0
    (case,) = _strict(capsys.readouterr().out)["cases"]
    assert case["depth_m"] == -0.009 and case["max_force_N"] > 0  # a bump: unloading first
    _refused(capsys, ["rms", "--zeta", "-1e-3"], "--zeta")  # read as a value, refused by its range


@pytest.mark.parametrize("command", ["rms", "psd"])
def test_undamped_sigma_and_peak_are_null_with_the_reason(capsys, command: str) -> None:
    assert main([command, "--zeta", "0", "--json"]) == 0
    (case,) = _strict(capsys.readouterr().out)["cases"]
    key = "rms_force_N" if command == "rms" else "peak_psd_N2_s_per_rad"
    assert case[key] is None and "undamped" in case["unbounded"][key]


@pytest.mark.parametrize("model", ["track_mass", "wheel_rail_contact"])
def test_undamped_sigma_is_null_on_every_route_not_a_quadrature_number(capsys, model: str) -> None:
    # wheel_rail_contact's sigma comes from quadrature: at zeta = 0 it returned 2406 N (issue 16)
    assert main(["rms", "--model", model, "--zeta", "0", "--json"]) == 0
    (case,) = _strict(capsys.readouterr().out)["cases"]
    assert case["rms_force_N"] is None and "undamped" in case["unbounded"]["rms_force_N"]


def test_undamped_frf_keeps_its_curve(capsys) -> None:
    assert main(["frf", "--zeta", "0", "--points", "4", "--json"]) == 0
    (case,) = _strict(capsys.readouterr().out)["cases"]
    assert case["resonance_peak_abs_H_dq_N_per_m"] is None
    assert all(math.isfinite(v) for v in case["abs_H_dq_N_per_m"])


def test_a_damped_band_without_the_resonance_is_a_number(capsys) -> None:
    assert main(["rms", "--zeta", "0", "--f-max-hz", "10", "--json"]) == 0
    (case,) = _strict(capsys.readouterr().out)["cases"]
    assert case["rms_force_N"] > 0 and "unbounded" not in case


def test_internal_error_is_one_line_with_its_own_status(capsys, monkeypatch) -> None:
    from wrdyn.cli import frequency

    def boom(*args, **kwargs):
        raise ZeroDivisionError("float division by zero")

    monkeypatch.setattr(frequency.fr, "force_mean_square", boom)
    assert main(["rms"]) == 3 and EXIT_STATUSES[3].startswith("internal error")
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "wrdyn: internal error: ZeroDivisionError" in err and "--debug" in err
    assert main(["rms", "--debug"]) == 3
    assert "Traceback" in capsys.readouterr().err


def test_a_runtime_warning_is_an_internal_error_not_a_number(capsys, monkeypatch) -> None:
    from wrdyn.cli import frequency

    def overflow(*args, **kwargs):
        warnings.warn("overflow encountered in multiply", RuntimeWarning, stacklevel=1)
        return [1.0]

    monkeypatch.setattr(frequency.fr, "force_mean_square", overflow)
    assert main(["rms", "--json"]) == 3
    captured = capsys.readouterr()
    assert captured.out == "" and "overflow" in captured.err and captured.err.count("\n") == 1


def test_a_nan_result_is_an_internal_error(capsys, monkeypatch) -> None:
    from wrdyn.cli import frequency

    monkeypatch.setattr(frequency.fr, "force_mean_square", lambda *a, **k: [math.nan])
    assert main(["rms", "--json"]) == 3
    assert "NonFiniteResult" in capsys.readouterr().err


def test_the_sample_budget_is_checked_before_allocating(monkeypatch) -> None:
    assert check_samples(1.0, 1e-3) == 1000
    with pytest.raises(WorkTooLarge, match="budget") as info:
        check_samples(1e9, 1e-3)
    assert info.value.samples == pytest.approx(1e12)
    monkeypatch.setenv("WRDYN_MAX_SAMPLES", "100")
    with pytest.raises(WorkTooLarge):
        check_samples(1.0, 1e-3)


def test_parameter_ranges_come_from_the_spec_unit() -> None:
    mass, free_mass = parameter_domain("kg", True), parameter_domain("kg", False)
    assert not mass.contains(0.0) and free_mass.contains(0.0) and not free_mass.contains(1e-300)
    damping = parameter_domain("N*s/m", False)
    assert damping.contains(0.0) and damping.contains(1e-3) and not damping.contains(1e-300)
    assert parameter_domain("kg m^2", True).contains(1.0)  # a unit of a user's model: the generic range
    assert not Domain(0.0, 1.0).contains(math.nan)
    from wrdyn.models import get_spec, model_names

    units = {p.unit for name in model_names() for p in get_spec(name).parameters}
    assert units <= set(PARAMETER_RANGES)  # every built-in model's parameter has a physical range


def test_every_range_is_documented() -> None:
    text = (ROOT / "docs" / "cli.md").read_text()
    for flag, domain in FLAG_DOMAINS.items():
        assert f"`{flag}`" in text and domain.text() in text, flag
    for unit in PARAMETER_RANGES:
        assert f"`{unit}`" in text, unit
