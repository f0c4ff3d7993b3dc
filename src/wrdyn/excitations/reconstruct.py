"""How a sampled profile is read between its samples: the stated reconstruction.

A measured profile is known at grid points only; the solver needs it everywhere. Two
reconstructions are offered, and every output states which one was used:

* ``"cubic"`` (default): the not-a-knot cubic spline through the grid values. It is C2, so the
  model's force (which has a direct ``eta'`` term) is continuous. Convergence evidence (tests in
  ``tests/test_reconstruction.py``): the paper's Table 2 dip (9 mm x 9 m) sampled at 0.1 m gives
  the analytic maximum force within 1 %, at 0.05 m within 0.5 %, at 100 and 200 km/h.
* ``"linear"``: straight lines between grid points. Its slope jumps at every grid point, and so
  does the force; at 0.1 m it misses the Table 2 maximum by about 1 % at 100 km/h.

Each grid step carries one polynomial ``eta(u) = c0 + c1 u + c2 u^2 + c3 u^3`` in the offset
``u`` [m] from its left grid point; :func:`hold_samples` turns these into the time derivatives the
exact piecewise-cubic solver (:mod:`wrdyn.timedomain.hold`) takes at each computation sample.

The spline is global, but the influence of a value decays as ``(2 - sqrt 3)^k`` over ``k`` grid
steps, so a slice with :data:`SPLINE_MARGIN` extra grid points each side gives the spline of the
whole section to rounding (what a chunk of a long section uses).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "DEFAULT_RECONSTRUCTION",
    "PolyInput",
    "RECONSTRUCTIONS",
    "SPLINE_MARGIN",
    "check_reconstruction",
    "hold_samples",
    "segment_polynomials",
]

RECONSTRUCTIONS = ("cubic", "linear")
DEFAULT_RECONSTRUCTION = "cubic"
#: Extra grid points each side of a slice: (2 - sqrt 3)^32 = 5e-19 of a value's influence.
SPLINE_MARGIN = 32


def check_reconstruction(kind: str) -> str:
    """``kind`` if it is one of :data:`RECONSTRUCTIONS`, else one ValueError naming them."""
    if kind not in RECONSTRUCTIONS:
        raise ValueError(f"reconstruction must be one of {', '.join(RECONSTRUCTIONS)}, got {kind!r}")
    return kind


def segment_polynomials(values: np.ndarray, step: float, kind: str) -> np.ndarray:
    """Coefficients ``(c0, c1, c2, c3)`` of every grid step, shape ``(n - 1, 4)``.

    Parameters
    ----------
    values : ndarray, shape (n,)
        Irregularity at uniform grid points [m], n >= 2.
    step : float
        Grid step [m].
    kind : {"cubic", "linear"}
        The reconstruction (module docstring); with fewer than 4 points the cubic is the linear.

    Returns
    -------
    ndarray, shape (n - 1, 4)
        ``c_j`` in m / m^j: ``eta(u) = sum_j c_j u^j`` for ``0 <= u <= step``.
    """
    v = np.asarray(values, dtype=float)
    if check_reconstruction(kind) == "linear" or v.size < 4:
        coef = np.zeros((v.size - 1, 4))
        coef[:, 0] = v[:-1]
        coef[:, 1] = np.diff(v) / step
        return coef
    # the compiled pass (numba, imported only when a spline is built: the CLI parser imports this
    # module): the tridiagonal solve as LAPACK's dgtsv eliminates it, then the coefficients
    from ..timedomain.kernel import cubic_coefficients

    return cubic_coefficients(np.ascontiguousarray(v), float(step))


def hold_samples(coef: np.ndarray, step: float, substeps: int, speed_m_s: float) -> np.ndarray:
    """Time derivatives ``(eta, eta', eta'', eta''')`` at every computation sample, shape (4, N).

    Each grid step is cut into ``substeps`` equal parts (``N = substeps * s + 1``); sample ``k``
    holds the derivatives of the polynomial of the step it lies in (right limits at grid points),
    the last sample those of the last step at its end. Units: m, m/s, m/s^2, m/s^3
    (``d/dt = V d/dx``).

    Parameters
    ----------
    coef : ndarray, shape (s, 4)
        :func:`segment_polynomials` of ``s`` grid steps.
    step : float
        Grid step [m].
    substeps : int
        Computation samples per grid step, >= 1.
    speed_m_s : float
        V [m/s].
    """
    s, m, V = coef.shape[0], int(substeps), float(speed_m_s)
    u = (step / m) * np.arange(m)[None, :]
    c0, c1, c2, c3 = (coef[:, j : j + 1] for j in range(4))
    out = np.empty((4, s * m + 1))
    out[0, :-1] = (c0 + u * (c1 + u * (c2 + u * c3))).ravel()
    out[1, :-1] = (V * (c1 + u * (2.0 * c2 + 3.0 * u * c3))).ravel()
    out[2, :-1] = ((V * V) * (2.0 * c2 + 6.0 * u * c3)).ravel()
    out[3, :-1] = np.repeat((V * V * V) * 6.0 * coef[:, 3], m)
    a0, a1, a2, a3 = coef[-1]
    out[:, -1] = (
        a0 + step * (a1 + step * (a2 + step * a3)),
        V * (a1 + step * (2.0 * a2 + 3.0 * step * a3)),
        V * V * (2.0 * a2 + 6.0 * step * a3),
        V * V * V * 6.0 * a3,
    )
    return out


#: ``p! / (p - r)!``: the factor of ``u^(p-r)`` in the ``r``-th derivative of ``u^p``.
_FALLING = tuple(tuple(math.factorial(p) / math.factorial(p - r) for r in range(p + 1)) for p in range(4))


class PolyInput:
    """The piecewise-cubic input of :func:`hold_samples`, without materialising it per sample.

    The solver needs weighted sums ``sum_r w_r d_r`` of the four derivatives at every sample (the
    modal input, the direct output terms): on each grid step that is the step's coefficients
    times one (4 x substeps) matrix, so one matrix product gives them all; single samples
    (``at``) are evaluated where the peaks are sought. The same numbers as :func:`hold_samples`
    up to rounding.

    Parameters
    ----------
    coef : ndarray, shape (s, 4)
        :func:`segment_polynomials` of ``s`` grid steps.
    step : float
        Grid step [m].
    substeps : int
        Computation samples per grid step.
    speed_m_s : float
        V [m/s].
    """

    def __init__(self, coef: np.ndarray, step: float, substeps: int, speed_m_s: float):
        self.coef = np.ascontiguousarray(coef, dtype=float)
        self.step, self.m, self.V = float(step), int(substeps), float(speed_m_s)
        self.n = self.coef.shape[0] * self.m + 1

    def _kernel(self, w: np.ndarray, u: np.ndarray) -> np.ndarray:
        """``K[p, j] = sum_r w_r V^r p!/(p-r)! u_j^(p-r)``: shape (4, len(u))."""
        # a few dozen products: in Python floats (IEEE doubles, the same operations in the same
        # order as numpy's elementwise ones), far cheaper than numpy calls on arrays of 1-5 points
        V, w = self.V, [float(c) for c in w]
        c = [[w[r] * V**r * _FALLING[p][r] for r in range(p + 1)] for p in range(4)]
        rows: list[list[float]] = [[], [], [], []]
        for x in u.tolist():
            powers = (1.0, x, x * x, x * x * x)
            for p in range(4):
                acc = 0.0
                for r in range(p + 1):
                    acc += c[p][r] * powers[p - r]
                rows[p].append(acc)
        return np.array(rows)

    def combine(self, w: np.ndarray) -> np.ndarray:
        """``sum_r w_r d_r`` at every sample, shape (N,) (``w`` real, shape (4,))."""
        w = np.asarray(w, dtype=float)
        u = (self.step / self.m) * np.arange(self.m)
        out = np.empty(self.n)
        np.matmul(self.coef, self._kernel(w, u), out=out[:-1].reshape(-1, self.m))
        out[-1] = self.coef[-1] @ self._kernel(w, np.array([self.step]))[:, 0]
        return out

    def kernel_form(self, weights: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(coef, kernels (R, 4, m), last step's coef, last kernels (R, 4))``: the sums
        ``weights[r] . d`` at every sample as :func:`wrdyn.timedomain.kernel.hold_pass` takes them
        (``weights`` real, shape (R, 4); the kernels of :meth:`combine`)."""
        u = (self.step / self.m) * np.arange(self.m)
        end = np.array([self.step])
        kern = np.stack([self._kernel(w, u) for w in weights])
        last = np.stack([self._kernel(w, end)[:, 0] for w in weights])
        return self.coef, kern, self.coef[-1].copy(), last

    def at(self, k: np.ndarray) -> np.ndarray:
        """The derivatives at the samples ``k``, shape (4, len(k)) (one compiled loop:
        :func:`wrdyn.timedomain.kernel.derivatives_at`, the operations of :func:`hold_samples`)."""
        from ..timedomain.kernel import derivatives_at  # numba: where an exact response is evaluated

        k = np.ascontiguousarray(k, dtype=np.int64).reshape(-1)
        return derivatives_at(self.coef, k, self.m, self.step, self.V)

    def jumps(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(samples, jump of eta', jump of eta'')`` at the inner grid points (left minus right limit)."""
        c, h, V = self.coef, self.step, self.V
        left1 = V * (c[:-1, 1] + h * (2.0 * c[:-1, 2] + 3.0 * h * c[:-1, 3]))
        left2 = V * V * (2.0 * c[:-1, 2] + 6.0 * h * c[:-1, 3])
        k = self.m * np.arange(1, c.shape[0])
        return k, left1 - V * c[1:, 1], left2 - V * V * 2.0 * c[1:, 2]

    def full(self) -> np.ndarray:
        """All four derivatives at every sample, shape (4, N): :func:`hold_samples`."""
        return hold_samples(self.coef, self.step, self.m, self.V)
