"""Python's ``repr`` of a whole float64 array at once, as words of ASCII bytes.

A large sweep's writer spends most of its time turning floats into text (``repr``: about
0.3-1 us a number). :func:`repr_words` gives the same text, byte for byte, with numpy:

- the digits: ``y = |x| * 10**(16 - e)`` in 80-bit long double (``10**k`` exact for
  ``|k| <= 27``, one rounding, error below 0.004 of the 17th digit), ``D17 = round(y)``; for
  n = 16 ... 1 digits the nearest n-digit decimal (``D17`` rounded, corrected by ``y - D17``);
  the fewest digits whose distance to x is below half the spacing of x (it reads back as x)
  win, as in ``repr``;
- the text: positional notation (``repr``'s for ``1e-4 <= |x| < 1e16``) on fixed columns: four
  words of 4 characters for the sign and the integer places 10**15 ... 10**0 (right-aligned,
  the sign right before the first digit), a word for the point and the places 10**-1 ...
  10**-3, five words for the places 10**-4 ... 10**-20, each word looked up in a table of digit
  groups. Where no character goes there is a space: before the number or after it, never inside
  it, so a column of words is JSON as it stands (the spaces are whitespace between tokens) and
  the writer needs no pass to remove them.

A value whose decision lies within the long double's rounding error (a tie, a distance at the
half spacing), a power of two (its spacing below is half that above), zero, and a value
outside ``[1e-4, 1e15)`` (from 1e16 and below 1e-4 ``repr`` writes an exponent) go through
``repr`` itself (about 1 % of the values of a sweep; placed by :func:`_aligned`), and so does everything where
``long double`` has no 64-bit mantissa. ``tests/test_cli_floattext.py`` compares the result
with ``repr`` on every kind of value (a development run on 8,000,000 values of the kinds a sweep
writes, a tenth of them negative: no difference).
"""

from __future__ import annotations

import numpy as np

__all__ = ["WORDS", "repr_words", "reprs"]

WORDS = 10  # uint32 words (4 bytes each) a value: 4 sign and integer, point and 3 places, 5 fraction
_FALLBACK_WORD = 3  # where the text of a value formatted by repr itself starts
_CHUNK = 16384  # values converted at once (its temporaries, 128 KiB each, stay in L2)
_FEW = 16  # values still shortening their digits that go to repr (each loop pass costs ~20 us)
_LD = np.longdouble
_EXACT = np.finfo(_LD).nmant >= 63  # an x87 80-bit long double (or wider)
_TOL = 0.01  # units of the 17th digit; the long double's rounding error of y is below 0.004
_TOL_TWICE = 0.02  # where y is rounded twice (below 1e-11): its error is below 0.008
_P10_INT = 10 ** np.arange(19, dtype=np.int64)
_P10_F = 10.0 ** np.arange(55)  # exact in float64 up to 10**22 (above: only for half spacings)
_P10_LD = np.cumprod(np.full(28, 10, dtype=_LD)) / 10  # 10**0 ... 10**27, exact in the long double
_SMALLEST = 1e-38  # below, 10**(16 - e) is not a product of two exact long doubles: repr itself


def reprs(values: np.ndarray) -> list[str]:
    """``[repr(float(v)) for v in values]``, computed by :func:`repr_words`."""
    rows = repr_words(values).view(f"S{4 * WORDS}").ravel()
    return [b.decode("ascii").strip() for b in rows.tolist()]


def repr_words(values: np.ndarray) -> np.ndarray:
    """``repr`` of each value as ``WORDS`` uint32 words of ASCII bytes, padded with spaces.

    Row ``i`` holds value ``i``: its bytes (in memory order) are the text of the value with
    spaces before and after it, none inside it.

    Parameters
    ----------
    values : numpy.ndarray
        Finite float64 values [any unit].

    Returns
    -------
    numpy.ndarray
        uint32, shape ``(values.size, WORDS)``, C order.
    """
    x = np.asarray(values, dtype=float).reshape(-1)
    out = np.empty((x.size, WORDS), dtype=np.uint32)
    for i in range(0, x.size, _CHUNK):  # the temporaries of a chunk stay in the cache
        out[i : i + _CHUNK] = _chunk_words(x[i : i + _CHUNK]).T
    return out


def _chunk_words(x: np.ndarray) -> np.ndarray:
    """The words of :func:`repr_words`, shape ``(WORDS, x.size)`` (a row a word)."""
    a = np.abs(x)
    normal = (x.view(np.uint64) & np.uint64((1 << 52) - 1)) != 0  # not a power of two (nor zero)
    # positional: the integer part of the shortest digits is floor(a), since every integer below
    # 2**53 is a float, no decimal that reads back as a non-integer a lies across an integer
    fast = (a >= 1e-4) & (a < 1e15) & normal
    small = (a >= _SMALLEST) & (a < 1e-4) & normal  # repr's exponent form
    if not _EXACT:
        fast[:] = small[:] = False
    words = np.full((WORDS, x.size), SPACES, dtype=np.uint32)
    if fast.all():
        digits, e, ndig, sure = _shortest_digits(a)
        _positional(words, np.floor(a), digits, e, ndig, x < 0)
        fast &= sure
    elif fast.any():
        idx = np.flatnonzero(fast)
        digits, e, ndig, sure = _shortest_digits(a[idx])
        part = np.full((WORDS, idx.size), SPACES, dtype=np.uint32)
        _positional(part, np.floor(a[idx]), digits, e, ndig, x[idx] < 0)
        words[:, idx] = part
        fast[idx[~sure]] = False
    if small.any():
        idx = np.flatnonzero(small)
        digits, e, ndig, sure = _shortest_digits(a[idx])
        part = np.full((WORDS, idx.size), SPACES, dtype=np.uint32)
        _exponent_words(part, digits, e, ndig, x[idx] < 0)
        words[:, idx] = part
        fast[idx[sure]] = True
    rest = np.flatnonzero(~fast)  # the few values the long double cannot decide, and the others
    if rest.size:
        words[:, rest] = _aligned(list(map(repr, x[rest].tolist()))).T
    return words


def _exponent_words(words, digits: np.ndarray, e: np.ndarray, ndig: np.ndarray, negative) -> None:
    """Write ``repr``'s exponent form ``[-]d[.ddd]e-XX`` of ``digits * 10**(e - ndig + 1)`` (e from
    -38 to -5) into ``words`` (spaces): the mantissa as the positional text of a value in [1, 10),
    then the exponent right after its last digit."""
    lead = digits // _P10_INT[ndig - 1]  # the first digit
    _positional(words, lead.astype(float), digits, np.zeros_like(e), ndig, negative)
    one = ndig == 1
    words[4, one] = SPACES  # "5e-07", not "5.0e-07"
    text = np.ascontiguousarray(words.T).view(np.uint8)  # (n, 4 WORDS) bytes
    at = 16 + ndig - one  # after the last digit: the point is byte 16
    rows = np.arange(digits.size)
    power = -e
    for offset, byte in enumerate((ord("e"), ord("-"), ord("0") + power // 10, ord("0") + power % 10)):
        text[rows, at + offset] = byte
    words[:] = text.view(np.uint32).T


def _aligned(texts: list[str]) -> np.ndarray:
    """``repr`` texts in the words of the layout, shape ``(len(texts), WORDS)``: the point where
    the fast path puts it (byte 16), an exponent form from word 3; spaces around them."""
    raw = np.array(texts, dtype="S24").view(np.uint8).reshape(len(texts), 24)  # repr: <= 24 characters
    is_point = raw == ord(".")
    positional = is_point.any(axis=1) & ~(raw == ord("e")).any(axis=1)
    start = np.where(positional, np.maximum(16 - np.argmax(is_point, axis=1), 0), 4 * _FALLBACK_WORD)
    out = np.full((len(texts), 4 * WORDS), ord(" "), dtype=np.uint8)
    filled = raw != 0
    rows = np.broadcast_to(np.arange(len(texts))[:, None], raw.shape)
    out[rows[filled], (start[:, None] + np.arange(24))[filled]] = raw[filled]
    return out.view(np.uint32)


def _shortest_digits(a: np.ndarray):
    """``repr``'s digits of positive ``a`` (in ``[1e-38, 1e15)``, not a power of two).

    Returns ``(D, e, n, sure)``: the ``n`` digits ``D`` (int64), the place ``e`` of the first
    (``a ~ D * 10**(e - n + 1)``), and where the long double's rounding could change the
    answer, ``sure`` False.
    """
    e = np.floor(np.log10(a)).astype(np.int64)
    k = np.clip(16 - e, 0, 54)  # a missed decade at an end is caught by `sure` below
    scale = _P10_F[k]  # 10**2 ... 10**54 (exact in float64 up to 10**22)
    k1 = np.minimum(k, 27)  # 10**k1 and 10**(k - k1) are exact in the long double
    y = (a.astype(_LD) * _P10_LD[k1]) * _P10_LD[k - k1]  # one rounding; two where k > 27
    tol = np.where(k > 27, _TOL_TWICE, _TOL)
    d17 = np.rint(y)
    frac = (y - d17).astype(float)  # exact in the long double, in [-0.5, 0.5]
    d17 = d17.astype(np.int64)
    sure = (d17 > _P10_INT[16]) & (d17 < _P10_INT[17] - 1)  # else log10 missed the decade (int64: fast)
    half = np.spacing(a) * scale / 2  # exact to 1e-16 relative (exact up to 10**22): far below tol
    high = d17 // 1_000_000_000
    low = (d17 - high * 1_000_000_000).astype(float)  # d17 = high 10**9 + low, both exact
    best, count = d17.copy(), np.full(a.size, 17, dtype=np.int64)
    live = slice(None)  # the values that still read back (fewer digits may too): all, then indices
    parts = high, high.astype(float), low, frac, half, tol
    for n in range(16, 0, -1):
        below, above, nearest = _candidates(n, *parts[:4])
        h, t = parts[4], parts[5]
        dist = np.minimum(below, above)
        reads_back = dist < h
        doubt = (np.abs(dist - h) <= t) | (reads_back & (np.abs(below - above) <= t))
        if doubt.any():
            sure[np.arange(a.size)[live][doubt]] = False
        if not reads_back.any():
            break
        best[live] = np.where(reads_back, nearest, best[live])
        count[live] = np.where(reads_back, n, count[live])
        if reads_back.mean() < 0.5:  # keep only the values that read back
            live, parts = np.arange(a.size)[live][reads_back], tuple(p[reads_back] for p in parts)
            if live.size <= _FEW:  # a few short values: to repr, not a dozen more numpy passes
                sure[live] = False
                break
    sure &= best < _P10_INT[count]  # no carry to 10**n (repr would have fewer digits)
    sure &= (count < 17) | (np.abs(np.abs(frac) - 0.5) > tol)  # 17 digits: y's rounding is sure
    return best, e, count, sure


def _candidates(n: int, high, high_f, low, frac):
    """Distances from ``y = high 10**9 + low + frac`` to the n-digit decimals below and above it,
    and the digits of the nearest. Float64, exact where a distance is small (below 10**9)."""
    unit = 10 ** (17 - n)
    if unit <= 1_000_000_000:
        quotient = np.floor(low / unit)
        rem = low - unit * quotient  # exact
        below, above = rem + frac, (unit - rem) - frac
        nearest = high * (1_000_000_000 // unit) + quotient.astype(np.int64)
    else:
        upper = unit // 1_000_000_000
        quotient = np.floor(high_f / upper)
        rem = high_f - upper * quotient  # the high part's remainder, exact
        below = rem * 1e9 + (low + frac)
        above = (upper - 1 - rem) * 1e9 + ((1e9 - low) - frac)
        nearest = quotient.astype(np.int64)
    return below, above, nearest + (above < below)


def _positional(words, whole, digits: np.ndarray, e: np.ndarray, ndig: np.ndarray, negative) -> None:
    """Write the positional text of ``digits * 10**(e - ndig + 1)``, whose integer part is
    ``whole`` (float64, exact), into ``words`` (spaces)."""
    low = e - ndig + 1  # the place of the last digit
    k = np.clip(-low, 0, 20)  # the places after the point
    shown = np.maximum(e, 0)  # the highest integer place written ("0" below 1)
    _integer_words(words, whole, shown)
    if negative.any():
        _minus(words, np.flatnonzero(negative), shown[negative])
    scale = _P10_INT[np.minimum(k, 18)]  # whole is 0 where k > 16
    _fraction_words(words, np.where(low < 0, digits - whole.astype(np.int64) * scale, 0), k)


def _integer_words(words, whole: np.ndarray, shown: np.ndarray) -> None:
    """Words 0-3: places 15 ... 0 of ``whole`` (float64, exact), the places above ``shown`` spaces."""
    above = None  # floor(whole / 10**(last + 4)), from the word above (no `%`: it is slow)
    for j in range(4):
        last = 12 - 4 * j  # the lowest place of word j
        if shown.max() < last:
            continue
        here = np.floor(whole / _P10_F[last])  # exact: whole < 10**15
        quad = here if above is None else here - 10_000 * above
        above = here
        count = np.clip(shown - last + 1, 0, 4)  # the last `count` digits of the word are shown
        words[j] = _INTEGER[quad.astype(np.intp) + 10_000 * count]


def _minus(words, idx: np.ndarray, shown: np.ndarray) -> None:
    """The sign of the values ``idx``: the byte right before the first digit, in its word or
    (a word of four digits) as the last byte of the word above."""
    j = (15 - shown) // 4  # the word of the first digit (shown <= 14: a value below 10**15)
    count = shown - (12 - 4 * j) + 1  # its digits, right-aligned
    full = count == 4
    shift = (8 * (3 - np.minimum(count, 3))).astype(np.uint32)  # little endian: byte b at bits 8b
    lead = words[j, idx]
    words[j, idx] = np.where(full, lead, (lead & ~(np.uint32(0xFF) << shift)) | (_MINUS_BYTE << shift))
    words[j[full] - 1, idx[full]] = (SPACES & np.uint32(0x00FFFFFF)) | (_MINUS_BYTE << np.uint32(24))


def _fraction_words(words, fraction: np.ndarray, places: np.ndarray) -> None:
    """Words 4-9: the point and places -1 ... -20 of ``fraction`` (int64, ``places`` after the point).

    Word 4 is ``.`` and places -1 ... -3, words 5-8 four places each, word 9 place -20; the
    places after the last shown are spaces (JSON whitespace after the number)."""
    deepest = int(places.max(initial=0))
    more = places > 7
    scale = _P10_INT[np.abs(places - 7)]
    first = np.where(more, fraction // scale, fraction * scale)  # places -1 ... -7, below 10**7
    rest = np.where(more, fraction - first * scale, 0).astype(float) * _P10_F[np.clip(20 - places, 0, 13)]
    first = first.astype(float)  # exact
    shown = np.maximum(places, 1)  # the deepest place written ("0" for an integer)
    head = np.floor(first / 10_000)
    words[4] = _POINT3[head.astype(np.intp) + 1000 * np.minimum(shown, 3)]
    _fraction_word(words, 5, first - 10_000 * head, shown - 3)
    if deepest <= 7:
        return
    above = None
    for m, divisor in enumerate((1e9, 1e5, 1e1)):  # places -8 ... -11, -12 ... -15, -16 ... -19
        here = np.floor(rest / divisor)
        _fraction_word(words, 6 + m, here if above is None else here - 10_000 * above, shown - 7 - 4 * m)
        above = here
    if deepest == 20:
        _fraction_word(words, 9, rest - 10 * above, shown - 19)


def _fraction_word(words, j: int, quad: np.ndarray, count: np.ndarray) -> None:
    """Word ``j`` from the 4-digit groups ``quad`` (float64, exact), the first ``count`` shown."""
    if j == 9:  # place -20 alone: its digit first
        quad = quad * 1000
    words[j] = _FRACTION[quad.astype(np.intp) + 10_000 * np.clip(count, 0, 4)]


def _digit_bytes(width: int) -> np.ndarray:
    """The ``width`` decimal digits of 0 ... 10**width - 1 as ASCII bytes, shape ``(10**width, width)``
    (the place 10**j cycles every 10**(j + 1) rows: tiles, no division; the tables cost no start-up)."""
    ten = np.arange(ord("0"), ord("9") + 1, dtype=np.uint8)
    places = [np.tile(np.repeat(ten, 10**j), 10 ** (width - 1 - j)) for j in range(width - 1, -1, -1)]
    return np.stack(places, axis=1)


def _table(keep_last: bool) -> np.ndarray:
    """Words of 4-digit groups, ``10_000 * count + v``: only ``count`` (0-4) digits of ``v`` shown,
    the others spaces."""
    digits = _digit_bytes(4)
    position = np.arange(3, -1, -1) if keep_last else np.arange(4)  # counted from the kept end
    keep = position[None, :] < np.arange(5)[:, None]  # (count, byte)
    text = np.where(keep[:, None, :], digits[None, :, :], np.uint8(ord(" ")))
    return np.ascontiguousarray(text).reshape(-1).view(np.uint32)


def _point_table() -> np.ndarray:
    """Words ``.ddd`` of 3-digit groups, ``1000 * count + v``: the first ``count`` (1-3) digits shown."""
    digits = _digit_bytes(3)
    keep = np.arange(3)[None, :] < np.arange(4)[:, None]  # (count, byte)
    text = np.where(keep[:, None, :], digits[None, :, :], np.uint8(ord(" ")))
    point = np.full((4, 1000, 1), ord("."), dtype=np.uint8)
    return np.ascontiguousarray(np.concatenate([point, text], axis=2)).reshape(-1).view(np.uint32)


_INTEGER, _FRACTION, _POINT3 = _table(keep_last=True), _table(keep_last=False), _point_table()
SPACES = np.frombuffer(b"    ", dtype=np.uint32)[0]  # a word of no character (JSON whitespace)
_MINUS_BYTE = np.uint32(ord("-"))
