"""The measured route's own Butterworth low-pass (wrdyn.timedomain.butterworth) against
scipy.signal, orders 1-8, cut-off 20 Hz at rates from just above 40 Hz to 1 MHz.

Measured (scipy 1.17.1, this grid): the sections within 1.1e-16 of ``butter(..., output="sos")``
relative to each section's largest coefficient; the analog prototype's poles bit for bit, its
realisation within 2.2e-16 of ``zpk2ss``; the steady state within 2.3e-16 (of the terms it sums;
5.6e-15 of its own size, near the Nyquist rate) of exact rational arithmetic on the same
sections, where ``sosfilt_zi`` (a linear solve) errs by up to 7.7e-9 of its size at 1 MHz; the
sections' realisation within 3.4e-15 of ``zpk2ss(*sos2zpk(sos))`` (whose roots come from an
eigensolver) and within 5.1e-16 of the exact product of the sections.
"""

import warnings
from fractions import Fraction

import numpy as np
import pytest
import scipy.signal

from wrdyn.models import make_model, model_names
from wrdyn.timedomain import leadin
from wrdyn.timedomain.butterworth import (
    analog_prototype,
    controllable_form,
    lowpass_sos,
    poly_from_roots,
    sections_steady_state,
    sections_tf,
)
from wrdyn.timedomain.grid import LOWPASS_HZ, LOWPASS_ORDER, grid_steps, lowpass, transient_steps
from wrdyn.timedomain.hold_wheels import wheel_inputs, wheel_systems

EPS = np.finfo(float).eps
ORDERS = range(1, 9)
RATES_HZ = np.geomspace(2.0 * LOWPASS_HZ * 1.025, 1e6, 60)


def _exact_steady_state(sos):
    """``sections_steady_state`` in rational arithmetic on the same float coefficients, and the
    size of the terms it sums (the scale of a rounding error)."""
    out, terms, scale = [], 0.0, Fraction(1)
    for b0, b1, b2, a0, a1, a2 in (map(Fraction, row) for row in sos):
        gain = (b0 + b1 + b2) / (a0 + a1 + a2)
        z2 = b2 - a2 * gain
        out.append([float(scale * (b1 - a1 * gain + z2)), float(scale * z2)])
        terms = max(terms, float(abs(scale) * (abs(b1) + abs(b2) + (abs(a1) + abs(a2)) * abs(gain))))
        scale *= gain
    return np.array(out), terms


def _exact_product(polys):
    """The product of float polynomials in rational arithmetic (highest power first)."""
    c = [Fraction(1)]
    for p in polys:
        q = [Fraction(x) for x in p]
        c = [
            sum(c[i] * q[k - i] for i in range(len(c)) if 0 <= k - i < len(q))
            for k in range(len(c) + len(q) - 1)
        ]
    return np.array([float(x) for x in c])


@pytest.mark.parametrize("order", ORDERS)
def test_sections_are_scipys(order):
    for fs in RATES_HZ:
        ref = scipy.signal.butter(order, LOWPASS_HZ, fs=fs, output="sos")
        mine = lowpass_sos(order, LOWPASS_HZ, fs)
        assert mine.shape == ref.shape
        # the same order and pairing: each section within 1e-15 of its largest coefficient
        scale = np.max(np.abs(ref), axis=1, keepdims=True)
        assert np.max(np.abs(mine - ref) / scale) <= 1e-15, (order, fs)


@pytest.mark.parametrize("order", ORDERS)
def test_steady_state_is_exact_where_sosfilt_zi_is_not(order):
    for fs in RATES_HZ:
        sos = scipy.signal.butter(order, LOWPASS_HZ, fs=fs, output="sos")
        exact, terms = _exact_steady_state(sos)
        mine, ref = sections_steady_state(sos), scipy.signal.sosfilt_zi(sos)
        assert np.max(np.abs(mine - exact)) <= 4 * EPS * terms, (order, fs)
        # against scipy: within scipy's own error (its solve of (I - A^T) z = B) plus rounding
        assert np.max(np.abs(mine - ref)) <= np.max(np.abs(ref - exact)) + 4 * EPS * terms, (order, fs)


def test_steady_state_holds_a_constant_input():
    sos = lowpass(1.0 / 5000.0)
    y, _ = scipy.signal.sosfilt(sos, np.full(200, 3.0), zi=3.0 * sections_steady_state(sos))
    assert np.max(np.abs(y - 3.0)) <= 1e-13


@pytest.mark.parametrize("order", ORDERS)
def test_analog_prototype_and_its_realisation_are_scipys(order):
    z, p, k = scipy.signal.butter(order, 1.0, analog=True, output="zpk")
    mz, mp, mk = analog_prototype(order)
    assert mz.size == z.size == 0 and mk == k
    assert np.array_equal(mp, p)  # the same poles in the same order, bit for bit
    A, B, C, D = scipy.signal.zpk2ss(z, p, k)
    mA, mB, mC, mD = controllable_form(np.array([mk]), poly_from_roots(mp))
    assert np.array_equal(mB, B) and np.array_equal(mC, C) and np.array_equal(mD, D)
    assert np.max(np.abs(mA - A)) <= 1e-15 * np.max(np.abs(A))


@pytest.mark.parametrize("order", ORDERS)
def test_sections_realisation_is_scipys(order):
    skipped = 0
    for fs in RATES_HZ:
        sos = scipy.signal.butter(order, LOWPASS_HZ, fs=fs, output="sos")
        mA, mB, mC, mD = controllable_form(*sections_tf(sos))
        # exact: the companion form of the exact product of the sections
        b, a = _exact_product(sos[:, :3]), _exact_product(sos[:, 3:])
        assert np.max(np.abs(mA[0] + a[1:])) <= 2 * EPS * np.max(np.abs(a))
        assert np.max(np.abs(mC[0] - (b[1:] - b[0] * a[1:]))) <= 4 * EPS * np.max(np.abs(b)), (order, fs)
        with warnings.catch_warnings():
            warnings.simplefilter("error", scipy.signal.BadCoefficients)
            try:  # scipy drops numerator coefficients below 1e-14 (a gain that small): no reference
                A, B, C, D = scipy.signal.zpk2ss(*scipy.signal.sos2zpk(sos))
            except scipy.signal.BadCoefficients:
                skipped += 1
                continue
        assert np.array_equal(mB, B)
        for mine, ref in ((mA, A), (mC, C), (mD, D)):
            assert np.max(np.abs(mine - ref)) <= 1e-14 * np.max(np.abs(ref)), (order, fs)
    assert RATES_HZ.size - skipped >= 20  # compared at 20 rates at least (order 8: from 41 Hz to ~1 kHz)


def test_bad_arguments_name_themselves():
    with pytest.raises(ValueError, match="order"):
        lowpass_sos(0, 20.0, 1000.0)
    with pytest.raises(ValueError, match="cut-off"):
        lowpass_sos(4, 600.0, 1000.0)
    with pytest.raises(ValueError, match="proper"):
        controllable_form(np.ones(3), np.ones(2))


def _scipy_filter_ss(sos):
    """The lead-in rule's filter realisation as main computed it (scipy.signal)."""
    Af, Bf, Cf, Df = scipy.signal.zpk2ss(*scipy.signal.sos2zpk(sos))
    return Af, Bf[:, 0], Cf[0], float(Df[0, 0])


@pytest.mark.parametrize("name", model_names())
def test_lead_in_lengths_are_those_of_scipys_filter(name, monkeypatch):
    positions, systems = wheel_systems(make_model(name))
    ss, inputs = systems[0], wheel_inputs(systems)
    ours = {}
    cases = [(kmh, step) for kmh in (40.0, 120.0, 250.0) for step in (0.1, 0.25)]
    for kmh, step in cases:
        _, dt = grid_steps(ss, kmh / 3.6, step)
        ours[kmh, step] = transient_steps(ss, dt, lowpass(dt), inputs=inputs)
    monkeypatch.setattr(leadin, "_filter_ss", _scipy_filter_ss)
    for kmh, step in cases:
        _, dt = grid_steps(ss, kmh / 3.6, step)
        sos = scipy.signal.butter(LOWPASS_ORDER, LOWPASS_HZ, fs=1.0 / dt, output="sos")
        assert transient_steps(ss, dt, sos, inputs=inputs) == ours[kmh, step], (kmh, step)
