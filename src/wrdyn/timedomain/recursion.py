"""The modal form of the exact sampled recursion ``x_{k+1} = Phi x_k + G d_k``: one first-order
recursion per real mode and per conjugate pair of ``Phi`` (the pair's other half is the
conjugate), as the compiled passes run it (:func:`wrdyn.timedomain.kernel.hold_pass` and
:func:`wrdyn.timedomain.kernel_pass.statistics_pass`): one place for both routes, so they run the
same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ORDER", "ModalRecursion", "kept_modes", "modal_recursion", "modal_start"]

ORDER = 4  # the input derivatives: eta, eta', eta'', eta'''


def kept_modes(lam: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """``(indices, is a pair)`` of the modes kept (the real ones and the upper half of each
    conjugate pair), or None where a complex mode has no partner."""
    tol = 1e-12 * max(1.0, float(np.max(np.abs(lam))))
    upper, real = lam.imag > tol, np.abs(lam.imag) <= tol
    if 2 * upper.sum() + real.sum() != lam.size:
        return None
    keep = np.flatnonzero(real | upper)
    return keep, upper[keep]


@dataclass(frozen=True, eq=False)  # holds arrays: compared by identity
class ModalRecursion:
    """The modal form of the sampled recursion, as :func:`wrdyn.timedomain.kernel.hold_pass` takes
    it: one first-order recursion per real mode and conjugate pair kept (``x = Re(W q)``).

    ``weights`` (2K + O, 4): rows ``2i, 2i + 1`` mode ``i``'s input weights of the four input
    derivatives (real, imaginary), rows ``2K + o`` output ``o``'s direct weights; ``lam`` (K,) the
    modes' multipliers, ``q0`` (K,) the start, ``cw`` (O, K) the outputs' modal weights.
    """

    W: np.ndarray
    weights: np.ndarray
    lam: np.ndarray
    q0: np.ndarray
    cw: np.ndarray


def modal_recursion(G: np.ndarray, eig, kept, x0: np.ndarray, rows: np.ndarray) -> ModalRecursion:
    """The :class:`ModalRecursion` of ``x_{k+1} = Phi x_k + G d_k`` from ``x0``: ``eig`` the modes
    ``(lam, W, W^-1)`` of ``Phi``, ``kept`` :func:`kept_modes` of them, ``rows`` (O, n + 4) each
    output's row of ``C`` and its direct weights."""
    lam, W, Winv = eig
    keep, upper = kept
    Wk = W[:, keep] * np.where(upper, 2.0, 1.0)[None, :]
    gm = (Winv @ G)[keep]  # modal input weights of the four derivatives
    lam_k = np.where(upper, lam[keep], lam[keep].real + 0j)
    q0 = modal_start(Winv, kept, x0)
    n = G.shape[0]
    weights = np.empty((2 * keep.size + rows.shape[0], ORDER))
    weights[0 : 2 * keep.size : 2] = gm.real  # rows 2i, 2i+1: mode i's input, real and imaginary
    weights[1 : 2 * keep.size : 2] = np.where(upper[:, None], gm.imag, 0.0)
    weights[2 * keep.size :] = rows[:, n:]
    return ModalRecursion(Wk, weights, lam_k, q0, rows[:, :n] @ Wk)


def modal_start(Winv: np.ndarray, kept, x0: np.ndarray) -> np.ndarray:
    """The modal states of ``x0`` [state units] for the modes ``kept`` (:func:`kept_modes`):
    ``(W^-1 x0)`` of each, a real mode's imaginary part dropped (:class:`ModalRecursion`'s q0)."""
    keep, upper = kept
    q0 = (Winv @ x0)[keep]
    return np.where(upper, q0, q0.real + 0j)
