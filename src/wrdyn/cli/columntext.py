"""The text of a block of cases as uint32 words, for :class:`~wrdyn.cli.writer.CaseWriter`.

A block is a matrix of words, a row a case (or, in CSV, an array element): constant text once
(broadcast), each float column from :func:`~wrdyn.cli.floattext.repr_words`. JSON pads with
spaces (whitespace between tokens: the bytes are written as they stand); CSV pads with NULs,
dropped in one pass.
"""

from __future__ import annotations

import csv
import io
import json

import numpy as np

from .floattext import SPACES, repr_words

__all__ = [
    "array_words",
    "column_words",
    "csv_cells",
    "csv_text",
    "element_rows",
    "matrix",
    "nullable_list",
    "text_words",
]


def matrix(blocks: list[np.ndarray], n: int) -> np.ndarray:
    """The words of ``n`` rows side by side: each block ``(n, words)`` or ``(1, words)``."""
    matrix = np.empty((n, sum(b.shape[1] for b in blocks)), dtype=np.uint32)
    at = 0
    for b in blocks:
        matrix[:, at : at + b.shape[1]] = b
        at += b.shape[1]
    return matrix


def csv_cells(values: np.ndarray, nullable: bool) -> np.ndarray:
    """CSV cells of a column as NUL-padded words (NULs are dropped): ``repr``, ``true``/``false``,
    an empty cell for a non-finite value where ``nullable``."""
    if values.dtype.kind == "b":
        texts = np.where(values, b"true", b"false").astype("S8")
        return texts.view(np.uint32).reshape(values.size, 2)
    raw = column_words(values, False).copy().view(np.uint8)  # integers: str(), as csv writes them
    raw[raw == 32] = 0  # no number's text holds a space
    if nullable:
        raw.reshape(values.size, -1)[~np.isfinite(values)] = 0
    return raw.view(np.uint32)


def csv_text(cell) -> str:
    """The text csv writes for one cell (quoted where it must be)."""
    out = io.StringIO()
    csv.writer(out, lineterminator="").writerow([cell, ""])
    return out.getvalue()[:-1]


def text_words(text: str, pad_before: bool = False, pad: bytes = b" ") -> np.ndarray:
    """ASCII ``text`` as a row of uint32 words (shape ``(1, words)``), padded with ``pad`` (spaces:
    JSON whitespace) at its end (``pad_before``: its start) to whole words."""
    raw = text.encode("ascii")
    pad = pad * (-len(raw) % 4)
    raw = pad + raw if pad_before else raw + pad
    return np.frombuffer(raw, dtype=np.uint32).reshape(1, -1)


def column_words(values: np.ndarray, nullable: bool = False) -> np.ndarray:
    """JSON text of each value as space-padded words, shape ``(n, words)``: floats as ``repr``,
    a non-finite float as ``null`` where ``nullable``."""
    if values.dtype.kind == "f":
        words = repr_words(values)
        if nullable and not np.all(np.isfinite(values)):
            bad = ~np.isfinite(values)
            words[bad] = SPACES
            words[bad, _NULL_WORD] = _NULL
        used = np.flatnonzero((words != SPACES).any(axis=0))  # the words no value uses: left out
        return words[:, used[0] : used[-1] + 1]
    if values.dtype.kind == "b":  # true / false, without a json.dumps a value
        return np.where(values, b"true    ", b"false   ").astype("S8").view(np.uint32).reshape(-1, 2)
    texts = [json.dumps(v).encode("ascii") for v in values.tolist()]
    width = -(-max(map(len, texts)) // 4) * 4
    padded = [t.ljust(width) for t in texts]
    return np.array(padded, dtype=f"S{width}").view(np.uint32).reshape(len(texts), -1)


def array_words(values: np.ndarray, nullable: bool) -> np.ndarray:
    """The elements of each row of ``values`` (n, m) as words: ``e0,   e1, ... e(m-1)]``.

    The opening ``[`` and the closing ``]`` are the caller's text around them."""
    n, m = values.shape
    if m == 0:
        return np.empty((n, 0), dtype=np.uint32)
    words = column_words(values.reshape(-1), nullable)
    width = words.shape[1]
    out = np.empty((n, m, width + 1), dtype=np.uint32)
    out[:, :, :width] = words.reshape(n, m, width)
    out[:, :, width] = _COMMA
    return out.reshape(n, -1)[:, :-1]  # no comma after the last element


def nullable_list(values: np.ndarray) -> list:
    """``values.tolist()`` with None (no value: an empty CSV cell) for a non-finite element."""
    rows = values.tolist()
    if np.all(np.isfinite(values)):
        return rows
    bad = ~np.isfinite(values)
    if values.ndim == 1:
        return [None if b else v for v, b in zip(rows, bad.tolist(), strict=True)]
    return [
        [None if b else v for v, b in zip(r, m, strict=True)] for r, m in zip(rows, bad.tolist(), strict=True)
    ]


def element_rows(fixed: dict, lists: dict, n: int) -> tuple[int, dict, dict]:
    """Cases with arrays as CSV rows, one an array element (as :meth:`CaseWriter.row` writes them)."""
    sizes = {len(v) for v in fixed.values() if isinstance(v, list)}
    sizes |= {len(v[0]) for v in lists.values() if n and isinstance(v[0], list)}
    if len(sizes) > 1:
        raise ValueError(f"--format csv: the array keys differ in length {sorted(sizes)}; use json")
    m = sizes.pop()
    rows = {
        k: [x for r in v for x in r] if n and isinstance(v[0], list) else [x for x in v for _ in range(m)]
        for k, v in lists.items()
    }
    rows |= {k: v * n for k, v in fixed.items() if isinstance(v, list)}
    return n * m, rows, {k: v for k, v in fixed.items() if not isinstance(v, list)}


_NULL, _NULL_WORD = np.frombuffer(b"null", dtype=np.uint32)[0], 3  # a null: this word, spaces around
_COMMA = np.frombuffer(b",   ", dtype=np.uint32)[0]
