"""The responses to the irregularity inputs of :mod:`wrdyn.excitations`: the paper's cases and more.

:mod:`.response` runs the exact time-domain solver over any profile and returns the extremes of
the dynamic force; :mod:`.isolated` (isolated errors, eq. 26, Table 2), :mod:`.joints` (track with
joints, eqs. 10-11, Figs. 8-9), :mod:`.random_track` (a random track realisation against the closed
form), :mod:`.measured` (a measured profile from a CSV file) and :mod:`.dipped_joint` (P1 and P2 at
a dipped joint, Jenkins et al. 1974) build the paper's and the other scenarios on it. Every public
name is re-exported here, its submodule imported on first use.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

#: Each public name and the submodule that holds it: imported on first use (PEP 562), so that
#: ``wrdyn profile`` and ``wrdyn assess`` (which need :mod:`.measured`) do not import the random
#: track's frequency-domain machinery, nor the others' modules.
_WHERE = {
    "DippedJointResult": "dipped_joint",
    "dipped_joint_response": "dipped_joint",
    "jenkins_p2": "dipped_joint",
    "ISOLATED_SHAPES": "isolated",
    "dip_history_exact": "isolated",
    "isolated_profile": "isolated",
    "isolated_response": "isolated",
    "JointSteadyState": "joints",
    "joint_angular_frequency": "joints",
    "joint_max_force_vs_h1": "joints",
    "joint_steady_state": "joints",
    "joint_transient": "joints",
    "MeasuredResponse": "measured",
    "measured_response": "measured",
    "DEFAULT_WAVELENGTH_BAND_M": "random_track",
    "RandomTrackResult": "random_track",
    "band_force_mean_square": "random_track",
    "default_wavelength_band": "random_track",
    "random_track_response": "random_track",
    "welch_psd": "random_track",
    "ProfileResponse": "response",
    "profile_response": "response",
    "relative_change_to_larger": "response",
}

if TYPE_CHECKING:  # pragma: no cover
    from .dipped_joint import DippedJointResult, dipped_joint_response, jenkins_p2
    from .isolated import ISOLATED_SHAPES, dip_history_exact, isolated_profile, isolated_response
    from .joints import (
        JointSteadyState,
        joint_angular_frequency,
        joint_max_force_vs_h1,
        joint_steady_state,
        joint_transient,
    )
    from .measured import MeasuredResponse, measured_response
    from .random_track import (
        DEFAULT_WAVELENGTH_BAND_M,
        RandomTrackResult,
        band_force_mean_square,
        default_wavelength_band,
        random_track_response,
        welch_psd,
    )
    from .response import ProfileResponse, profile_response, relative_change_to_larger


def __getattr__(name: str):
    """A re-exported name, its submodule imported the first time it is asked for."""
    if name in _WHERE:
        value = getattr(importlib.import_module(f".{_WHERE[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_WHERE))


__all__ = [
    "DEFAULT_WAVELENGTH_BAND_M",
    "ISOLATED_SHAPES",
    "band_force_mean_square",
    "default_wavelength_band",
    "dip_history_exact",
    "dipped_joint_response",
    "isolated_profile",
    "isolated_response",
    "jenkins_p2",
    "joint_angular_frequency",
    "joint_max_force_vs_h1",
    "joint_steady_state",
    "joint_transient",
    "measured_response",
    "profile_response",
    "random_track_response",
    "relative_change_to_larger",
    "welch_psd",
    "DippedJointResult",
    "JointSteadyState",
    "MeasuredResponse",
    "ProfileResponse",
    "RandomTrackResult",
]
