"""The compiled passes of a varying line speed (timedomain/kernel_varying.py) against the numpy
expressions they replace, at random inputs."""

import numpy as np
import pytest

from wrdyn.timedomain.kernel_varying import filter_passes, first_order_pass, mode_passes, output_pass
from wrdyn.timedomain.varying import linear_recursion

RNG = np.random.default_rng(11)


def _poles(shape):
    return np.exp((-0.05 + 0.7j) * RNG.uniform(0.2, 1.0, shape))


def _complex(shape):
    return RNG.normal(size=shape) + 1j * RNG.normal(size=shape)


def test_the_first_order_pass_is_pythons_loop():
    K = 3000
    a, u = _poles(K), _complex(K)
    want = [0.3 - 0.2j]
    for k in range(K):
        want.append(a[k] * want[-1] + u[k])
    assert np.array_equal(first_order_pass(a, u, 0.3 - 0.2j), np.array(want))
    ar, ur = 0.9 * a.real, u.real  # real inputs: a real result, the float loop's numbers
    want = [0.5]
    for k in range(K):
        want.append(ar[k] * want[-1] + ur[k])
    got = linear_recursion(ar, ur, 0.5)
    assert got.dtype == float and np.array_equal(got, np.array(want))


@pytest.mark.parametrize("modes", [1, 3])
def test_the_mode_passes_are_the_gathered_inputs_and_their_recursions(modes):
    S, m, D = 500, 3, 7
    s = RNG.normal(size=(4, S, m))
    kern, poles, x0 = _complex((4, D, modes)), _poles((D, modes)), _complex(modes)
    inv = RNG.integers(0, D, S)
    got = mode_passes(s, kern, inv.astype(np.int64), poles, x0)
    for c in range(modes):  # the numpy route this replaced: the inputs summed over r, then the pass
        k = kern[:, inv, c]
        u = np.empty((S, m), dtype=complex)
        u.real = sum(s[r] * k[r].real[:, None] for r in range(4))
        u.imag = sum(s[r] * k[r].imag[:, None] for r in range(4))
        want = linear_recursion(np.repeat(poles[inv, c], m), u.reshape(-1), x0[c])
        assert np.array_equal(got[c], want)


def test_the_filter_passes_are_the_gathered_recursions_summed():
    K, D, M = 2000, 9, 2
    mu, nu, xi0, cm = _poles((D, M)), _complex((D, M)), _complex(M), _complex(M)
    index, total = RNG.integers(0, D, K), RNG.normal(size=K)
    want = np.zeros(K + 1)
    for c in range(M):  # Re(cm xi) in real parts: numpy's SIMD complex product rounds its own way
        xi = linear_recursion(mu[index, c], nu[index, c] * total, xi0[c])
        want += cm[c].real * xi.real - cm[c].imag * xi.imag
    assert np.array_equal(filter_passes(mu, nu, index.astype(np.int64), total, xi0, cm), want)


@pytest.mark.parametrize(("modes", "curv"), [(1, False), (1, True), (3, True)])
def test_the_output_pass_is_the_output_equation(modes, curv):
    S, m = 400, 4
    s, last = RNG.normal(size=(4, S, m)), RNG.normal(size=4)
    q, cw = _complex((modes, S * m + 1)), _complex(modes)
    V, V_last = RNG.uniform(20.0, 60.0, S), 33.0
    D, E, F = -1.3e8, 2.1e5, 0.7 if curv else 0.0
    got = output_pass(cw, q, s, last, V, V_last, D, E, F, curv)
    sd = np.concatenate((s.reshape(4, -1), last[:, None]), axis=1)
    Vs = np.append(np.repeat(V, m), V_last)
    want = (cw @ q).real + D * sd[0] + E * Vs * sd[1]
    if curv:
        want = want + F * Vs * Vs * sd[2]
    if modes == 1:  # one mode: the same operations
        assert np.array_equal(got, want)
    else:  # several: the modal sum in mode order, numpy's matmul in its own
        assert np.max(np.abs(got - want)) <= 1e-15 * np.max(np.abs(want))
