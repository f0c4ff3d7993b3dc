"""``wrdyn profile`` follows a speed column as ``wrdyn assess`` does (issue 14 §1)."""

import json

import numpy as np
import pytest

from wrdyn.cli import main
from wrdyn.excitations import MeasuredProfile
from wrdyn.models import make_model
from wrdyn.scenarios.measured import measured_response

STEP = 0.25
N = 801  # 200 m


def _values(n: int) -> np.ndarray:
    x = STEP * np.arange(n)
    rng = np.random.default_rng(5)
    return 1e-3 * (np.sin(2 * np.pi * x / 7.0) + 0.5 * np.sin(2 * np.pi * x / 1.9)) + 2e-4 * rng.normal(
        size=n
    )


def _speed_file(tmp_path, speed_column, name="speed.csv") -> str:
    x = STEP * np.arange(N)
    mm = 1e3 * _values(N)
    lines = ["position_m,irregularity_mm,speed_kmh"]
    lines += [
        f"{a!r},{b!r},{c!r}"
        for a, b, c in zip(x.tolist(), mm.tolist(), speed_column(x).tolist(), strict=True)
    ]
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n")
    return str(path)


def _cases(capsys, *argv) -> tuple[list[dict], str]:
    assert main(list(argv)) == 0
    cap = capsys.readouterr()
    return json.loads(cap.out)["cases"], cap.err


def test_a_constant_speed_column_is_the_given_speed_bit_for_bit(tmp_path, capsys):
    path = _speed_file(tmp_path, lambda x: np.full(x.size, 90.0))
    column, _ = _cases(capsys, "profile", path, "--json")
    given, err = _cases(capsys, "profile", path, "--json", "--speed-kmh", "90")
    assert column == given  # every key and value, ==
    assert "overridden" not in err
    (case,) = column
    assert case["speed_kmh"] == case["speed_min_kmh"] == case["speed_max_kmh"] == 90.0
    assert case["varying_speed"] == "none (one speed)"


def test_a_two_speed_section_agrees_with_assess(tmp_path, capsys):
    path = _speed_file(tmp_path, lambda x: np.where(x < 100.0, 120.0, 60.0))
    (prof,), _ = _cases(capsys, "profile", path, "--json", "--tail-s", "0")
    (row,), _ = _cases(capsys, "assess", path, "--json", "--quiet")
    assert (prof["speed_min_kmh"], prof["speed_max_kmh"]) == (pytest.approx(60.0), pytest.approx(120.0))
    assert prof["speed_kmh"] == pytest.approx(200.0 / (100 / 120 + 100 / 60))  # length / running time
    assert prof["varying_speed"].startswith(
        "each grid step at the speed of its first grid point, rounded to 0.1"
    )
    same = ("speed_kmh", "speed_min_kmh", "speed_max_kmh", "max_force_N", "min_force_N")
    for key in (*same, "position_of_max_m", "position_of_min_m"):
        assert prof[key] == row[key], key  # the same runs, the same peak search
    assert prof["rms_force_N"] == pytest.approx(row["rms_force_N"], rel=1e-12)  # mean vs dot: rounding


def test_the_speed_flag_overrides_a_varying_column_in_one_line(tmp_path, capsys):
    path = _speed_file(tmp_path, lambda x: np.where(x < 100.0, 120.0, 60.0))
    cases, err = _cases(capsys, "profile", path, "--json", "--speed-kmh", "80,100")
    assert [c["speed_kmh"] for c in cases] == [80.0, 100.0]
    assert all(c["speed_min_kmh"] == c["speed_max_kmh"] == c["speed_kmh"] for c in cases)
    assert all(c["varying_speed"] == "overridden by --speed-kmh" for c in cases)
    lines = [ln for ln in err.splitlines() if "overridden" in ln]
    assert lines == [
        f"wrdyn profile: warning: {path}: section speed: its speed column (60 to 120 km/h) is overridden "
        "by --speed-kmh"
    ]


def test_refusals_are_one_line(tmp_path, capsys):
    path = _speed_file(tmp_path, lambda x: 80.0 + 0.1 * x)
    # several wheels follow it (tests/test_varying_wheels.py) unless a wheel is off the grid
    argv = ["profile", path, "--model", "vertical_vehicle", "--lead-in", "level", "--l-b", "1.2345"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "whole number of computation steps" in err and "give --speed-kmh" in err and "Traceback" not in err
    assert main(["profile", path, "--speed-resolution-kmh", "0"]) == 2
    assert "--speed-resolution-kmh" in capsys.readouterr().err


def test_the_python_api_takes_the_speed_of_each_grid_point():
    v = _values(N)
    x = STEP * np.arange(N)
    prof = MeasuredProfile(x, v, raw_x=x, raw_values=v, source="test")
    model = make_model("wheel_track")
    ramp = (80.0 + 0.1 * STEP * np.arange(N)) / 3.6  # 80 -> 100 km/h
    m = measured_response(model, prof, ramp, tail_s=0.0)
    assert m.varying_speed
    assert m.speed_range_m_s == (pytest.approx(80 / 3.6), pytest.approx(100 / 3.6))  # 99.975 rounded
    h = m.response.history
    assert np.all(np.diff(h.t) > 0) and np.allclose(np.diff(h.distance), np.diff(h.distance)[0])
    # the time of the maximum is the history's time at its position (times from the profile's start)
    r = m.response
    assert r.time_of_max == pytest.approx(np.interp(r.position_of_max, h.distance, h.t), abs=1e-9)
    assert r.time_of_min == pytest.approx(np.interp(r.position_of_min, h.distance, h.t), abs=1e-9)
    assert m.response.max_force >= h.dq.max()
    one = measured_response(model, prof, np.full(N, 90 / 3.6), tail_s=0.0)  # an array of one speed
    ref = measured_response(model, prof, 90 / 3.6, tail_s=0.0)
    assert (one.response.max_force, one.speed_range_m_s) == (ref.response.max_force, ref.speed_range_m_s)


def test_a_level_lead_in_runs_at_the_first_speed(tmp_path, capsys):
    path = _speed_file(tmp_path, lambda x: np.where(x < 100.0, 120.0, 60.0))
    (case,), _ = _cases(capsys, "profile", path, "--json", "--lead-in", "level", "--tail-s", "0")
    (section,), _ = _cases(capsys, "profile", path, "--json", "--tail-s", "0")
    assert case["assessed_from_m"] == 0.0 and case["lead_in_m"] == section["lead_in_m"] > 0.0
    assert (case["speed_min_kmh"], case["speed_max_kmh"]) == (
        section["speed_min_kmh"],
        section["speed_max_kmh"],
    )
    assert case["speed_kmh"] == section["speed_kmh"]  # the mean of the profile's own grid steps
    # the counted stretch starts the lead-in earlier: its extremes bound the section's (where they
    # overlap, the two runs differ by the start-up mismatch left after the lead-in, TRANSIENT_TOL)
    assert case["max_force_N"] >= section["max_force_N"] - 1e-9 * abs(section["max_force_N"])
    assert case["min_force_N"] <= section["min_force_N"] + 1e-9 * abs(section["min_force_N"])
