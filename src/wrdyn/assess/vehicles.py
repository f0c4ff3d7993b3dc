"""The vehicles of an assessment: :class:`Vehicle` (a model and its parameters) and the paper's.

A vehicle is any model of :mod:`wrdyn.models` with parameter values; its keys in a vehicles file
are read from the model's ``SPEC`` (``NAME_UNIT``, e.g. ``m_w_kg``, ``k_H_N_per_m``, and ``zeta``
where the model has the damping ratio of eq. 18). A model is refused, with the reason, where a
measured profile cannot drive it: its wheel-rail force has an ``eta''`` feed-through (over a
piecewise-linear profile that is a train of impulses), or its response never decays (undamped:
the chunks of a long section could not be joined). A model with several wheels runs every wheel
at its own position (:mod:`wrdyn.timedomain.hold_wheels`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..models import DEFAULT_MODEL, Model, ModelSpec, StateSpace, get_spec, make_model
from ..timedomain.hold_wheels import wheel_systems
from ..units import damping_from_ratio, ratio_from_damping, unit_key

__all__ = ["PAPER_VEHICLE", "Vehicle", "vehicle_keys"]

#: Spellings accepted for the paper's model (the first release of assess used "wheel-track").
MODEL_ALIASES = {"wheel-track": "wheel_track"}
#: The damping ratio a vehicle has when neither it nor its damping coefficient is given (eq. 18).
DEFAULT_ZETA = 0.1


def vehicle_keys(spec: ModelSpec) -> dict[str, str]:
    """Vehicle-file key -> parameter name for one model: ``NAME_UNIT`` (``m_w_kg``, ...)."""
    return {f"{p.name}_{unit_key(p.unit)}": p.name for p in spec.parameters}


@dataclass(frozen=True)
class Vehicle:
    """A named vehicle: a model and the values of its parameters (SI).

    Parameters
    ----------
    name : str
        Label used in the output table.
    model : str
        A model name (``wrdyn models``; default the paper's ``"wheel_track"``).
    values : tuple of (str, float)
        Parameters given, by their generated names (``m_w``, ``k_H``, ...), SI; the others take
        the model's ``SPEC`` defaults, and its damping coefficient of eq. 18 (``c_t``) the ratio
        ``zeta`` below if it is not given.
    zeta : float
        Damping ratio [1] of eq. 18 used where the damping coefficient is not given (0.1).
    """

    name: str
    model: str = DEFAULT_MODEL
    values: tuple[tuple[str, float], ...] = ()
    zeta_default: float = DEFAULT_ZETA

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"vehicle name must be a non-empty string, got {self.name!r}")
        model = MODEL_ALIASES.get(self.model, self.model)
        try:
            spec = get_spec(model)
        except ValueError as exc:
            raise ValueError(f"vehicle {self.name!r}: {exc}") from None
        object.__setattr__(self, "model", model)
        unknown = [k for k, _ in self.values if k not in spec.parameter_names]
        if unknown:
            raise ValueError(
                f"vehicle {self.name!r}: model {model} has no parameter {unknown[0]!r}; "
                f"it takes {', '.join(spec.parameter_names)}"
            )
        object.__setattr__(self, "values", tuple((k, float(v)) for k, v in self.values))
        where = f"vehicle {self.name!r}"
        try:
            systems = self.wheel_systems()[1]
        except ValueError as exc:
            raise ValueError(f"{where}: {exc}") from None
        ss = systems[0]
        if any(w.F[w.output_index(w.force_output)] != 0.0 for w in systems):
            raise ValueError(
                f"{where}: model {model}'s wheel-rail force has an eta'' term (a rigid contact on a track "
                "mass): over a measured profile it is a train of impulses; use a contact spring "
                "(wheel_rail_contact)"
            )
        if np.max(np.linalg.eigvals(ss.A).real) >= 0.0:
            raise ValueError(
                f"{where}: damping must be > 0 (an undamped transient never decays, so the chunks of a "
                "section could not be joined)"
            )

    @property
    def spec(self) -> ModelSpec:
        return get_spec(self.model)

    def parameters(self) -> dict[str, float]:
        """All parameters of the model by generated name, SI (defaults and eq. 18 filled in)."""
        spec, given = get_spec(self.model), dict(self.values)
        out = {p.name: given.get(p.name, p.default) for p in spec.parameters}
        ratio = spec.damping_ratio
        if ratio is not None and ratio["damping"] not in given:
            mass, stiffness = out[ratio["mass"]], out[ratio["stiffness"]]
            out[ratio["damping"]] = float(damping_from_ratio(self.zeta_default, mass, stiffness))
        return out

    def to_model(self) -> Model:
        """The vehicle's :class:`~wrdyn.models.Model` (the one place it is built)."""
        return make_model(self.model, **self.parameters())

    def wheel_systems(self) -> tuple[np.ndarray, tuple[StateSpace, ...]]:
        """``(wheel positions [m], one single-input StateSpace per wheel)``; one wheel: ``([0], (ss,))``.

        Built once per vehicle (it builds the model, ~1 ms, and every chunk asks for it); a
        Vehicle is frozen, so equal vehicles share the result, which is read, never written.
        """
        return _wheel_systems(self)

    def state_space(self) -> StateSpace:
        """The model's state space; a model with several wheels: its first wheel's (the same ``A``
        and ``C``, which set the step, the lead-in and the resonance warning; see
        :meth:`wheel_systems` for every wheel)."""
        return self.wheel_systems()[1][0]

    @property
    def zeta(self) -> float:
        """Damping ratio c / (2 sqrt(k m)) [1] of eq. 18 (ValueError where the model has none)."""
        ratio = get_spec(self.model).damping_ratio
        if ratio is None:
            raise ValueError(f"vehicle {self.name!r}: model {self.model} has no damping ratio")
        p = self.parameters()
        return float(ratio_from_damping(p[ratio["damping"]], p[ratio["mass"]], p[ratio["stiffness"]]))


@lru_cache(maxsize=256)
def _wheel_systems(vehicle: Vehicle) -> tuple[np.ndarray, tuple[StateSpace, ...]]:
    return wheel_systems(vehicle.to_model())


PAPER_VEHICLE = Vehicle("paper")
