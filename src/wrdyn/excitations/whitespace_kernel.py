"""The compiled passes of :func:`wrdyn.excitations.whitespace.mark_whitespace` (numba): one map
over the bytes that LLVM vectorises, instead of numpy passes over blocks (the marking was a fifth
of the reader's time on a whitespace-aligned file). Compiled with ``cache=True``; imported only
when such a file is read.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["blanks_ending_lines", "mark_fields", "unmark_line_ends"]

_SPACE, _LF, _CR = 32, 10, 13


@njit(cache=True)
def mark_fields(cur, prev, out):  # pragma: no cover - compiled
    """``out[i] = cur[i] - 1`` (a space becomes ``0x1f``, the mark) where ``cur[i]`` is a blank
    and ``prev[i]``, the byte before it, is neither a blank nor a line break (LF, CR): the first
    blank after a field; else ``cur[i]``. A map in ``uint8`` with no branch and no reduction (so
    that it vectorises)."""
    one = np.uint8(1)
    for i in range(cur.size):
        c, p = cur[i], prev[i]
        gap = np.uint8(p == _SPACE) | np.uint8(p == _LF) | np.uint8(p == _CR)
        out[i] = c - (np.uint8(c == _SPACE) & (gap ^ one))


@njit(cache=True)
def blanks_ending_lines(cur, prev):  # pragma: no cover - compiled
    """How many line breaks in ``cur`` follow a blank (``prev``: the bytes before): a sum, so
    that it vectorises (``bytes.find`` of a blank and a break is slow: blanks are everywhere)."""
    n = 0
    for i in range(cur.size):
        n += ((cur[i] == _LF) | (cur[i] == _CR)) & (prev[i] == _SPACE)
    return n


@njit(cache=True)
def unmark_line_ends(a, out):  # pragma: no cover - compiled
    """The first blank of each run of blanks in ``a`` that ends a line (or ``a``) a space again
    in ``out``: no field follows it."""
    start = 0
    for i in range(1, a.size):
        c, p = a[i], a[i - 1]
        if c == _SPACE and p != _SPACE:
            start = i
        elif (c == _LF or c == _CR) and p == _SPACE:
            out[start] = _SPACE
    if a[a.size - 1] == _SPACE:
        out[start] = _SPACE
