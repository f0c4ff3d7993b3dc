"""The peak search's exact evaluator on given steps of a response with a modal form of ``A``
(:class:`wrdyn.timedomain.hold.HoldResponse`, and the responses that borrow its ``_local``):
the steps' states and input derivatives gathered once, the output between samples by one compiled
loop, and the whole search after its candidates by one compiled call, with the factors of the
scan's shared offsets cached per run.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .peaks import _EXACT, _ZOOMS, ZOOM_OFFSETS, _by_output_at

__all__ = ["local_evaluator"]


def local_evaluator(resp, k: np.ndarray, output: int, points: int):
    """``f(tau)``: the exact output ``output`` of ``resp`` (its ``model``, ``_modal``,
    ``inputs.at`` and ``states``) at offsets ``tau`` [s] into the steps ``k``; ``f.search`` runs
    the peak search after its candidates on those steps.

    ``tau`` is (T,) (the same offsets on every step) or (len(k), T), ``T = points``; the
    result (len(k), T).
    The states and input derivatives of the steps are gathered once, and offsets shared by
    every step have their exponential factors computed once (what the peak search repeats);
    the evaluation is one compiled loop (:func:`wrdyn.timedomain.kernel_eval.local_output`).
    """
    m, modal = resp.model, resp._modal
    k = np.asarray(k, dtype=int).reshape(-1)
    if modal is None:
        return _by_output_at(resp, k, output, points)
    from .kernel_eval import local_output  # numba: only on the routes that run it
    from .kernel_pass import search

    lam, W, Winv, beta = modal
    d = np.ascontiguousarray(resp.inputs.at(k), dtype=float)  # (4, S)
    xk = np.ascontiguousarray(resp.states(k), dtype=float)  # (S, n)
    c = np.ascontiguousarray(m.C[output], dtype=float)
    direct = np.array([m.D[output], m.E[output], m.F[output] if m.has_curvature_term else 0.0])

    def modal_output(tau: np.ndarray) -> np.ndarray:
        tau = np.asarray(tau, dtype=float)
        shared = tau.ndim == 1
        tau = np.ascontiguousarray(np.broadcast_to(tau, (k.size, tau.shape[-1])))
        return local_output(lam, W, Winv, beta, c, direct, xk, d, tau, shared)

    def search_passes(taus, sign, top, shared, part=slice(None)):
        """The peak search after its candidates on these steps (``part`` of them: a slice),
        compiled (:func:`wrdyn.timedomain.kernel_pass.search`): ``taus`` (steps, T) the scan's
        offsets (``shared``: all ``taus[0]``), ``top`` the steps' lengths [s]. Returns
        ``(value, step, offset [s])``."""
        ks = k[part].astype(np.int64)
        taus, top = _filled((ks.size, points), taus), _filled((ks.size,), np.ravel(top))
        ez0, fac0 = _scan_factors(_key(lam), _key(beta), taus[0].tobytes()) if shared else _NO_FACTORS
        args = (taus, bool(shared), top, float(sign), ZOOM_OFFSETS, _ZOOMS, _EXACT, ez0, fac0)
        x_part, d_part = np.ascontiguousarray(xk[part]), np.ascontiguousarray(d[:, part])
        v, step, t = search(lam, W, Winv, beta, c, direct, x_part, d_part, ks, *args)
        return float(v), int(step), float(t)

    modal_output.search = search_passes
    return modal_output


_NO_FACTORS = (np.empty((0, 1), dtype=complex), np.empty((0, 1, 4), dtype=complex))


def _filled(shape: tuple[int, ...], values) -> np.ndarray:
    """A new contiguous float array of ``shape`` holding ``values`` broadcast (cheaper than
    ``broadcast_to`` and a copy)."""
    out = np.empty(shape)
    out[...] = values
    return out


def _key(a: np.ndarray) -> tuple[bytes, str]:
    return a.tobytes(), a.dtype.str


@lru_cache(maxsize=256)
def _scan_factors(lam: tuple, beta: tuple, taus: bytes) -> tuple[np.ndarray, np.ndarray]:
    """The factors of the peak search's scan offsets (the same for every search of a run):
    :func:`wrdyn.timedomain.kernel_eval.shared_factors`, cached (``lam``, ``beta`` as bytes with their
    dtypes: the compiled evaluator's own)."""
    from .kernel_eval import shared_factors

    lam_a, beta_a = (np.frombuffer(b, dtype=np.dtype(t)) for b, t in (lam, beta))
    return shared_factors(lam_a, beta_a, np.frombuffer(taus))
