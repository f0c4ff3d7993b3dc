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
from collections.abc import Mapping, Sequence
from typing import TextIO

import numpy as np

from .floattext import SPACES, repr_words
from .parsing import CliError

__all__ = ["FORMATS", "CaseWriter", "NonFiniteOutput", "infinite_as_text", "output_format"]

FORMATS = ("json", "jsonl", "csv", "table")
_TABLE_WIDTH_ROWS = 1000  # the text table sizes its columns on these first rows
_TEXT_BLOCK = 32768  # cases formatted and written at once by CaseWriter.columns (~20 MB of text)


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


def _text_words(text: str, pad_before: bool = False) -> np.ndarray:
    """ASCII ``text`` as a row of uint32 words (shape ``(1, words)``), padded with spaces at its
    end (``pad_before``: its start) to whole words; the text goes between JSON tokens."""
    raw = text.encode("ascii")
    pad = b" " * (-len(raw) % 4)
    raw = pad + raw if pad_before else raw + pad
    return np.frombuffer(raw, dtype=np.uint32).reshape(1, -1)


def _column_words(values: np.ndarray) -> np.ndarray:
    """JSON text of each value as space-padded words, shape ``(n, words)``: floats as ``repr``."""
    if values.dtype.kind == "f":
        words = repr_words(values)
        used = np.flatnonzero((words != SPACES).any(axis=0))  # the words no value uses: left out
        return words[:, used[0] : used[-1] + 1]
    texts = [json.dumps(v).encode("ascii") for v in values.tolist()]
    width = -(-max(map(len, texts)) // 4) * 4
    padded = [t.ljust(width) for t in texts]
    return np.array(padded, dtype=f"S{width}").view(np.uint32).reshape(len(texts), -1)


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

    def columns(self, constant: Mapping, varying: Mapping[str, np.ndarray], order: Sequence[str]) -> None:
        """Write ``len(varying[...])`` cases: ``constant`` keys plus one element of each array.

        ``order`` lists every key of a case in output order. JSON and JSONL are formatted a block
        at a time, not from a dict per case: the constant text once, each float column by
        :func:`~wrdyn.cli.floattext.repr_words` (the bytes of ``repr``, what :func:`json.dumps`
        writes, computed with numpy).
        """
        arrays = {k: np.asarray(v) for k, v in varying.items()}
        n = len(next(iter(arrays.values())))
        if n > _TEXT_BLOCK:  # the text of a block stays a few MB
            for a in range(0, n, _TEXT_BLOCK):
                self.columns(constant, {k: v[a : a + _TEXT_BLOCK] for k, v in arrays.items()}, order)
            return
        for k, v in arrays.items():
            _check_finite(k, v)
        if self.format not in ("json", "jsonl"):
            lists = {k: v.tolist() for k, v in arrays.items()}
            fixed = {k: _plain(v, k) for k, v in constant.items()}
            first = 0  # cases through row() until the header/widths are known, then by columns
            while first < n and not self._columns_ready():
                self.row({k: fixed[k] if k in fixed else lists[k][first] for k in order})
                first += 1
            if first < n:
                self._delimited_columns(
                    fixed, {k: v[first:] for k, v in lists.items()}, list(order), n - first
                )
            return
        # One uint32 matrix a block: constant text as words, each float column as repr_words
        # (numpy, the bytes of repr), both padded with spaces (JSON whitespace between tokens, so
        # the bytes are JSON as they stand); written at once.
        blocks, pending = [], "{"
        for k in order:
            if k in arrays:
                blocks.append(_text_words(pending + f"{json.dumps(k)}: "))
                blocks.append(_column_words(arrays[k]))
                pending = ", "
            else:
                value = json.dumps(_plain(constant[k], k), allow_nan=False)
                pending += f"{json.dumps(k)}: {value}, "
        sep = "\n" if self.format == "jsonl" else ",\n"
        blocks.append(_text_words(pending.removesuffix(", ") + "}" + sep, pad_before=True))
        self._json_block(blocks, n, len(sep))

    # -- formats -------------------------------------------------------------------------------
    def _json_block(self, blocks: list[np.ndarray], n: int, sep: int) -> None:
        """``n`` cases from their word columns (each ``(n, words)`` or ``(1, words)``), one a line."""
        if n == 0:
            return
        width = sum(b.shape[1] for b in blocks)
        matrix = np.empty((n, width), dtype=np.uint32)
        at = 0
        for b in blocks:
            matrix[:, at : at + b.shape[1]] = b
            at += b.shape[1]
        text = memoryview(matrix).cast("B")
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
