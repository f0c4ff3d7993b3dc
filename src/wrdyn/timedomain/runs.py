"""A speed that varies along a section, run by run: each run of one speed solved by the one-speed
solver (:func:`wrdyn.timedomain.hold.simulate_hold`), its end state the next run's start.

The route of :func:`wrdyn.timedomain.grid.varying_grid_response` for a section of one speed (the
one-speed solver's numbers, bit for bit, and the one-speed route's low-pass,
:func:`wrdyn.timedomain.grid.lowpass_force`) and for a model without a safe modal form (the
low-pass run by run, its analog state carried: the one place that imports scipy.signal, for
``lfilter``); otherwise the time-varying recursion of :mod:`wrdyn.timedomain.varying` gives the
same numbers to rounding at a fraction of the cost (~1 ms per run here).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ..excitations.reconstruct import PolyInput
from .butterworth import analog_prototype, controllable_form, poly_from_roots
from .grid import LOWPASS_HZ, LOWPASS_ORDER, lowpass, lowpass_force, speed_runs
from .hold import simulate_hold
from .peaks import MAX_CANDIDATES, _margin
from .statespace import StateSpace

__all__ = ["RUNS_FOR_RECURSION", "RunsResponse", "runs_grid_response"]

#: From this many runs of one speed on, the time-varying recursion is used (one run: the
#: one-speed solver itself).
RUNS_FOR_RECURSION = 2


@lru_cache(maxsize=1)
def _prototype() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The analog Butterworth low-pass of :data:`LOWPASS_ORDER` at 1 rad/s, ``(A, B, c)``: the
    realisation of ``scipy.signal.zpk2ss(*butter(LOWPASS_ORDER, 1.0, analog=True, output="zpk"))``."""
    _, poles, gain = analog_prototype(LOWPASS_ORDER)
    A, B, C, _ = controllable_form(np.array([gain]), poly_from_roots(poles))
    return A, B[:, 0], C[0]


@lru_cache(maxsize=4096)
def _bilinear(dt: float):
    """The low-pass of :func:`_lowpass_run` at ``dt`` [s], in modal form (cached per step)."""
    An, Bn, cn = _prototype()
    w = 2.0 / dt * math.tan(math.pi * LOWPASS_HZ * dt)  # prewarped: the digital cut-off is 20 Hz
    A, B, a = w * An, w * Bn, dt / 2.0
    n = A.shape[0]
    Minv = np.linalg.inv(np.eye(n) - a * A)
    Ad, Bd = Minv @ (np.eye(n) + a * A), dt * (Minv @ B)
    cd, dd = cn @ Minv, a * (cn @ Minv @ B)
    lam, V = np.linalg.eig(Ad)
    Vinv = np.linalg.inv(V)
    return A, B, Minv, dd, lam, V, Vinv, Vinv @ Bd, cd @ V


def _lowpass_run(u: np.ndarray, dt: float, xc: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Filter one run of samples ``u`` at step ``dt`` [s] from the analog state ``xc`` at ``u[0]``.

    The filter is the 20 Hz Butterworth prewarped at ``dt`` and discretised by the bilinear
    (trapezoidal) rule: the digital filter of :func:`lowpass` at ``1/dt``. Its state is kept as the
    state of the analog filter in time scaled by its cut-off (``x' = w (A x + B u)``), so it is
    carried across a change of ``dt``. Returns ``(y, state at u[-1])``.
    """
    import scipy.signal  # only here (several runs, A without a safe modal form): rare

    A, B, Minv, dd, lam, V, Vinv, bm, cm = _bilinear(float(dt))
    a, n = dt / 2.0, A.shape[0]
    z0 = xc - a * (A @ xc) - a * B * u[0]  # (I - a A) xc - a B u0
    p0 = Vinv @ z0
    y, uc = dd * u, u.astype(complex)
    z_end = np.zeros(n)
    tol = 1e-12 * float(np.max(np.abs(lam)))
    for i in range(n):  # one first-order recursion per real pole and per conjugate pair (2 Re)
        if lam[i].imag < -tol:
            continue
        weight = 2.0 if lam[i].imag > tol else 1.0
        p = scipy.signal.lfilter([0.0, bm[i]], [1.0, -lam[i]], uc, zi=[p0[i]])[0]
        y = y + weight * (cm[i] * p).real
        z_end += weight * (V[:, i] * p[-1]).real
    return y, Minv @ (z_end + a * B * u[-1])


class RunsResponse:
    """The exact response over consecutive runs of one speed each (the state carried across).

    ``runs`` holds ``(first computation step, HoldResponse)`` of each run; ``dt_steps`` the step
    [s] of every computation step. Samples are uniform in chainage (the same substeps per grid
    step at every speed), so sample ``k`` is at ``k`` grid-step fractions whatever the speed.
    """

    def __init__(self, runs: list, dt_steps: np.ndarray):
        self.runs, self.dt_steps = runs, dt_steps

    def sampled(self, outputs) -> tuple[np.ndarray, dict[int, np.ndarray]]:
        """``(d, y)`` at every sample: the input's time derivatives (4, N) and the ``outputs`` by index."""
        d = _joined([r.d for _, r in self.runs])
        return d, {i: _joined([r.y[i] for _, r in self.runs]) for i in outputs}

    def extreme(self, output: int, sign: float, c0: int, c1: int) -> tuple[float, int, float]:
        """:meth:`HoldResponse.extreme` over the steps ``c0 .. c1 - 1`` of all runs (earliest of equal).

        Only runs whose sampled extreme is within the candidate margin of the best sampled one
        (the rule of :meth:`HoldResponse.extreme` inside a run), at most the
        :data:`MAX_CANDIDATES` largest, are searched between samples.
        """
        spans, peaks, margin = [], [], 0.0
        for start, resp in self.runs:
            a, b = max(c0, start), min(c1, start + resp.n_samples - 1)
            if a >= b:
                continue
            y, yl = resp.y[output][a - start : b - start + 1], resp.y_left[output][a - start : b - start + 1]
            peaks.append(max(float(np.max(sign * y)), float(np.max(sign * yl))))
            spans.append((start, resp, a, b))
            margin = max(margin, _margin(resp.model, resp.dt))
        top = max(peaks)
        order = np.argsort(-np.asarray(peaks), kind="stable")[:MAX_CANDIDATES]  # the hold's cap
        best = None
        for i in sorted(order):
            (start, resp, a, b), peak = spans[i], peaks[i]
            if peak < top - margin * abs(top):
                continue
            v, k, tau = resp.extreme(output, sign, a - start, b - start)
            if best is None or sign * v > sign * best[0]:
                best = (v, start + k, tau)
        return best


def runs_grid_response(
    ss: StateSpace,
    coef: np.ndarray,
    *,
    step_m: float,
    step_speeds_m_s: np.ndarray,
    substeps: int,
    reconstruction: str,
    filtered: bool = True,
    all_outputs: bool = False,
) -> tuple[RunsResponse, int, np.ndarray, np.ndarray | None]:
    """:func:`wrdyn.timedomain.grid.varying_grid_response` run by run, on the grid steps'
    polynomials ``coef`` (S, 4) [m/m^j] and their speeds [m/s]."""
    speeds = np.asarray(step_speeds_m_s, dtype=float)
    i_dq = ss.output_index(ss.force_output)
    outputs = None if all_outputs else (i_dq,)
    m = int(substeps)
    runs, x0, dq, filt = [], "equilibrium", [], []
    xc = None
    parts = speed_runs(speeds)
    for a, b in parts:
        V = float(speeds[a])
        dt = step_m / (m * V)
        inp = PolyInput(coef[a:b], step_m, m, V)
        resp = simulate_hold(ss, dt, inp, x0=x0, outputs=outputs, continuous=reconstruction == "cubic")
        x0 = resp.states([resp.n_samples - 1])[0]
        y = resp.y[i_dq]
        runs.append((a * m, resp))
        dq.append(y[:-1])
        if filtered and len(parts) == 1:  # one speed: the one-speed route's filter (no analog state to carry)
            yf = lowpass_force(lowpass(dt), y)
            filt.append(yf[:-1])
        elif filtered:
            if xc is None:  # the filter's steady state at the first force
                An, Bn, _ = _prototype()
                xc = np.linalg.solve(An, -Bn * y[0])
            yf, xc = _lowpass_run(y, dt, xc)
            filt.append(yf[:-1])
    last = runs[-1][1].y[i_dq][-1]
    dq = np.concatenate(dq + [[last]])
    filt = np.concatenate(filt + [[yf[-1]]]) if filtered else None
    dt_steps = np.repeat(step_m / (m * speeds), m)
    return RunsResponse(runs, dt_steps), i_dq, dq, filt


def _joined(parts: list[np.ndarray]) -> np.ndarray:
    """Consecutive runs' samples joined: each run's last sample is the next one's first."""
    return np.concatenate([p[..., :-1] for p in parts] + [parts[-1][..., -1:]], axis=-1)
