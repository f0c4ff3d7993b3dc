"""Tables of cases written as they are computed: ``--format json|jsonl|csv`` or the text table.

One :class:`CaseWriter` per command. ``json`` (the default of ``--json``) is one object
``{"cases": [...]}`` with one case a line; ``jsonl`` one case object a line; ``csv`` a header and
one row per case, an array-valued key giving one row per element (the scalar keys repeated);
the text table aligns its columns on the first :data:`_TABLE_WIDTH_ROWS` rows. Rows may come one
by one (:meth:`CaseWriter.row`) or as columns (:meth:`CaseWriter.columns`: constant keys and
arrays of equal length, formatted without a dict per case), so a sweep of 10^7 cases streams in
fixed memory.

Output is strict JSON: a number that is not finite reaching the writer is an internal error
(:class:`NonFiniteOutput`), never the text ``NaN`` or ``Infinity``. A command that means an
infinite value (an input such as ``--f-max-hz inf``) passes it as text (:func:`infinite_as_text`).
"""

from __future__ import annotations

import csv
import json
import math
import sys
from collections.abc import Collection, Mapping, Sequence
from typing import TextIO

import numpy as np

from .columntext import (
    array_words,
    column_words,
    csv_cells,
    csv_text,
    element_rows,
    matrix,
    nullable_list,
    text_words,
)
from .parsing import CliError

__all__ = ["FORMATS", "CaseWriter", "NonFiniteOutput", "infinite_as_text", "output_format"]

FORMATS = ("json", "jsonl", "csv", "table")
_TABLE_WIDTH_ROWS = 1000  # the text table sizes its columns on these first rows
_TEXT_BLOCK = 32768  # cases formatted and written at once by CaseWriter.columns (~20 MB of text)
_BLOCK_VALUES = 1 << 17  # at most so many varying values a block (cases with arrays: fewer cases)
_ROW_CASES = 256  # a call of columns() with up to so many cases writes JSON case by case (compact)


class NonFiniteOutput(RuntimeError):
    """A NaN or infinity reached the writer: a bug of the command (it should have refused)."""


def output_format(args) -> str:
    """``--format`` if given, else ``json`` with ``--json``, else the text table."""
    chosen = getattr(args, "format", None)
    if chosen:
        if getattr(args, "json", False) and chosen != "json":
            raise CliError(f"--format: --json asks for json, --format for {chosen}; give one of them")
        return chosen
    return "json" if getattr(args, "json", False) else "table"


def infinite_as_text(value: float) -> float | str:
    """``value``, or ``"inf"``/``"-inf"`` where a command means an infinite input (e.g. a band edge)."""
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return value


def _plain(value, key: str):
    """``value`` as plain Python (lists, floats, ints, str, bool, None); non-finite: an error."""
    if isinstance(value, np.ndarray):
        if value.dtype.kind == "f" and not np.all(np.isfinite(value)):
            raise NonFiniteOutput(f"non-finite value in {key!r}")
        return value.tolist()
    if isinstance(value, (list, tuple)):
        return [_plain(v, key) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (np.integer, int)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        v = float(value)
        if not math.isfinite(v):
            raise NonFiniteOutput(f"non-finite value {v!r} for {key!r}")
        return v
    if isinstance(value, dict):
        return {k: _plain(v, f"{key}/{k}") for k, v in value.items()}
    return value


def _check_finite(key: str, values: np.ndarray) -> None:
    if values.dtype.kind == "f" and not np.all(np.isfinite(values)):
        raise NonFiniteOutput(f"non-finite value in column {key!r}")


class CaseWriter:
    """Writes the cases of one command in its chosen format, as they come (module docstring)."""

    def __init__(self, args, columns: Sequence[str] | None = None, out: TextIO | None = None) -> None:
        self.format = output_format(args)
        self.out = out if out is not None else sys.stdout
        self.table_columns = list(columns) if columns else None
        self._n = 0
        self._csv: csv.writer | None = None
        self._csv_keys: list[str] | None = None
        self._table_rows: list[dict] = []
        self._widths: list[int] | None = None

    # -- rows ----------------------------------------------------------------------------------
    def row(self, case: Mapping) -> None:
        """Write one case (a dict of scalars and arrays)."""
        plain = {k: _plain(v, k) for k, v in case.items()}
        if self.format in ("json", "jsonl"):
            self._json_lines([json.dumps(plain, allow_nan=False)])
        elif self.format == "csv":
            self._csv_rows(plain)
        else:
            self._table_row(plain)

    def rows(self, cases) -> None:
        """Write every case of an iterable."""
        for case in cases:
            self.row(case)

    def columns(
        self,
        constant: Mapping,
        varying: Mapping[str, np.ndarray],
        order: Sequence[str],
        nullable: Collection[str] = (),
    ) -> None:
        """Write ``len(varying[...])`` cases: ``constant`` keys plus one row of each array.

        ``order`` lists every key of a case in output order. A varying array is 1-D (a scalar a
        case) or 2-D (an array a case, e.g. |H| over frequency at each speed); a constant may be
        an array too. In the keys ``nullable`` a non-finite element is ``null`` (the caller has
        given its reason under ``unbounded``); anywhere else it is an internal error. JSON and
        JSONL are formatted a block at a time, not from a dict per case: the constant text once,
        each float column by :func:`~wrdyn.cli.floattext.repr_words` (the bytes of ``repr``,
        what :func:`json.dumps` writes, computed with numpy).
        """
        arrays = {k: np.asarray(v) for k, v in varying.items()}
        n = len(next(iter(arrays.values())))
        if self.format in ("json", "jsonl") and n <= _ROW_CASES:
            self._rows_of_columns(constant, arrays, order, nullable, n)
            return
        per_case = sum(v[0].size if v.ndim == 2 and len(v) else 1 for v in arrays.values())
        block = min(_TEXT_BLOCK, max(1, _BLOCK_VALUES // max(per_case, 1)))
        if n > block:  # the text of a block stays a few MB
            for a in range(0, n, block):
                part = {k: v[a : a + block] for k, v in arrays.items()}
                self.columns(constant, part, order, nullable)
            return
        for k, v in arrays.items():
            if k not in nullable:
                _check_finite(k, v)
        if self.format not in ("json", "jsonl"):
            self._delimited_block(constant, arrays, order, n, nullable)
            return
        # One uint32 matrix a block: constant text as words, each float column as repr_words
        # (numpy, the bytes of repr), both padded with spaces (JSON whitespace between tokens, so
        # the bytes are JSON as they stand); written at once.
        blocks, pending = [], "{"
        for k in order:
            if k in arrays:
                v = arrays[k]
                opening = "[" if v.ndim == 2 else ""
                blocks.append(text_words(pending + f"{json.dumps(k)}: {opening}"))
                blocks.append(
                    array_words(v, k in nullable) if v.ndim == 2 else column_words(v, k in nullable)
                )
                pending = "], " if v.ndim == 2 else ", "
            else:
                value = json.dumps(_plain(constant[k], k), allow_nan=False)
                pending += f"{json.dumps(k)}: {value}, "
        sep = "\n" if self.format == "jsonl" else ",\n"
        blocks.append(text_words(pending.removesuffix(", ") + "}" + sep, pad_before=True))
        self._json_block(blocks, n, len(sep))

    def _rows_of_columns(
        self, constant: Mapping, arrays: dict, order: Sequence[str], nullable: Collection[str], n: int
    ) -> None:
        """A few cases as :meth:`row` writes them: the compact text of :func:`json.dumps`, with no
        padding (an interactive call, read by eye); a large sweep is padded, for speed."""
        for k, v in arrays.items():
            if k not in nullable:
                _check_finite(k, v)
        cells = {k: nullable_list(v) if k in nullable else v.tolist() for k, v in arrays.items()}
        for i in range(n):
            self.row({k: cells[k][i] if k in cells else constant[k] for k in order})

    def _delimited_block(
        self, constant: Mapping, arrays: dict, order: Sequence[str], n: int, nullable
    ) -> None:
        """CSV or table rows of ``n`` cases given as columns; a case with arrays gives a row an element."""
        fixed = {k: _plain(v, k) for k, v in constant.items()}
        if self.format == "csv" and n and all(v.dtype.kind in "fbiu" for v in arrays.values()):
            if self._csv is None:  # the header and the first case by row(), the others as words
                first = {k: nullable_list(v[:1])[0] if k in nullable else v[0] for k, v in arrays.items()}
                self.row({k: fixed[k] if k in fixed else first[k] for k in order})
                arrays, n = {k: v[1:] for k, v in arrays.items()}, n - 1
            if n and self._csv_words(fixed, arrays, list(order), n, nullable):
                return
        lists = {k: nullable_list(v) if k in nullable else v.tolist() for k, v in arrays.items()}
        if any(v.ndim == 2 for v in arrays.values()) or any(isinstance(v, list) for v in fixed.values()):
            n, lists, fixed = element_rows(fixed, lists, n)
        first = 0  # cases through row() until the header/widths are known, then by columns
        while first < n and not self._columns_ready():
            self.row({k: fixed[k] if k in fixed else lists[k][first] for k in order})
            first += 1
        if first < n:
            self._delimited_columns(fixed, {k: v[first:] for k, v in lists.items()}, list(order), n - first)

    def _csv_words(self, fixed: dict, arrays: dict, order: list[str], n: int, nullable) -> bool:
        """CSV rows of ``n`` cases (the header written) from words, as :meth:`_json_block` does JSON:
        a float cell is ``repr``, a constant cell the text ``csv`` gives it, an array a row an
        element (the scalars repeated). False (nothing written) where a constant array is not all
        numbers (the caller then goes row by row)."""
        if order != self._csv_keys:
            raise ValueError("--format csv: the cases have different keys; use --format json or jsonl")
        consts = {k: v for k, v in fixed.items() if isinstance(v, list)}
        if any(not all(isinstance(x, float) for x in v) for v in consts.values()):
            return False
        sizes = {v.shape[1] for v in arrays.values() if v.ndim == 2} | {len(v) for v in consts.values()}
        if len(sizes) > 1:
            raise ValueError(f"--format csv: the array keys differ in length {sorted(sizes)}; use json")
        m = sizes.pop() if sizes else 1
        flat = {
            k: v.reshape(-1) if v.ndim == 2 else (np.repeat(v, m) if m > 1 else v) for k, v in arrays.items()
        }
        flat |= {k: np.tile(np.array(v), n) for k, v in consts.items()}
        blocks, pending = [], ""
        for k in order:
            if k in flat:
                if pending:
                    blocks.append(text_words(pending, pad=b"\0"))
                blocks.append(csv_cells(flat[k], k in nullable))
                pending = ","
            else:
                pending += csv_text(_csv_cell(fixed[k])) + ","
        blocks.append(text_words(pending.removesuffix(",") + "\n", pad=b"\0"))
        raw = matrix(blocks, n * m).view(np.uint8).reshape(-1)
        self.out.flush()  # csv.writer's rows first
        self._write(raw[raw != 0].tobytes())
        self._n += n
        return True

    # -- formats -------------------------------------------------------------------------------
    def _json_block(self, blocks: list[np.ndarray], n: int, sep: int) -> None:
        """``n`` cases from their word columns (each ``(n, words)`` or ``(1, words)``), one a line."""
        if n == 0:
            return
        text = memoryview(matrix(blocks, n)).cast("B")
        if self.format == "jsonl":
            self._write(text)
        else:
            self._write(b'{"cases": [\n' if self._n == 0 else b",\n")
            self._write(text[:-sep])
        self._n += n

    def _write(self, text: bytes | memoryview) -> None:
        """ASCII ``text``: to the binary stream under a text output (no decoding), else decoded."""
        buffer = getattr(self.out, "buffer", None)
        if buffer is None:
            self.out.write(bytes(text).decode("ascii"))
        else:
            self.out.flush()  # the text written before comes first
            buffer.write(text)

    def _json_lines(self, lines: list[str]) -> None:
        if not lines:
            return
        if self.format == "jsonl":
            self.out.write("\n".join(lines) + "\n")
        else:
            head = '{"cases": [\n' if self._n == 0 else ",\n"
            self.out.write(head + ",\n".join(lines))
        self._n += len(lines)

    def _csv_rows(self, plain: dict) -> None:
        arrays = {k: v for k, v in plain.items() if isinstance(v, list)}
        lengths = {len(v) for v in arrays.values()}
        if len(lengths) > 1:
            raise ValueError(f"--format csv: the array keys {sorted(arrays)} differ in length; use json")
        n = lengths.pop() if lengths else None
        if self._csv is None:
            self._csv = csv.writer(self.out, lineterminator="\n")
            self._csv_keys = list(plain)
            self._csv.writerow(self._csv_keys)
        elif list(plain) != self._csv_keys:
            raise ValueError("--format csv: the cases have different keys; use --format json or jsonl")
        cells = [_csv_cell(plain[k]) for k in self._csv_keys]
        if n is None:
            self._csv.writerow(cells)
        else:
            for i in range(n):
                self._csv.writerow([c[i] if isinstance(c, list) else c for c in cells])
        self._n += 1

    def _columns_ready(self) -> bool:
        return self._csv is not None if self.format == "csv" else self._widths is not None

    def _delimited_columns(self, fixed: dict, lists: dict, order: list[str], n: int) -> None:
        """CSV or table rows of a block, column by column (the header and widths are known)."""
        if self.format == "csv":
            if order != self._csv_keys:
                raise ValueError("--format csv: the cases have different keys; use --format json or jsonl")
            cols = [
                list(map(_csv_cell, lists[k])) if k in lists else [_csv_cell(fixed[k])] * n for k in order
            ]
            self._csv.writerows(zip(*cols, strict=True))
        else:
            cols = [
                [_cell(v).rjust(w) for v in lists[k]] if k in lists else [_cell(fixed.get(k)).rjust(w)] * n
                for k, w in zip(self.table_columns or [], self._widths or [], strict=True)
            ]
            self.out.write("\n".join(map("  ".join, zip(*cols, strict=True))) + "\n")
        self._n += n

    def _table_row(self, plain: dict) -> None:
        if self.table_columns is None:
            self.table_columns = [k for k, v in plain.items() if not isinstance(v, list)]
        self._n += 1
        if self._widths is None:
            self._table_rows.append(plain)
            if len(self._table_rows) >= _TABLE_WIDTH_ROWS:
                self._flush_table()
        else:
            self._print_table_row(plain)

    def _flush_table(self) -> None:
        cols = self.table_columns or []
        cells = [[_cell(r.get(c)) for c in cols] for r in self._table_rows]
        self._widths = [max(len(c), *(len(row[i]) for row in cells)) for i, c in enumerate(cols)]
        self.out.write("  ".join(c.rjust(w) for c, w in zip(cols, self._widths, strict=True)) + "\n")
        for row in cells:
            self.out.write("  ".join(v.rjust(w) for v, w in zip(row, self._widths, strict=True)) + "\n")
        self._table_rows = []

    def _print_table_row(self, plain: dict) -> None:
        cells = [_cell(plain.get(c)) for c in self.table_columns or []]
        self.out.write("  ".join(v.rjust(w) for v, w in zip(cells, self._widths or [], strict=True)) + "\n")

    def close(self) -> None:
        """Finish the output (the closing ``]}`` of JSON; the table's buffered rows)."""
        if self.format == "json":
            self.out.write('{"cases": []}\n' if self._n == 0 else "\n]}\n")
        elif self.format == "table" and self._widths is None and self._table_rows:
            self._flush_table()
        self.out.flush()

    def __enter__(self) -> CaseWriter:
        return self

    def __exit__(self, kind, value, traceback) -> None:
        if kind is None:
            self.close()


def _csv_cell(value):
    if isinstance(value, list):
        return [_csv_cell(v) for v in value]
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, bool):
        return "true" if value else "false"
    return "" if value is None else value


def _cell(value) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)
