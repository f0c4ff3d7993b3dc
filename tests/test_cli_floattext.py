"""The writer's float text (``cli/floattext.py``) is Python's ``repr``, byte for byte, between spaces."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from wrdyn.cli.floattext import WORDS, repr_words, reprs


def _mismatches(values: np.ndarray) -> list[tuple[str, str]]:
    got = reprs(values)
    want = [repr(v) for v in values.tolist()]
    return [(w, g) for w, g in zip(want, got, strict=True) if w != g]


@functools.cache
def _samples() -> dict[str, np.ndarray]:
    rng = np.random.default_rng(20261216)
    bits = rng.integers(0, 2**63 - 2**52, 30_000, dtype=np.int64).view(np.float64)  # any finite
    short = np.array(
        [
            round(v, int(d))
            for v, d in zip(rng.uniform(0, 1e4, 20_000), rng.integers(0, 8, 20_000), strict=True)
        ]
    )
    decades = 10.0 ** np.arange(-40, 20)
    near = np.concatenate([np.nextafter(decades, 0), decades, np.nextafter(decades, np.inf)])
    return {
        "any bit pattern": np.concatenate([bits, -bits]),
        "the sweep's columns": np.concatenate(
            [
                np.linspace(1, 300, 30_000),
                np.linspace(1, 300, 30_000) / 3.6,
                13.6 * np.linspace(1, 300, 5000) ** 1.7,
            ]
        ),
        "log-uniform 1e-6 .. 1e17": 10 ** rng.uniform(-6, 17, 100_000),
        # repr's exponent form below 1e-4, computed with numpy down to 1e-38 (one or two roundings)
        "log-uniform 1e-40 .. 1e-4": np.concatenate(
            [s * 10 ** rng.uniform(-40, -4, 60_000) for s in (1, -1)]
        ),
        "few digits, small": np.concatenate([short * 1e-9, -short * 1e-21, short * 1e-33]),
        "few digits": np.concatenate([short, -short]),
        "integers": rng.integers(0, 10**17, 30_000).astype(float),
        "near powers of ten": near,
        "near the ends of the exponent path": np.array(
            [f(v, t) for v in (1e-38, 1e-11, 1e-4) for f, t in ((np.nextafter, 0.0), (np.nextafter, 1.0))]
            + [1e-38, 1e-11, 1e-4, 9.999999999999999e-05, 1.0000000000000001e-11]
        ),
        "powers of two": 2.0 ** np.arange(-60, 60),
        "special": np.array(
            [0.0, -0.0, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308, 0.1, 0.5, 1e-4]
        ),
    }


@pytest.mark.parametrize("name", list(_samples()))
def test_the_text_is_repr_for_every_kind_of_value(name):
    values = _samples()[name]
    assert _mismatches(values) == []


def test_ties_and_halfway_digits_are_left_to_repr():
    """Values exactly halfway between two 16-digit decimals, and 17-digit ones: still ``repr``."""
    base = np.array([1.0000000000000002, 1.2345678901234567, 9.007199254740993e15 / 4, 0.30000000000000004])
    values = np.concatenate([np.nextafter(base, 0), base, np.nextafter(base, 2 * base)])
    assert _mismatches(values) == []


def test_words_hold_the_bytes_in_order():
    words = repr_words(np.array([-0.25, 123.0, -1234.5678, -12345.5, 1e-5]))
    assert words.shape == (5, WORDS) and words.dtype == np.uint32
    text = [bytes(row) for row in words.view(np.uint8)]
    assert [t.strip() for t in text] == [b"-0.25", b"123.0", b"-1234.5678", b"-12345.5", b"1e-05"]
    assert {t.index(b".") for t in text[:4]} == {16}  # the point in one place: columns line up
    assert all(len(t) == 4 * WORDS and b" " not in t.strip() for t in text)  # spaces only around it
