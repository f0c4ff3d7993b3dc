"""The streamed case writer (issue 16, item 6): formats, strict JSON, the lazy value grids."""

from __future__ import annotations

import argparse
import contextlib
import csv
import io
import json
import math
import re

import numpy as np
import pytest

from wrdyn.cli import main
from wrdyn.cli.grid import ValueGrid
from wrdyn.cli.writer import CaseWriter, NonFiniteOutput
from wrdyn.frequency import force_mean_square
from wrdyn.models import Model


def _strict(text: str):
    """json.loads that refuses NaN/Infinity tokens."""

    def refuse(token):
        raise AssertionError(f"non-strict JSON token {token}")

    return json.loads(text, parse_constant=refuse)


def _compact(text: str) -> list[str]:
    """The lines of ``text`` without the whitespace between JSON tokens (strings kept as they are)."""
    token = re.compile(r'("(?:[^"\\]|\\.)*")|[ \t]+')
    return [token.sub(lambda m: m.group(1) or "", line) for line in text.splitlines()]


def _run(argv: list[str]) -> tuple[int, str]:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        status = main(argv)
    return status, out.getvalue()


RMS = ["rms", "--speed-kmh", "50:250:7", "--zeta", "0.1,0.3", "--f-max-hz", "inf"]


def test_json_jsonl_csv_carry_the_same_cases():
    status, text = _run([*RMS, "--json"])
    assert status == 0
    cases = _strict(text)["cases"]
    assert len(cases) == 14 and cases[0]["f_max_Hz"] is None and "f_max_Hz" in cases[0]["unbounded"]
    status, lines = _run([*RMS, "--format", "jsonl"])
    assert status == 0 and [_strict(line) for line in lines.splitlines()] == cases
    status, table = _run([*RMS, "--format", "csv"])
    rows = list(csv.DictReader(io.StringIO(table)))
    assert status == 0 and list(rows[0]) == list(cases[0])
    for row, case in zip(rows, cases, strict=True):
        assert float(row["rms_force_N"]) == case["rms_force_N"]  # repr: exact round trip
        assert float(row["speed_kmh"]) == case["speed_kmh"]
    assert _run([*RMS, "--format", "json"])[1] == text


def test_json_and_a_different_format_conflict():
    status, _ = _run([*RMS, "--json", "--format", "csv"])
    assert status == 2


@pytest.mark.parametrize("fmt", ["json", "jsonl", "csv", None])
def test_streamed_columns_equal_the_per_case_rows(fmt):
    """The columnar path gives the text the per-case path gives: csv and the table byte for byte;
    json and jsonl the same lines, each the same tokens (json.dumps's, floats as ``repr``) once the
    whitespace between tokens is removed (the columns pad their numbers with spaces)."""
    args = argparse.Namespace(json=False, format=fmt)
    n = 1500  # past the 1000 rows on which the table sizes its columns
    kmh = np.linspace(1.0, 300.0, n)
    ms = np.linspace(1e6, 2e8, n) / 3.0
    low = -kmh / 7e3  # negative, below 1 and some in exponent form
    const = {"model": "m", "zeta": 0.1, "f_max_Hz": "inf", "flag": True, "n": 3, "why": "a b, c: d"}
    order = ["model", "zeta", "speed_kmh", "f_max_Hz", "flag", "mean_square_force_N2", "n", "low", "why"]
    a, b = io.StringIO(), io.StringIO()
    with CaseWriter(args, out=a) as w:
        w.columns(const, {"speed_kmh": kmh[:400], "mean_square_force_N2": ms[:400], "low": low[:400]}, order)
        w.columns(const, {"speed_kmh": kmh[400:], "mean_square_force_N2": ms[400:], "low": low[400:]}, order)
    with CaseWriter(args, out=b) as w:
        for k, m, x in zip(kmh.tolist(), ms.tolist(), low.tolist(), strict=True):
            varying = {"speed_kmh": k, "mean_square_force_N2": m, "low": x}
            w.row({key: varying.get(key, const.get(key)) for key in order})
    if fmt in ("json", "jsonl"):
        assert _compact(a.getvalue()) == _compact(b.getvalue()) and a.getvalue() != b.getvalue()
    else:
        assert a.getvalue() == b.getvalue()
    if fmt == "json":
        cases = _strict(a.getvalue())["cases"]
        assert [c["speed_kmh"] for c in cases] == kmh.tolist() and list(cases[0]) == order


@pytest.mark.parametrize("fmt", ["json", "jsonl"])
def test_a_few_cases_are_written_as_json_dumps_writes_them(fmt):
    """Up to 256 cases a call (an interactive call) carry no padding: byte for byte the per-case
    text of json.dumps; one case more and the block is padded (same tokens)."""
    args = argparse.Namespace(json=False, format=fmt)
    for n, padded in ((256, False), (257, True)):
        kmh = np.linspace(1.0, 300.0, n)
        a, b = io.StringIO(), io.StringIO()
        with CaseWriter(args, out=a) as w:
            w.columns({"model": "m"}, {"speed_kmh": kmh}, ["model", "speed_kmh"])
        with CaseWriter(args, out=b) as w:
            w.rows({"model": "m", "speed_kmh": k} for k in kmh.tolist())
        assert (a.getvalue() != b.getvalue()) is padded
        assert _compact(a.getvalue()) == _compact(b.getvalue())


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_a_non_finite_number_is_an_internal_error_not_text(bad):
    for fmt in ("json", "jsonl", "csv", None):
        args = argparse.Namespace(json=False, format=fmt)
        with pytest.raises(NonFiniteOutput):
            CaseWriter(args, out=io.StringIO()).row({"x": 1.0, "y": bad})
        with pytest.raises(NonFiniteOutput):
            CaseWriter(args, out=io.StringIO()).row({"y": np.array([1.0, bad])})
        with pytest.raises(NonFiniteOutput):
            CaseWriter(args, out=io.StringIO()).columns({}, {"y": np.array([1.0, bad])}, ["y"])


def test_an_empty_sweep_is_valid_json():
    out = io.StringIO()
    with CaseWriter(argparse.Namespace(json=True, format=None), out=out):
        pass
    assert _strict(out.getvalue()) == {"cases": []}


def test_frf_table_with_a_speed_prints_the_infinite_wavelength():
    status, text = _run(["frf", "--points", "3", "--speed-kmh", "100"])
    assert status == 0 and "inf" in text.splitlines()[2]  # f = 0: the wavelength is infinite


def test_csv_gives_one_row_per_array_element():
    status, text = _run(["frf", "--points", "5", "--zeta", "0.1,0.2", "--format", "csv"])
    rows = list(csv.DictReader(io.StringIO(text)))
    assert status == 0 and len(rows) == 10
    assert [float(r["frequency_Hz"]) for r in rows[:5]] == [0.0, 25.0, 50.0, 75.0, 100.0]


@pytest.mark.parametrize("command", ["spectrum", "psd", "frf", "joint", "isolated"])
def test_every_table_command_takes_format(command):
    extra = {"frf": ["--points", "3"], "isolated": ["--speed-kmh", "100"], "joint": ["--speed-kmh", "80"]}
    status, text = _run([command, *extra.get(command, []), "--format", "jsonl"])
    assert status == 0 and all(_strict(line) for line in text.splitlines())


def test_spectrum_blocks_equal_the_old_per_value_loop():
    status, text = _run(["spectrum", "--wavenumber-cycle-m", "0.01:1:9", "--speed-kmh", "80", "--json"])
    cases = _strict(text)["cases"]
    from wrdyn.spectra import get_spectrum

    spec = get_spectrum("high")
    for c, n in zip(cases, np.linspace(0.01, 1, 9).tolist(), strict=True):
        w = 2 * math.pi * n
        assert c["wavenumber_rad_per_m"] == w
        assert c["psd_m2_per_rad_per_m"] == pytest.approx(float(spec.psd_rad(w)), rel=1e-15)


def test_value_grid_blocks_equal_linspace():
    rng = np.random.default_rng(1)
    for _ in range(300):
        start, stop = rng.uniform(-1e3, 1e3, 2) * 10.0 ** rng.integers(-5, 5, 2)
        count = int(rng.integers(1, 200))
        grid = ValueGrid(float(start), float(stop), count)
        got = np.concatenate(list(grid.blocks(int(rng.integers(1, 40)))))
        assert np.array_equal(got, np.linspace(start, stop, count))
    assert len(ValueGrid.parse("1:2:10000000", "--speed-kmh")) == 10**7  # not materialised
    assert ValueGrid.parse("3,1,2", "--x").ends() == [1.0, 3.0]


def test_light_cases_of_a_broadcast_model_take_the_exact_route():
    """A (3, 1) array of dampings against 5 speeds: the zeta = 1e-4 row leaves the closed form."""
    zetas = np.array([[0.1], [1e-4], [1e-6]])
    speeds = np.linspace(20.0, 80.0, 5)
    ms = force_mean_square(Model.from_zeta(zetas, "wheel_track"), speeds, "high")
    for i, z in enumerate(zetas[:, 0]):
        for j, v in enumerate(speeds):
            one = float(force_mean_square(Model.from_zeta(float(z), "wheel_track"), float(v), "high"))
            assert ms[i, j] == one
