"""The Butterworth low-pass of the measured route, in numpy alone (no :mod:`scipy.signal` at start-up).

``import scipy.signal`` costs 2-2.5 s (it pulls in scipy.stats and parses every docstring), more
than a short ``wrdyn profile`` run computes, so the four things the route needs are built here
from the textbook formulas, in the forms of :mod:`scipy.signal` (tests/test_butterworth.py
compares them over orders 1-8 and many rates):

* :func:`analog_prototype` -- the poles of the order-``N`` Butterworth at ``wo`` [rad/s],
  ``p_m = -wo exp(i pi m / 2N)``, ``m = -N+1, -N+3, ..., N-1`` (``butter(N, wo, analog=True,
  output="zpk")``: no zeros, gain ``wo^N``);
* :func:`lowpass_sos` -- the digital low-pass at ``fs`` [Hz] as second-order sections: the
  prototype at the prewarped cut-off ``4 tan(pi Wn / 2)`` (``Wn = 2 f_c / fs``, the frequency
  axis scaled to ``fs = 2``), mapped by the bilinear transform ``z = (4 + s) / (4 - s)``, its
  ``N`` zeros at ``z = -1``, the gain ``wo^N / prod(4 - p)``; the sections ordered and paired as
  ``butter(..., output="sos")`` does (:func:`_pair_sections`);
* :func:`sections_steady_state` -- the sections' direct-form-II-transposed states for a unit
  constant input held forever (``sosfilt_zi``);
* :func:`sections_tf`, :func:`poly_from_roots` and :func:`controllable_form` -- a transfer
  function's controllable canonical realisation (``tf2ss``), from the sections (``zpk2ss(
  *sos2zpk(sos))``, the realisation of the lead-in rule) or from roots (``zpk2ss`` of the analog
  prototype, the filter of a varying speed).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "analog_prototype",
    "controllable_form",
    "lowpass_sos",
    "poly_from_roots",
    "sections_steady_state",
    "sections_tf",
]


def analog_prototype(order: int, wo: float = 1.0) -> tuple[np.ndarray, np.ndarray, float]:
    """``(zeros, poles, gain)`` of the analog Butterworth low-pass of ``order`` at ``wo`` [rad/s].

    Parameters
    ----------
    order : int
        Filter order ``N >= 1``.
    wo : float
        Cut-off angular frequency [rad/s].
    """
    n = _order(order)
    m = np.arange(-n + 1, n, 2)
    poles = float(wo) * -np.exp(1j * np.pi * m / (2 * n))
    return np.zeros(0), poles, float(wo) ** n


def lowpass_sos(order: int, cutoff_hz: float, fs_hz: float) -> np.ndarray:
    """The digital Butterworth low-pass as second-order sections ``(n, 6)`` (module docstring).

    Parameters
    ----------
    order : int
        Filter order ``N >= 1``; ``(N + 1) // 2`` sections.
    cutoff_hz : float
        Cut-off (-3 dB) frequency [Hz], ``0 < cutoff_hz < fs_hz / 2``.
    fs_hz : float
        Sampling rate [Hz].
    """
    n = _order(order)
    wn = 2.0 * float(cutoff_hz) / float(fs_hz)  # of the Nyquist frequency
    if not 0.0 < wn < 1.0:
        raise ValueError(f"cut-off {cutoff_hz:g} Hz must lie between 0 and fs/2 = {fs_hz / 2:g} Hz")
    fs2 = 4.0  # 2 fs, the frequency axis scaled to fs = 2
    warped = fs2 * np.tan(np.pi * wn / 2.0)
    _, p, gain = analog_prototype(n, warped)
    pz = (fs2 + p) / (fs2 - p)
    gain = gain * (1.0 / np.prod(fs2 - p)).real
    sos = _pair_sections(pz, n)
    sos[0, :3] *= gain
    return sos


def _pair_sections(pz: np.ndarray, order: int) -> np.ndarray:
    """Unit-gain sections of the poles ``pz`` with the zeros at ``z = -1``, in the order of
    ``zpk2sos(..., pairing="nearest")``.

    The pole nearest the unit circle goes last; each section takes its pole's conjugate (or, for
    the real pole of an odd order, a pole at 0) and the two zeros nearest its pole. An odd order
    has one zero at 0 with that pole at 0, which ends in the first section whose pole is nearer 0
    than -1 (a tie, Re p = -1/2, has measure zero).
    """
    tol = 100.0 * np.finfo(float).eps
    real = np.abs(pz.imag) <= tol * np.abs(pz)
    upper = pz[~real & (pz.imag > 0.0)]
    poles = [complex(p) for p in upper] + [complex(p.real) for p in pz[real]]
    odd = order % 2
    poles += [0j] * odd
    zeros = [-1.0] * order + [0.0] * odd
    sos = np.zeros(((order + 1) // 2, 6))
    for si in range(sos.shape[0] - 1, -1, -1):
        i = int(np.argmin([abs(1.0 - abs(p)) for p in poles]))  # the worst left
        p1 = poles.pop(i)
        if p1.imag != 0.0:
            p2 = p1.conjugate()
        else:  # the real pole of the nearest modulus (here the padding pole at 0)
            reals = [j for j, p in enumerate(poles) if p.imag == 0.0]
            p2 = poles.pop(min(reals, key=lambda j: abs(abs(poles[j]) - abs(p1))))
        z1 = zeros.pop(int(np.argmin([abs(z - p1) for z in zeros])))
        z2 = zeros.pop(int(np.argmin([abs(z - p1) for z in zeros])))
        sos[si, :3] = poly_from_roots(np.array([z1, z2])).real
        sos[si, 3:] = poly_from_roots(np.array([p1, p2])).real
    return sos


def sections_steady_state(sos: np.ndarray) -> np.ndarray:
    """States ``(n, 2)`` of the sections (direct form II transposed) in the steady state of a unit
    input: each section's output is its DC gain ``sum(b) / sum(a)`` times its input.

    Parameters
    ----------
    sos : ndarray, shape (n, 6)
        Second-order sections ``[b0, b1, b2, 1, a1, a2]`` (``a0 = 1``).
    """
    sos = np.asarray(sos, dtype=float)
    zi = np.empty((sos.shape[0], 2))
    scale = 1.0  # the section's input level
    for i, (b0, b1, b2, a0, a1, a2) in enumerate(sos):
        if a0 != 1.0:
            raise ValueError("sections must be normalised to a0 = 1")
        gain = (b0 + b1 + b2) / (a0 + a1 + a2)
        # y = b0 u + z1, z1 = b1 u - a1 y + z2, z2 = b2 u - a2 y at u = 1, y = gain
        z2 = b2 - a2 * gain
        zi[i] = scale * np.array([b1 - a1 * gain + z2, z2])
        scale *= gain
    return zi


def poly_from_roots(roots: np.ndarray) -> np.ndarray:
    """The monic polynomial with the ``roots`` (highest power first), multiplied out in order;
    real where the roots come in conjugate pairs (``numpy.poly``)."""
    roots = np.asarray(roots)
    c = np.zeros(roots.size + 1, dtype=complex)
    c[0] = 1.0
    for j, r in enumerate(roots):
        c[1 : j + 2] = c[1 : j + 2] - r * c[: j + 1]
    upper = np.sort_complex(roots[roots.imag > 0.0])
    lower = np.sort_complex(roots[roots.imag < 0.0].conj())
    return c.real.copy() if upper.size == lower.size and np.all(upper == lower) else c


def sections_tf(sos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(b, a)``: the cascade of the sections as one transfer function (highest power of ``z``
    first, ``2 n`` each, the trailing zeros of padded sections kept)."""
    b, a = np.ones(1), np.ones(1)
    for section in np.asarray(sos, dtype=float):
        b, a = np.convolve(b, section[:3]), np.convolve(a, section[3:])
    return b, a


def controllable_form(b: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(A, B, C, D)`` of ``b(s) / a(s)`` in controllable canonical form (``tf2ss``): the first
    row of ``A`` is ``-a[1:] / a[0]``, ``B = e_1``, ``C = b[1:] - b[0] a[1:]`` (``b`` padded to
    the degree of ``a``, both divided by ``a[0]``), ``D = b[0]``. Shapes (n, n), (n, 1), (1, n),
    (1, 1).
    """
    a = np.trim_zeros(np.asarray(a, dtype=float), "f")
    b = np.trim_zeros(np.asarray(b, dtype=float), "f")
    if b.size > a.size:
        raise ValueError("the transfer function must be proper (deg b <= deg a)")
    b, a = b / a[0], a / a[0]
    b = np.concatenate((np.zeros(a.size - b.size), b))
    n = a.size - 1
    A = np.zeros((n, n))
    A[0] = -a[1:]
    A[1:, :-1] = np.eye(n - 1)
    B = np.zeros((n, 1))
    B[0, 0] = 1.0
    C = (b[1:] - b[0] * a[1:])[None, :]
    return A, B, C, np.array([[b[0]]])


def _order(order: int) -> int:
    n = int(order)
    if n != order or n < 1:
        raise ValueError(f"filter order must be an integer >= 1, got {order!r}")
    return n
