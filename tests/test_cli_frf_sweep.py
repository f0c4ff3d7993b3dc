"""frf over many speeds by columns, and CSV from words (issue 16): the per-case path's cases."""

from __future__ import annotations

import contextlib
import io
import json
import re

import pytest

import wrdyn.cli.frf as frf
import wrdyn.cli.writer as writer
from wrdyn.cli import main

_TOKEN = re.compile(r'("(?:[^"\\]|\\.)*")|[ \t]+')


def _compact(text: str) -> list[str]:
    """The lines without the whitespace between JSON tokens (strings kept)."""
    return [_TOKEN.sub(lambda m: m.group(1) or "", line) for line in text.splitlines()]


def _run(argv: list[str]) -> str:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(argv) == 0
    return out.getvalue()


def _strict(line: str):
    def refuse(token):
        raise AssertionError(f"non-strict JSON token {token}")

    return json.loads(line, parse_constant=refuse)


SWEEPS = [
    ["--points", "7", "--speed-kmh", "1:300:70"],
    ["--points", "7", "--speed-kmh", "1:300:70", "--spectrum", "fra-4"],  # null track PSD at 0 Hz
    ["--points", "5", "--speed-kmh", "1:300:66", "--zeta", "0.1,3"],  # 3: no resonance peak (null)
    ["--points", "9", "--speed-kmh", "40:300:65", "--model", "primary_suspension"],  # more outputs
]


@pytest.mark.parametrize("fmt", ["json", "jsonl", "csv"])
@pytest.mark.parametrize("sweep", SWEEPS, ids=lambda s: " ".join(s))
def test_frf_columns_equal_the_per_case_path(monkeypatch, sweep, fmt):
    argv = ["frf", *sweep, "--format", fmt]
    columns = _run(argv)
    monkeypatch.setattr(frf, "COLUMNS_MIN_SPEEDS", 10**9)  # every speed a case, as before
    cases = _run(argv)
    if fmt == "csv":
        assert columns == cases
        return
    assert _compact(columns) == _compact(cases)  # the same tokens: values, keys, order, nulls
    lines = columns.splitlines()
    parsed = [_strict(line) for line in lines] if fmt == "jsonl" else _strict(columns)["cases"]
    assert len(parsed) == int(sweep[3].split(":")[-1]) * (2 if "0.1,3" in sweep else 1)


def test_frf_columns_at_many_frequencies_take_the_kernel_of_one_speed(monkeypatch):
    """From 1024 frequencies force_psd of one speed takes the blocked kernel (~1e-15 from the
    expression): the columns do too, so the values stay those of the per-case path."""
    argv = ["frf", "--points", "1100", "--speed-kmh", "1:300:3", "--format", "jsonl"]
    monkeypatch.setattr(frf, "COLUMNS_MIN_SPEEDS", 2)
    columns = _run(argv)
    monkeypatch.setattr(frf, "COLUMNS_MIN_SPEEDS", 10**9)
    assert _compact(columns) == _compact(_run(argv))


def test_frf_columns_keep_the_reasons_of_nulls():
    cases = _strict(_run(["frf", *SWEEPS[1], "--json"]))["cases"]
    assert all(c["wavelength_m"][0] is None and c["track_psd_m2_s_per_rad"][0] is None for c in cases)
    assert set(cases[0]["unbounded"]) == {"wavelength_m", "track_psd_m2_s_per_rad"}
    assert len({c["speed_kmh"] for c in cases}) == 70 and cases[0]["frequency_Hz"][-1] == 100.0


@pytest.mark.parametrize(
    "argv",
    [
        ["rms", "--speed-kmh", "1:300:3000", "--zeta", "0.1,0.2", "--f-max-hz", "inf"],
        ["psd", "--speed-kmh", "1:300:100"],  # a bool column (peak_at_band_edge)
        ["spectrum", "--speed-kmh", "100", "--wavenumber-rad-m", "0.1:3:300"],
    ],
    ids=lambda a: a[0],
)
def test_csv_from_words_equals_csv_row_by_row(monkeypatch, argv):
    words = _run([*argv, "--format", "csv"])
    monkeypatch.setattr(writer.CaseWriter, "_csv_words", lambda *args: False)
    assert words == _run([*argv, "--format", "csv"])
