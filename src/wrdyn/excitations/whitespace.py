"""Whitespace-delimited recordings (columns separated by runs of spaces or tabs) as bytes that
pyarrow's CSV reader reads with one delimiter; every line break kept, so line numbers stay those
of the file.

Two forms, the same fields:

* :func:`mark_whitespace` (the fast one): the first blank after each field becomes
  :data:`MARK`, the delimiter pyarrow is given; every other blank stays, a space that pyarrow
  trims from the number after (or before) it. The bytes keep their length: one compiled pass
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


#: The delimiter of :func:`mark_whitespace`'s bytes: ASCII's unit separator, the space minus one.
MARK = "\x1f"


def mark_whitespace(buf: bytes | memoryview) -> np.ndarray | None:
    """``buf`` with the first blank after each field :data:`MARK`, every other blank a space; or None.

    The bytes keep their length and line breaks. pyarrow reads them with the delimiter
    :data:`MARK` and trims the spaces around each number, so the fields are those of
    :func:`collapse_whitespace`. The blanks after a line's last field are all spaces (trimmed
    too); a line of blanks only is one field (pyarrow's invalid-row handler skips it, as the empty
    line it collapses to). None where a quote (pyarrow honours one only at the start of a field,
    before the trim) or :data:`MARK` is in ``buf``. One compiled map over the bytes
    (:mod:`wrdyn.excitations.whitespace_kernel`), and a second pass only where blanks end a line.
    """
    data = bytes(buf)
    if not data or b'"' in data or MARK.encode() in data:
        return None
    if b"\t" in data:
        data = data.translate(_TAB_TO_SPACE)
    from .whitespace_kernel import blanks_ending_lines, mark_fields, unmark_line_ends  # numba

    a = np.frombuffer(data, np.uint8)
    out = np.empty_like(a)
    out[0] = a[0]
    mark_fields(a[1:], a[:-1], out[1:])
    if data.endswith(b" ") or blanks_ending_lines(a[1:], a[:-1]):
        unmark_line_ends(a, out)
    return out
