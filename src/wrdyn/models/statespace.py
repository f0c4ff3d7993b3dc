"""The continuous state space of a model: the one realisation every time-domain route uses.

``x' = A x + B eta``, ``y = C x + D eta + E eta' + F eta''``: built from a model's generated
``state_space`` by :meth:`wrdyn.models.Model.to_state_space`, or by hand for tests. ``eta'``
never enters the state equation (the realisation absorbs it), so a first-order hold on ``eta``
drives it exactly (:mod:`wrdyn.timedomain`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..validation import as_float_array

__all__ = ["StateSpace"]


@dataclass(frozen=True)
class StateSpace:
    """Continuous linear model ``x' = A x + B eta``, ``y = C x + D eta + E eta'``.

    Attributes
    ----------
    A : ndarray, shape (n, n)
        State matrix [1/s].
    B : ndarray, shape (n,)
        Input vector (state units per m of irregularity, per s).
    C : ndarray, shape (p, n)
        Output matrix.
    D : ndarray, shape (p,)
        Direct feed-through of ``eta`` [output unit / m].
    E : ndarray, shape (p,)
        Direct feed-through of ``eta'`` [output unit / (m/s)].
    F : ndarray, shape (p,), optional
        Direct feed-through of ``eta''`` [output unit / (m/s^2)]; zero (the default) except for a
        mass on a rigid contact with the irregularity (model ``track_mass``).
        The solver takes ``eta''`` as the central difference of the sample slopes: for a smooth
        profile second-order accurate; at a kink the exact value is a Dirac impulse, and the
        sampled one (slope jump / (2 dt)) grows as the step shrinks.
    output_names : tuple of str
        Names of the ``p`` outputs (e.g. ``("z", "dz", "dq")``).
    state_names : tuple of str
        Names of the ``n`` states (informative only).
    force_output : str
        The output that is the wheel-rail force (default ``"dq"``).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    E: np.ndarray
    output_names: tuple[str, ...] = ()
    state_names: tuple[str, ...] = ()
    F: np.ndarray | None = None
    force_output: str = "dq"

    def __post_init__(self) -> None:
        A = as_float_array(self.A, "A")
        if A.ndim != 2 or A.shape[0] != A.shape[1] or A.shape[0] == 0:
            raise ValueError(f"A must be a square (n, n) matrix, got shape {A.shape}")
        n = A.shape[0]
        B = as_float_array(self.B, "B").reshape(-1)
        if B.shape != (n,):
            raise ValueError(f"B must have {n} entries, got shape {np.shape(self.B)}")
        C = as_float_array(self.C, "C")
        if C.ndim == 1:
            C = C.reshape(1, -1)
        if C.ndim != 2 or C.shape[1] != n:
            raise ValueError(f"C must have shape (p, {n}), got {np.shape(self.C)}")
        p = C.shape[0]
        D = as_float_array(self.D, "D").reshape(-1)
        E = as_float_array(self.E, "E").reshape(-1)
        if D.shape != (p,) or E.shape != (p,):
            raise ValueError(f"D and E must have {p} entries, got {np.shape(self.D)} and {np.shape(self.E)}")
        for name, arr in (("A", A), ("B", B), ("C", C), ("D", D), ("E", E)):
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"{name} must be finite")
        names = tuple(self.output_names) or tuple(f"y{i}" for i in range(p))
        if len(names) != p:
            raise ValueError(f"output_names must have {p} entries, got {len(names)}")
        snames = tuple(self.state_names) or tuple(f"x{i}" for i in range(n))
        if len(snames) != n:
            raise ValueError(f"state_names must have {n} entries, got {len(snames)}")
        F = np.zeros(p) if self.F is None else as_float_array(self.F, "F").reshape(-1)
        if F.shape != (p,) or not np.all(np.isfinite(F)):
            raise ValueError(f"F must have {p} finite entries, got {np.shape(self.F)}")
        for key, val in (("A", A), ("B", B), ("C", C), ("D", D), ("E", E), ("F", F)):
            object.__setattr__(self, key, val)
        object.__setattr__(self, "output_names", names)
        object.__setattr__(self, "state_names", snames)

    @property
    def n_states(self) -> int:
        """Number of states ``n``."""
        return self.A.shape[0]

    @property
    def n_outputs(self) -> int:
        """Number of outputs ``p``."""
        return self.C.shape[0]

    @cached_property
    def has_curvature_term(self) -> bool:
        """Whether an output has an ``eta''`` feed-through (``F != 0``); computed once (every
        chunk of a run asks for it)."""
        return bool(np.any(self.F != 0.0))

    def to_state_space(self) -> StateSpace:
        """This system itself: a StateSpace goes wherever a model's realisation does."""
        return self

    def output_index(self, name: str) -> int:
        """Index of the output called ``name`` (ValueError if absent).

        ``"dz"``, the name the time domain has always given the wheel velocity, is accepted for
        the models' output ``"v"``.
        """
        if name == "dz" and "dz" not in self.output_names and "v" in self.output_names:
            name = "v"
        try:
            return self.output_names.index(name)
        except ValueError:
            raise ValueError(f"model has no output {name!r}; outputs are {self.output_names}") from None

    def to_scipy(self):
        """This system as :class:`scipy.signal.StateSpace` with the two inputs ``(eta, eta')``.

        ``u = [eta [m], eta' [m/s]]``, ``D`` of shape ``(p, 2)`` holding the ``D`` and ``E``
        feed-throughs. A system with an ``eta''`` term (``F != 0``) has no such form: ValueError.
        """
        import scipy.signal

        if self.has_curvature_term:
            raise ValueError("the model has an eta'' feed-through (F != 0): no (eta, eta') state space")
        B2 = np.column_stack([self.B, np.zeros_like(self.B)])
        return scipy.signal.StateSpace(self.A, B2, self.C, np.column_stack([self.D, self.E]))
