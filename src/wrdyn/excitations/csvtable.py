"""The CSV layer of the recording reader: bytes in, float columns out, bad rows named by line.

Parsing is pyarrow's CSV reader (C++, one pass, no Python loop over the rows). pyarrow has no
comments, so ``#`` comments (whole lines or after the data) are cut from the bytes first, keeping
every line break so that line numbers stay those of the file. A row pyarrow refuses, and every
later check that finds a bad row, is reported as ``"<file> line <n>: <problem>"``: the line
numbers are found by a scan of the lines that runs only when there is an error to report.

Whitespace-delimited files (columns separated by runs of spaces or tabs, as track recording
exports write them) are read by pyarrow too, as :mod:`.whitespace` delimits them: the first blank
after each field marked (:func:`mark_whitespace`, numpy passes, no compaction), or where that
could read differently (a quote, a text column, a row pyarrow refuses) each run collapsed to one
space (:func:`collapse_whitespace`); the same numbers and the same messages either way.

pyarrow runs on one thread (``use_threads=False``): ``wrdyn assess`` runs one task per core, and
arrow's own thread pool is not one of the pools that the one-thread-per-task rule pins
(threadpoolctl covers BLAS/OpenMP only), so a threaded read would oversubscribe the cores; on the
2-core machine it also cost more CPU time than it saved wall time (docs/assess.md, "Parse speed").
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field

from .whitespace import MARK, collapse_whitespace, mark_whitespace

__all__ = [
    "NULLS",
    "WHITESPACE",
    "CsvTable",
    "RecordingError",
    "collapse_whitespace",
    "detect_format",
    "mark_whitespace",
    "open_table",
    "read_columns",
    "split_fields",
]


class RecordingError(ValueError):
    """A recording cannot be read: one line, ``"<file> line <n>: <problem>"`` or ``"<file>: ..."``."""


def _pyarrow():
    try:
        import pyarrow as pa
        import pyarrow.csv as pc
    except ImportError:
        raise RecordingError("reading recordings needs pyarrow (pip install pyarrow)") from None
    return pa, pc


_COMMENT = re.compile(rb"#[^\n]*")


def strip_comments(buf: bytes) -> bytes:
    """``buf`` with every ``#`` comment cut to the end of its line (line breaks kept)."""
    return _COMMENT.sub(b"", buf) if b"#" in buf else buf


#: The delimiter value that means: runs of spaces and tabs (``--delimiter whitespace``).
WHITESPACE = "whitespace"


def split_fields(text: str, delimiter: str) -> list[str]:
    """The stripped fields of one line (no quoting: recordings are numbers and plain names)."""
    parts = text.split() if delimiter == WHITESPACE else text.split(delimiter)
    return [f.strip().strip('"') for f in parts]


def header_fields(text: str, delimiter: str) -> list[str]:
    """The names of a header line; with whitespace delimiters a bracketed unit joins its name
    (``Chainage [km]   Level [mm]`` -> ``Chainage [km]``, ``Level [mm]``)."""
    fields = split_fields(text, delimiter)
    if delimiter != WHITESPACE:
        return fields
    out: list[str] = []
    for f in fields:
        if out and f[:1] in "[(" and f:
            out[-1] = f"{out[-1]} {f}"
        else:
            out.append(f)
    return out


#: Fields read as NaN (a gap) in a number column, as pyarrow's ``null_values``.
NULLS = ("", "NaN", "nan", "NA", "N/A", "null", "-nan", "-NaN")


def _to_float(text: str, decimal: str) -> float | None:
    if text in NULLS:
        return math.nan
    try:
        return float(text.replace(decimal, ".") if decimal != "." else text)
    except ValueError:
        return None


def detect_format(lines: Sequence[str], delimiter: str | None, decimal: str | None) -> tuple[str, str]:
    """``(delimiter, decimal mark)``: the given ones, else guessed from the first lines.

    The delimiter is ``;`` or a tab where the first line has one; else whitespace (runs of spaces
    and tabs, :data:`WHITESPACE`) where the first line has spaces between fields and no comma, and
    either no line holds a ``,`` or ``;`` or the first line is a header; else ``,``. The decimal
    mark is ``,`` where the delimiter is not a comma and a data line holds a comma, else ``.``.
    """
    first = lines[0] if lines else ""
    if delimiter is None:
        delimiter = ";" if ";" in first else "\t" if "\t" in first else _comma_or_whitespace(lines)
    if decimal is None:
        decimal = "," if delimiter != "," and any("," in ln for ln in lines[1:] or lines) else "."
    return delimiter, decimal


def _comma_or_whitespace(lines: Sequence[str]) -> str:
    """``WHITESPACE`` or ``,`` for lines whose first has no ``;`` or tab.

    Whitespace where the first line has a blank between fields and no comma, and either no line
    holds a ``,`` or ``;`` or the first line is a header (then a comma in the data is a decimal
    comma: ``Chainage [km]   Level [mm]`` over ``12,50025   1,3``); else ``,``.
    """
    first = lines[0].strip() if lines else ""
    if "," in first or not any(c in first for c in " \t"):
        return ","
    marks = any(c in ln for ln in lines for c in ",;")
    header = any(_to_float(f, ".") is None for f in first.split())
    return WHITESPACE if header or not marks else ","


def _head(buf: bytes, name: str, count: int) -> list[tuple[int, int, str]]:
    """``(line number, byte offset after the line, text)`` of the first ``count`` lines with data."""
    out, pos, lineno = [], 0, 0
    while pos < len(buf) and len(out) < count:
        nl = buf.find(b"\n", pos)
        end = len(buf) if nl < 0 else nl + 1
        lineno += 1
        raw = buf[pos:end].split(b"#", 1)[0]
        try:
            text = raw.decode("utf-8").strip()
        except UnicodeDecodeError:
            raise RecordingError(f"{name} line {lineno}: not UTF-8 text") from None
        if text:
            out.append((lineno, end, text))
        pos = end
    return out


@dataclass(frozen=True, eq=False)
class CsvTable:
    """The parsed columns of one file and where its rows came from.

    Attributes
    ----------
    name : str
        File name (for messages).
    header : tuple of str or None
        Column names as written (stripped), or None for a file without a header line.
    header_line : int
        Line number of the header (0 without one).
    skip_lines : int
        Lines before the body (the header and any comment lines before it).
    n_fields : int
        Fields per line.
    delimiter, decimal : str
        Field delimiter and decimal mark used.
    columns : dict of int to ndarray
        The columns read, by 0-based index: float64 (NaN where a field is empty or NaN), or a
        pyarrow dictionary array (int32 codes, string ids) for text columns.
    n_rows : int
        Data rows.
    """

    name: str
    header: tuple[str, ...] | None
    header_line: int
    skip_lines: int
    n_fields: int
    delimiter: str
    decimal: str
    columns: dict = field(repr=False)
    n_rows: int = 0
    body: bytes | memoryview = field(default=b"", repr=False)

    def body_lines(self) -> list[bytes]:
        """The lines pyarrow read (no header, no comments), for the scans of error messages."""
        return bytes(self.body).split(b"\n")

    def column_name(self, i: int) -> str:
        """The header name of column ``i`` (0-based), or ``column <i+1>`` without a header."""
        return repr(self.header[i]) if self.header else f"column {i + 1}"

    def line_of(self, row: int) -> int:
        """File line number of data row ``row`` (0-based); a scan, for error messages only."""
        seen = -1
        for lineno, raw in enumerate(self.body_lines(), start=self.skip_lines + 1):
            if raw.strip():
                seen += 1
                if seen == row:
                    return lineno
        return 0

    def error(self, row: int, problem: str) -> RecordingError:
        """``RecordingError("<file> line <n>: <problem>")`` for data row ``row``."""
        return RecordingError(f"{self.name} line {self.line_of(row)}: {problem}")


def _diagnose(table: CsvTable, numeric: Sequence[int]) -> RecordingError | None:
    """The first bad data line of the body as a RecordingError (None if the scan finds none)."""
    n = len(table.header) if table.header else table.n_fields
    every = len(numeric) == n  # a table of numbers only: the messages of the two-column format
    for lineno, raw in enumerate(table.body_lines(), start=table.skip_lines + 1):
        if not raw.strip():
            continue
        try:
            line = raw.decode("utf-8")
        except UnicodeDecodeError:
            return RecordingError(f"{table.name} line {lineno}: not UTF-8 text")
        fields = split_fields(line.strip(), table.delimiter)
        if len(fields) != n:
            what = "numbers" if every else "fields"
            return RecordingError(
                f"{table.name} line {lineno}: expected {n} {what}, got {len(fields)} fields"
            )
        for i in numeric:
            if _to_float(fields[i], table.decimal) is None:
                where = f"expected {n} numbers" if every else f"{table.column_name(i)}: expected a number"
                return RecordingError(f"{table.name} line {lineno}: {where}, got {fields[i]!r}")
    return None


def _read_bytes(path: str) -> bytes:
    """The file's bytes, without a UTF-8 byte-order mark (spreadsheet exports start with one)."""
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
    except OSError as exc:
        raise RecordingError(f"{path}: cannot read ({exc.strerror})") from None
    return raw[3:] if raw.startswith(b"\xef\xbb\xbf") else raw


def open_table(path: str, delimiter: str | None = None, decimal: str | None = None) -> CsvTable:
    """The layout of one CSV recording (header, delimiter, decimal mark), its columns not yet read.

    The first non-comment line is a header unless one of its fields is a number.
    """
    raw = _read_bytes(path)
    head = _head(raw, path, 3)
    if not head:
        raise RecordingError(f"{path}: no data lines")
    delimiter, decimal = detect_format([t for _, _, t in head], delimiter, decimal)
    first_line, after_first, first = head[0]
    fields = split_fields(first, delimiter)
    has_header = all(_to_float(f, decimal) is None or not f for f in fields)
    if has_header:
        fields = header_fields(first, delimiter)
    header = tuple(fields) if has_header else None
    start = after_first if has_header else _line_start(raw, after_first)
    skip = first_line if has_header else first_line - 1
    return CsvTable(
        path,
        header,
        first_line if has_header else 0,
        skip,
        len(fields),
        delimiter,
        decimal,
        {},
        0,
        _body(raw, start),
    )


def _body(raw: bytes, start: int) -> bytes | memoryview:
    """The bytes pyarrow reads: from ``start`` (after the header), no comments, one delimiter.

    Without comments it is a view of ``raw`` (no copy of the file). Whitespace-delimited bytes
    are kept as written here (the messages split their lines); :func:`read_columns` gives pyarrow
    its delimited form.
    """
    comments = raw.find(b"#", start) >= 0
    return strip_comments(raw[start:]) if comments else memoryview(raw)[start:]


def _line_start(buf: bytes, after: int) -> int:
    """Byte offset of the start of the line that ends at ``after``."""
    return buf.rfind(b"\n", 0, max(after - 1, 0)) + 1


#: Largest pyarrow block [bytes]: a file up to this size is parsed as one block, so each column is
#: one chunk and reaches numpy without a copy; beyond it the chunks are joined once.
MAX_BLOCK_BYTES = 1 << 28


def _arrow_read(data, delimiter: str, names: list[str], types: dict, include: list[str], decimal: str):
    """``(pyarrow table or None, the line numbers of rows it refused)`` of ``data``."""
    pa, pc = _pyarrow()
    bad: list[int] = []

    def invalid(row) -> str:
        if row.text.strip():
            bad.append(row.number)
        return "skip"

    block = max(1 << 20, min(len(data) + 1, MAX_BLOCK_BYTES))
    try:
        parsed = pc.read_csv(
            pa.py_buffer(data),
            read_options=pc.ReadOptions(column_names=names, use_threads=False, block_size=block),
            parse_options=pc.ParseOptions(delimiter=delimiter, invalid_row_handler=invalid),
            convert_options=pc.ConvertOptions(
                column_types=types,
                include_columns=include,
                decimal_point=decimal,
                null_values=list(NULLS),
                strings_can_be_null=False,
            ),
        )
    except (pa.ArrowInvalid, UnicodeDecodeError):
        parsed = None
    return parsed, bad


def read_columns(table: CsvTable, numeric: Sequence[int], text_columns: Sequence[int] = ()) -> CsvTable:
    """``table`` with the columns ``numeric`` (float64) and ``text_columns`` (dictionary) parsed.

    pyarrow reads the bytes after the header in one pass, each column straight into its type (no
    type inference): float64 for numbers, where an empty field or ``NaN`` reads as NaN, and
    dictionary-encoded strings for text (a section id: one code per row, the ids once). A
    whitespace-delimited body is read as :func:`mark_whitespace` gives it, else (and wherever
    pyarrow refuses that) as :func:`collapse_whitespace` gives it. A line pyarrow refuses is named
    by :func:`_diagnose`.
    """
    pa, _ = _pyarrow()
    names = [f"c{i}" for i in range(table.n_fields)]
    text_type = pa.dictionary(pa.int32(), pa.string())
    types = {names[i]: pa.float64() for i in numeric} | {names[i]: text_type for i in text_columns}
    read = dict(names=names, types=types, decimal=table.decimal)
    read["include"] = [names[i] for i in sorted({*numeric, *text_columns})]
    parsed, bad, body = None, [], table.body
    if table.delimiter == WHITESPACE:
        # pyarrow does not trim text fields: a section id is read from the collapsed bytes
        marked = None if text_columns or table.n_fields < 2 else mark_whitespace(body)
        if marked is not None:
            parsed, bad = _arrow_read(marked, MARK, **read)
        if parsed is None or bad:
            parsed, bad = _arrow_read(collapse_whitespace(bytes(body)), " ", **read)
    else:
        parsed, bad = _arrow_read(body, table.delimiter, **read)
    if parsed is None or bad:
        exc = _diagnose(table, numeric)
        if exc is None and not any(ln.strip() for ln in table.body_lines()):
            exc = RecordingError(f"{table.name}: need at least 2 data lines, found 0")
        raise exc if exc is not None else RecordingError(f"{table.name}: not a CSV table pyarrow can read")
    if text_columns and parsed.column(names[text_columns[0]]).num_chunks > 1:
        parsed = parsed.unify_dictionaries()  # one dictionary for all blocks before joining them
    cols = {i: parsed.column(names[i]).to_numpy(zero_copy_only=False) for i in numeric}
    cols |= {i: parsed.column(names[i]).combine_chunks() for i in text_columns}
    return dataclasses.replace(table, columns=cols, n_rows=parsed.num_rows)
