"""The one recording reader (issue 14): real-looking recordings through `wrdyn profile`,
`wrdyn assess` and the Python API -- header units, delimiters, decimal commas, km chainage,
falling chainage, two channels, NaN gaps, coarse sampling, speed columns, plausibility."""

from __future__ import annotations

import json

import numpy as np
import pytest

from wrdyn.assess import PAPER_VEHICLE, assess_section, read_sections, run_plan, synthetic_section
from wrdyn.cli import main
from wrdyn.excitations import RecordingError, RecordingFormat, read_profile_csv, read_recording
from wrdyn.excitations.columns import split_unit

EXAMPLE = "examples/measured_profile.csv"
SEC = synthetic_section(5, 150.0)  # 601 samples on a 0.25 m grid, irregularity [m]
X = SEC.x0_m + SEC.step_m * np.arange(SEC.n_points)
MM = SEC.values * 1e3


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return str(p)


def _plain(tmp_path, name="plain.csv", x=X, mm=MM):
    rows = "".join(f"{a!r},{b!r}\n" for a, b in zip(x.tolist(), mm.tolist(), strict=True))
    return _write(tmp_path, name, "# a recording\nposition_m,irregularity_mm\n" + rows)


def _profile_json(*args) -> list[dict]:
    import contextlib
    import io

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["profile", *args, "--json"]) == 0
    return json.loads(out.getvalue())["cases"]


def test_split_unit():
    assert split_unit("irregularity_mm") == ("irregularity", "mm")
    assert split_unit("Chainage [km]") == ("chainage", "km")
    assert split_unit("speed_km_per_h") == ("speed", "kmh")
    assert split_unit("speed_m_per_s") == ("speed", "m_per_s")
    assert split_unit("left_rail") == ("left_rail", None)


def test_the_1000x_trap_is_gone():
    # The header says mm: without --unit the file is read in mm, exactly as with --unit mm.
    plain = _profile_json(EXAMPLE, "--speed-kmh", "120")
    given = _profile_json(EXAMPLE, "--speed-kmh", "120", "--unit", "mm")
    assert plain[0]["max_force_N"] == given[0]["max_force_N"]
    assert 1e4 < plain[0]["max_force_N"] < 3e4  # kN, not MN
    assert plain[0]["irregularity_unit"] == "mm"


def test_a_header_that_disagrees_with_unit_is_an_error(capsys):
    assert main(["profile", EXAMPLE, "--unit", "m"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "line 3" in err and "'irregularity_mm' is in mm" in err
    assert main(["assess", EXAMPLE, "--unit", "m", "--speed-kmh", "100", "--quiet"]) == 1
    assert "'irregularity_mm' is in mm" in capsys.readouterr().err


def test_semicolons_decimal_commas_and_km_read_like_the_plain_file(tmp_path):
    ref = read_sections(_plain(tmp_path))
    rows = "".join(
        f"{a / 1000!r};{b!r}\n".replace(".", ",") for a, b in zip(X.tolist(), MM.tolist(), strict=True)
    )
    p = _write(tmp_path, "de.csv", "Chainage [km];Irregularity_mm\n" + rows)
    rec = read_recording(p)
    assert (rec.delimiter, rec.decimal, rec.units["chainage"]) == (";", ",", "km")
    (sec,) = read_sections(p)
    assert np.array_equal(sec.values, ref[0].values)  # the same floats
    assert sec.x0_m == ref[0].x0_m and sec.step_m == pytest.approx(ref[0].step_m, rel=1e-12)
    tab = _write(tmp_path, "tab.csv", rows.replace(";", "\t"))
    (sec_tab,) = read_sections(tab, "mm", fmt=RecordingFormat(decimal=",", chainage_unit="km"))
    assert np.array_equal(sec_tab.values, ref[0].values)


def test_falling_chainage_is_the_other_running_direction(tmp_path):
    # The same samples in running order, chainage falling from 150 m: the same forces, positions
    # reported as chainage.
    fwd = _plain(tmp_path)
    back = _plain(tmp_path, "back.csv", x=(X[-1] - X))
    (a,), (b,) = read_sections(fwd), read_sections(back)
    assert not a.reversed and b.reversed and np.array_equal(a.values, b.values)
    plan = [run_plan(PAPER_VEHICLE, 100 / 3.6, a.step_m)]
    (sa,), (sb,) = assess_section(a, plan, 10**9), assess_section(b, plan, 10**9)
    assert sa.max_force_N == sb.max_force_N and sa.rms_force_N == sb.rms_force_N
    assert b.chainage(sb.position_of_max_m) == pytest.approx(X[-1] - sa.position_of_max_m, abs=1e-9)
    pa, pb = _profile_json(fwd, "--speed-kmh", "100"), _profile_json(back, "--speed-kmh", "100")
    assert pb[0]["reversed"] is True and pb[0]["start_m"] == X[-1]
    assert pb[0]["max_force_N"] == pytest.approx(pa[0]["max_force_N"], rel=1e-12)
    assert pb[0]["position_of_max_m"] == pytest.approx(X[-1] - pa[0]["position_of_max_m"], abs=1e-9)


def test_two_channels_left_and_right(tmp_path):
    right = -0.5 * MM
    rows = "".join(
        f"{a!r},{b!r},{c!r}\n" for a, b, c in zip(X.tolist(), MM.tolist(), right.tolist(), strict=True)
    )
    p = _write(
        tmp_path, "lr.csv", "chainage_m,ll_left_mm,ll_right_mm,cant_mm\n".replace(",cant_mm", "") + rows
    )
    secs = read_sections(p)
    assert [s.channel for s in secs] == ["left", "right"]
    assert np.array_equal(secs[0].values, read_sections(_plain(tmp_path))[0].values)
    assert np.allclose(secs[1].values, -0.5 * secs[0].values, rtol=1e-15, atol=0)
    cases = _profile_json(p, "--speed-kmh", "100")
    assert [c["channel"] for c in cases] == ["left", "right"]
    # one channel chosen by name or by position
    (only,) = read_sections(p, fmt=RecordingFormat(channels=("3",)))
    assert only.channel == "right"


def test_nan_gaps_split_the_section_and_are_reported(tmp_path, capsys):
    mm = MM.copy()
    mm[200:220] = np.nan
    text = "position_m,irregularity_mm\n" + "".join(
        f"{a!r},{'' if np.isnan(b) else repr(b)}\n" for a, b in zip(X.tolist(), mm.tolist(), strict=True)
    )
    text = text.replace(f"{X[210]!r},\n", f"{X[210]!r},NaN\n")
    p = _write(tmp_path, "gap.csv", text)
    warnings = []
    a, b = read_sections(p, on_warning=warnings.append)
    assert (a.piece, b.piece) == (0, 1) and a.n_points == 200 and b.n_points == SEC.n_points - 220
    assert np.array_equal(b.values, SEC.values[220:] * 1e3 * 1e-3)
    assert a.gaps == ((X[199], X[220]),)
    assert len(warnings) == 1 and "gap" in warnings[0] and "49.75" in warnings[0] and "55" in warnings[0]
    out = tmp_path / "t.csv"
    assert main(["assess", p, "--speed-kmh", "100", "--out", str(out)]) == 0
    assert "warning:" in capsys.readouterr().err
    body = [ln for ln in out.read_text().splitlines() if not ln.startswith("#")]
    assert len(body) == 3 and ",model,channel,piece,direction,flags," in body[0]  # then the simulation's


def test_coarse_sampling_and_uneven_spacing(tmp_path):
    # 1 m recording spacing: read and resampled onto its own 1 m grid; a 0.5 m grid on request.
    p = _plain(tmp_path, "coarse.csv", x=X[::4], mm=MM[::4])
    (sec,) = read_sections(p)
    assert sec.step_m == 1.0 and sec.n_points == 151
    (fine,) = read_sections(p, step=0.5)
    assert fine.n_points == 301 and fine.values[1] == pytest.approx(0.5 * (sec.values[0] + sec.values[1]))


def test_speed_column(tmp_path, capsys):
    text = "section;position_m;irregularity_mm;speed_m_per_s\n"
    text += "".join(f"A;{a!r};{b!r};25\n" for a, b in zip(X.tolist(), MM.tolist(), strict=True))
    text += "".join(
        f"B;{a!r};{b!r};{20 + i / 100!r}\n"
        for i, (a, b) in enumerate(zip(X.tolist(), MM.tolist(), strict=True))
    )
    p = _write(tmp_path, "speed.csv", text)
    a, b = read_sections(p)
    assert a.speed_kmh == pytest.approx(90.0) and np.all(a.speed_m_s == 25.0)
    assert b.speed_kmh is None and b.speed_m_s[0] == 20.0 and b.speed_m_s[-1] == pytest.approx(26.0)
    # a varying speed is followed along the section (tests/test_varying_speed.py); the table says its range
    out = tmp_path / "rows.csv"
    assert main(["assess", p, "--quiet", "--out", str(out)]) == 0
    rows = [r.split(",") for r in out.read_text().splitlines() if not r.startswith("#")]
    col = {name: i for i, name in enumerate(rows[0])}
    assert [float(rows[2][col[k]]) for k in ("speed_min_kmh", "speed_max_kmh")] == pytest.approx([72.0, 93.6])


@pytest.mark.parametrize(
    ("text", "line", "fragment"),
    [
        ("a;b\n0,0;1,0\n0,25;x\n", 3, "expected 2 numbers, got 'x'"),
        ("# c\nposition_m;irregularity_mm;speed_kmh\n0;0;80\n1;0;-5\n", 4, "number > 0, got -5.0"),
        ("position_m,irregularity_mm\n0,0\n\n1,0\n0.5,0\n", 5, "0.5 m does not increase (previous 1.0 m)"),
        ("position_m,irregularity_mm\n2,0\n1,0\n1.5,0\n", 4, "does not decrease"),
        ("x,y,w\n0,0,0\n", 1, "no irregularity column"),
        ("x,y,z\n0,0\n", 2, "expected 3 fields, got 2 fields"),
        ("position_km,irregularity_mm\n0,0\n,1\n", 3, "position: expected a finite number"),
        # whitespace-delimited: the line of the file, not of the collapsed bytes pyarrow reads
        ("  x [m]   z [mm]\n  0.0   1.0\n\n  0.5   1.x  # c\n", 4, "expected 2 numbers, got '1.x'"),
        ("  x [m]   z [mm]\n  0.0   1.0\n  0.5\n", 3, "expected 2 numbers, got 1 fields"),
    ],
)
def test_bad_rows_are_named_by_line(tmp_path, text, line, fragment):
    p = _write(tmp_path, "bad.csv", text)
    with pytest.raises(RecordingError) as exc:
        read_recording(p)
    assert str(exc.value).startswith(f"{p} line {line}: ") and fragment in str(exc.value)


def _aligned(rows, widths=(24, 24, 24), sep="  ") -> str:
    """Rows as a recording car exports them: right-aligned columns, runs of spaces between."""
    return "".join(sep.join(f"{f:>{w}}" for f, w in zip(r, widths, strict=True)) + "\n" for r in rows)


def test_whitespace_delimited_export_reads_like_the_csv(tmp_path):
    # Columns aligned by runs of spaces, leading spaces, units in brackets, chainage in km, a NaN
    # gap, a comment after the data, CRLF line ends: the delimiter is guessed (no , or ;).
    left, right = MM.copy(), -0.5 * MM
    left[100:110] = np.nan
    cols = zip(X.tolist(), left.tolist(), right.tolist(), strict=True)
    nums = [(repr(a / 1000), repr(b), repr(c)) for a, b, c in cols]
    text = "# recording car export\n" + _aligned([("Chainage [km]", "Left [mm]", "Right [mm]"), *nums])
    text = text.replace("\n", " # end\r\n", 1 + 7).replace(" # end\r\n", "\r\n", 2)
    ws = _write(tmp_path, "car.txt", text)
    csv = "chainage_km,left_mm,right_mm\n" + "".join(f"{a},{b},{c}\n" for a, b, c in nums)
    ref = read_sections(_write(tmp_path, "car.csv", csv))
    rec = read_recording(ws)
    assert (rec.delimiter, rec.decimal, rec.units) == ("whitespace", ".", rec.units | {"chainage": "km"})
    assert list(rec.columns.values()) == ["Chainage [km]", "Left [mm]", "Right [mm]"]
    warnings = []
    got = read_sections(ws, on_warning=warnings.append)
    pieces = [(s.channel, s.piece, s.n_points) for s in got]
    assert pieces == [("left", 0, 100), ("left", 1, 491), ("right", 0, 601)]
    for a, b in zip(got, ref, strict=True):  # the same floats as the comma-separated file
        assert np.array_equal(a.values, b.values) and (a.x0_m, a.step_m, a.gaps) == (b.x0_m, b.step_m, b.gaps)
    assert len(warnings) == 1 and "channel left: gap (no data)" in warnings[0]
    empty = _write(tmp_path, "empty.txt", "# no data yet\n  Chainage [km]   Left [mm]\n\n")
    with pytest.raises(RecordingError, match=r"empty.txt: need at least 2 data lines, found 0$"):
        read_recording(empty)


def test_whitespace_with_decimal_commas(tmp_path):
    # Under a header with blanks and no comma, commas in the data are decimal commas; without a
    # header the commas would be taken for delimiters: then --delimiter whitespace says it.
    pairs = zip(X.tolist(), MM.tolist(), strict=True)
    nums = [(repr(a / 1000).replace(".", ","), repr(b).replace(".", ",")) for a, b in pairs]
    body = _aligned(nums, (24, 24))
    ref = read_sections(_write(tmp_path, "ref.csv", "x_km;z_mm\n" + "".join(f"{a};{b}\n" for a, b in nums)))
    p = _write(tmp_path, "dc.txt", "   Chainage [km]   Level [mm]\n" + body)
    rec = read_recording(p)
    assert (rec.delimiter, rec.decimal) == ("whitespace", ",")
    assert np.array_equal(read_sections(p)[0].values, ref[0].values)
    bare = _write(tmp_path, "bare.txt", body)
    with pytest.raises(RecordingError):
        read_recording(bare, RecordingFormat(unit="mm", chainage_unit="km"))
    fmt = RecordingFormat(delimiter="whitespace", unit="mm", chainage_unit="km")
    assert np.array_equal(read_sections(bare, fmt=fmt)[0].values, ref[0].values)


def test_whitespace_delimiter_given(tmp_path, capsys):
    # A tab in the first line reads as tab-delimited (an empty field between two tabs is a gap)
    # unless --delimiter whitespace is given: then runs of tabs and spaces are one delimiter.
    nums = [(repr(a), repr(b)) for a, b in zip(X.tolist(), MM.tolist(), strict=True)]
    p = _write(tmp_path, "mixed.txt", "position_m\tirregularity_mm\n" + _aligned(nums, (10, 24), "\t \t"))
    ref = read_sections(_plain(tmp_path))
    with pytest.raises(RecordingError, match="line 2: expected 2 numbers, got 3 fields"):
        read_recording(p)
    (sec,) = read_sections(p, fmt=RecordingFormat(delimiter="whitespace"))
    assert np.array_equal(sec.values, ref[0].values)
    cases = _profile_json(p, "--delimiter", "whitespace", "--speed-kmh", "100")
    assert cases[0]["max_force_N"] == _profile_json(_plain(tmp_path), "--speed-kmh", "100")[0]["max_force_N"]
    capsys.readouterr()
    assert main(["profile", p, "--delimiter", "spaces"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--delimiter: expected one of , ; tab | whitespace" in err


def test_columns_by_position_in_a_headerless_file(tmp_path):
    rows = "".join(f"7,{a!r},{b!r}\n" for a, b in zip(X.tolist(), MM.tolist(), strict=True))
    p = _write(tmp_path, "h.csv", rows)
    fmt = RecordingFormat(position=2, channels=(3,), unit="mm")
    (sec,) = read_sections(p, fmt=fmt)
    assert np.array_equal(sec.values, read_sections(_plain(tmp_path))[0].values)
    with pytest.raises(RecordingError, match="beyond the 3 columns"):
        read_recording(p, RecordingFormat(position=4))
    with pytest.raises(RecordingError, match="no position column 'chainage'"):
        read_recording(p, RecordingFormat(position="chainage"))


def test_plausibility_warns_and_flags_without_clipping(tmp_path, capsys):
    mm = MM.copy()
    mm[300] = 62.0  # beyond +-50 mm, and a step of ~62 mm
    p = _plain(tmp_path, "spike.csv", mm=mm)
    (sec,) = read_sections(p)
    assert sec.values[300] == 0.062  # not clipped
    assert sec.flags == ("irregularity_beyond_50mm", "step_beyond_limit")
    out = tmp_path / "t.csv"
    assert main(["assess", p, "--speed-kmh", "100", "--out", str(out), "--static-load-kN", "5"]) == 0
    err = capsys.readouterr().err
    assert (
        f"{p}: section spike channel irregularity: irregularity 62 mm beyond +-50 mm at chainage 75 m" in err
    )
    assert "step 6" in err and "static wheel load 5 kN at chainage" in err
    (row,) = [ln for ln in out.read_text().splitlines() if ln.startswith("spike")]
    assert ",rising,irregularity_beyond_50mm;step_beyond_limit;force_beyond_static_load," in row
    cases = _profile_json(p, "--speed-kmh", "100", "--static-load-kN", "5")
    assert cases[0]["flags"] == "irregularity_beyond_50mm;step_beyond_limit;force_beyond_static_load"


def test_read_profile_csv_is_the_same_reader(tmp_path):
    p = _plain(tmp_path)
    prof = read_profile_csv(p)
    assert np.array_equal(prof.values, read_sections(p)[0].values)
    two = _write(tmp_path, "two.csv", "x,left_mm,right_mm\n0,0,0\n1,1,1\n")
    with pytest.raises(RecordingError, match="2 pieces .* use read_recording"):
        read_profile_csv(two)


def test_a_spreadsheet_export_with_bom_and_crlf(tmp_path):
    p = tmp_path / "excel.csv"
    p.write_bytes(
        b"\xef\xbb\xbfsection;Chainage [km];Level_Left_mm\r\nA;0,000;1,0\r\nA;0,001;2,0\r\nA;0,002;x\r\n"
    )
    with pytest.raises(RecordingError, match="excel.csv line 4: 'Level_Left_mm': expected a number, got 'x'"):
        read_recording(p)
    p.write_bytes(p.read_bytes().replace(b";x", b";1,5"))
    (piece,) = read_recording(p).pieces
    assert (piece.section, piece.channel) == ("A", "left")
    assert piece.position_m.tolist() == [0.0, 1.0, 2.0] and piece.values_m.tolist() == [1e-3, 2e-3, 1.5e-3]


def test_one_column_cannot_have_two_roles(tmp_path, capsys):
    """--section-column naming the position column is one line, exit 2 (found by the fuzz run)."""
    path = tmp_path / "p.csv"
    path.write_text("position_m,irregularity_mm\n0,0\n1,1\n2,0\n3,1\n")
    fmt = RecordingFormat(section="1")
    with pytest.raises(RecordingError, match="cannot be both the position and the section column"):
        read_recording(path, fmt)
    assert main(["profile", str(path), "--section-column", "1", "--speed-kmh", "100"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "column 1 (position_m)" in err[0]


def test_collapse_whitespace_is_one_space_between_fields():
    from wrdyn.excitations.csvtable import collapse_whitespace

    def by_line(buf: bytes) -> bytes:  # the definition, line by line in Python
        out = []
        for line in buf.split(b"\n"):
            cr = line.endswith(b"\r")
            out.append(b" ".join(line.rstrip(b"\r").replace(b"\t", b" ").split()) + (b"\r" if cr else b""))
        return b"\n".join(out)

    rng = np.random.default_rng(7)
    for _ in range(200):
        buf = bytes(rng.choice(list(b"  \t\t\n\r1.-a"), size=int(rng.integers(0, 40))).tolist())
        buf = buf.replace(b"\r", b"\r\n")  # a carriage return only before a line feed
        assert collapse_whitespace(buf) == by_line(buf), buf


def test_a_file_of_several_pyarrow_blocks_reads_as_one(tmp_path, monkeypatch):
    # Beyond MAX_BLOCK_BYTES pyarrow parses the file in blocks: each has its own dictionary of
    # section ids, unified before the chunks are joined; the pieces are those of one block.
    import os

    from wrdyn.excitations import csvtable

    rows = [f"{s},{i * 0.25:.2f},{i % 11 * 0.1:.3f}\n" for s in "ABC" for i in range(25000)]
    p = _write(tmp_path, "blocks.csv", "section,position_m,irregularity_mm\n" + "".join(rows))
    assert 1 << 20 < os.path.getsize(p) < 2 << 20
    one = read_recording(p)
    monkeypatch.setattr(csvtable, "MAX_BLOCK_BYTES", 1)  # 1 MiB blocks: this file is 2 of them
    two = read_recording(p)
    assert [q.section for q in two.pieces] == ["A", "B", "C"]
    for a, b in zip(one.pieces, two.pieces, strict=True):
        assert a.section == b.section and np.array_equal(a.values_m, b.values_m)
        assert np.array_equal(a.position_m, b.position_m)


def test_marked_whitespace_has_the_fields_of_the_collapsed_bytes():
    # mark_whitespace (the fast form pyarrow reads) against collapse_whitespace (the definition):
    # per line the same fields once pyarrow's trim of the spaces is applied
    from wrdyn.excitations.whitespace import MARK, collapse_whitespace, mark_whitespace

    def fields(buf: bytes, sep: bytes) -> list[list[bytes]]:
        lines = [ln.rstrip(b"\r") for ln in buf.split(b"\n")]
        return [[f.strip(b" ") for f in ln.split(sep)] if ln.strip(b" ") else [] for ln in lines]

    rng = np.random.default_rng(11)
    for _ in range(2000):
        buf = bytes(rng.choice(list(b"   \t\t\n\r1.-a"), size=int(rng.integers(1, 60))).tolist())
        buf = buf.replace(b"\r", b"\r\n")
        marked = mark_whitespace(buf)
        assert marked is not None and marked.size == len(buf), buf
        assert fields(marked.tobytes(), MARK.encode()) == fields(collapse_whitespace(buf), b" "), buf
    assert mark_whitespace(b'1 "2"\n') is None and mark_whitespace(b"1 2" + MARK.encode()) is None


def test_both_whitespace_routes_read_the_same_bits(tmp_path, monkeypatch):
    # a messy export (tabs, trailing blanks, lines of blanks, comments, CRLF, NaN, decimal commas)
    # read through mark_whitespace and through collapse_whitespace: the same pieces bit for bit,
    # and the same line-numbered message for a bad line
    from wrdyn.excitations import csvtable

    rng = np.random.default_rng(5)
    rows = [f" \t{0.25 * i:.2f}  \t {rng.normal():.4f}   {rng.normal():.5e}\t \r\n" for i in range(300)]
    rows[40] = " 10.00   NaN  nan\r\n"
    rows[120] = "   \t \r\n# a remark\r\n"
    text = "  x_m   left_mm  right_mm  # units\r\n" + "".join(rows)
    good = _write(tmp_path, "messy.txt", text)
    comma = _write(tmp_path, "comma.txt", text.replace(".", ","))
    bad = _write(tmp_path, "bad.txt", text.replace("\t50.00 ", "\t50.00 x "))  # row 200: line 203
    fmt = RecordingFormat(delimiter="whitespace")

    def read_all():
        recs = [read_recording(good, fmt), read_recording(comma, RecordingFormat(delimiter="whitespace"))]
        with pytest.raises(RecordingError) as err:
            read_recording(bad, fmt)
        return recs, str(err.value)

    fast, fast_err = read_all()
    monkeypatch.setattr(csvtable, "mark_whitespace", lambda buf: None)  # the collapsed route only
    slow, slow_err = read_all()
    assert fast_err == slow_err and "bad.txt line 203: expected 3 numbers, got 4 fields" in fast_err
    for a, b in zip(fast, slow, strict=True):
        assert len(a.pieces) == len(b.pieces) == 4
        for p, q in zip(a.pieces, b.pieces, strict=True):
            assert p.position_m.tobytes() == q.position_m.tobytes()
            assert p.values_m.tobytes() == q.values_m.tobytes() and p.gaps == q.gaps
