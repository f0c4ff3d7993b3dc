"""Whitespace-delimited recordings (columns separated by runs of spaces or tabs) as bytes that
pyarrow's CSV reader reads with one delimiter; every line break kept, so line numbers stay those
of the file.

Two forms, the same fields:

* :func:`mark_whitespace` (the fast one): the first blank after each field becomes
  :data:`MARK`, the delimiter pyarrow is given; every other blank stays, a space that pyarrow
  trims from the number after (or before) it. The bytes keep their length: a few numpy passes
  and no compaction.
* :func:`collapse_whitespace`: every run one space, none at a line's start or end (the
  definition; read with the delimiter ``" "``, also for text columns, which pyarrow does not trim).
"""

from __future__ import annotations

import numpy as np

__all__ = ["MARK", "collapse_whitespace", "mark_whitespace"]

_TAB_TO_SPACE = bytes.maketrans(b"\t", b" ")


def collapse_whitespace(buf: bytes) -> bytes:
    """``buf`` with every run of spaces and tabs one space, none at the start or end of a line.

    Line breaks are kept (line numbers stay those of the file). Two numpy passes over the bytes:
    the first blank of each run is kept, then a blank beside a line break or at either end goes.
    """
    a = np.frombuffer(buf.translate(_TAB_TO_SPACE), np.uint8)
    blank = a == 32
    keep = np.ones(a.size, bool)
    keep[1:] = ~(blank[1:] & blank[:-1])
    b = a[keep]
    drop = b == 32
    brk = (b == 10) | (b == 13)
    drop[1:-1] &= brk[:-2] | brk[2:]
    return b[~drop].tobytes()


_SPACE, _TAB, _LF, _CR = 32, 9, 10, 13
#: Bytes per numpy block of :func:`mark_whitespace`: its passes stay in the CPU cache.
_BLOCK = 1 << 17
#: The delimiter of :func:`mark_whitespace`'s bytes: ASCII's unit separator, the space minus one.
MARK = "\x1f"


def mark_whitespace(buf: bytes | memoryview) -> np.ndarray | None:
    """``buf`` with the first blank after each field :data:`MARK`, every other blank a space; or None.

    The bytes keep their length and line breaks. pyarrow reads them with the delimiter
    :data:`MARK` and trims the spaces around each number, so the fields are those of
    :func:`collapse_whitespace`. The blanks after a line's last field are all spaces (trimmed
    too); a line of blanks only is one field (pyarrow's invalid-row handler skips it, as the empty
    line it collapses to). None where a quote (pyarrow honours one only at the start of a field,
    before the trim) or :data:`MARK` is in ``buf``. The numpy passes run block by block
    (:data:`_BLOCK` bytes, into buffers allocated once) so that they stay in the CPU cache.
    """
    data = bytes(buf)
    if not data or b'"' in data or MARK.encode() in data:
        return None
    if b"\t" in data:
        data = data.translate(_TAB_TO_SPACE)
    a = np.frombuffer(data, np.uint8)
    out = np.empty_like(a)
    out[0] = a[0]
    ends = a[-1] == _SPACE  # a run of blanks at the end
    crs = b"\r" in data
    blank, brk, gap = (np.empty(_BLOCK + 2, bool) for _ in range(3))
    for lo in range(1, a.size, _BLOCK):
        hi = min(lo + _BLOCK, a.size)
        m = hi - lo
        w = a[lo - 1 : hi + 1]  # the block, the byte before it and (but at the end) the one after
        k = w.size
        b, r, g = blank[:k], brk[:k], gap[:k]
        np.equal(w, _SPACE, out=b)
        np.equal(w, _LF, out=r)
        if crs:  # a carriage return is a line break too (two more passes only where one is)
            np.logical_or(r, np.equal(w, _CR, out=g), out=r)
        np.logical_or(b, r, out=g)
        ends = ends or bool(np.logical_and(b[:-1], r[1:], out=r[1:]).any())
        sep = np.greater(b[1 : m + 1], g[:m], out=r[:m])  # a blank after a field's last character
        np.subtract(w[1 : m + 1], sep.view(np.uint8), out=out[lo:hi])
    if ends:
        _unmark_line_ends(out, a == _SPACE, (a == _LF) | (a == _CR))
    return out


def _unmark_line_ends(out: np.ndarray, blank: np.ndarray, brk: np.ndarray) -> None:
    """Turn back to a space the :data:`MARK` that starts each run of blanks ending a line or ``out``."""
    last = np.flatnonzero(blank[:-1] & brk[1:])  # the last blank of each run before a line break
    if blank[-1]:
        last = np.append(last, blank.size - 1)
    if last.size:
        starts = np.flatnonzero(blank[1:] & ~blank[:-1]) + 1  # the first blank of each run
        if blank[0]:
            starts = np.concatenate(([0], starts))
        out[starts[np.searchsorted(starts, last, "right") - 1]] = _SPACE
