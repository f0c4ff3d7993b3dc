"""Time-domain response of a linear wheel-track model by exact first-order-hold discretisation.

The model is a continuous linear state-space system driven by the vertical irregularity
``eta(t)`` (units: state/output units as defined by the model; ``eta`` in m, time in s)::

    x' = A x + B eta(t)
    y  = C x + D eta(t) + E eta'(t) + F eta''(t)

with ``A`` (n, n), ``B`` (n,), ``C`` (p, n), ``D`` (p,), ``E`` (p,), ``F`` (p,) (non-zero only for
a mass on a rigid contact with the irregularity).  The irregularity derivative
``eta'`` never enters the state equation (the realisation absorbs it, e.g. ``p = z' - (c/M) eta``
for the paper's eq. 3), but it may feed the outputs directly: the dynamic wheel-rail force
``dq = m_w z''`` has a term ``m_w (c/M) eta'`` because of the track damper.

Modules: :mod:`.statespace` (the model container and its realisations), :mod:`.discretise` (the
exact FOH discretisation and the propagation of its recursion), :mod:`.lti` (the sampled response,
its evaluation between samples and its extrema; how the input derivative and the initial state are
taken), :mod:`.history` (the wheel-track time history over a profile), :mod:`.filter` (the same
solver for one output, run as a linear filter in fixed memory) and :mod:`.steps` (the one time-step
rule and the one "safely diagonalisable" guard), :mod:`.hold` (the exact response to a
piecewise-cubic input: a reconstructed sampled profile) and :mod:`.grid` (a sampled profile run at
one speed: step, lead-in, low-pass; shared by ``wrdyn profile`` and ``wrdyn assess``). Every
public name of these modules is re-exported
here. :mod:`.butterworth` (the 20 Hz low-pass's design in numpy, so that the measured route does
not import scipy.signal) is used by :mod:`.grid`, :mod:`.leadin` and :mod:`.runs`, not re-exported.
"""

from __future__ import annotations

from .discretise import Discretisation, discretise, foh_blocks
from .filter import OutputFilter, OutputSummary, simulate_output, stream_output_summary
from .grid import grid_response, grid_steps, lowpass, transient_steps
from .history import TimeHistory, simulate, simulate_profile
from .hold import HoldResponse, hold_blocks, simulate_hold
from .lti import Extrema, LTIResponse, simulate_lti
from .statespace import StateSpace, as_state_space
from .steps import COND_MAX, fastest_angular_frequency, modes, slowest_decay_rate, time_step

__all__ = [
    "Discretisation",
    "Extrema",
    "LTIResponse",
    "StateSpace",
    "TimeHistory",
    "discretise",
    "as_state_space",
    "foh_blocks",
    "simulate",
    "simulate_lti",
    "simulate_profile",
    # the filter form (wrdyn.timedomain.filter)
    "OutputFilter",
    "OutputSummary",
    "simulate_output",
    "stream_output_summary",
    # the exact piecewise-cubic hold and the sampled-profile run (wrdyn.timedomain.hold, .grid)
    "HoldResponse",
    "grid_response",
    "grid_steps",
    "hold_blocks",
    "lowpass",
    "simulate_hold",
    "transient_steps",
    # the step rule and the diagonalisation guard (wrdyn.timedomain.steps)
    "COND_MAX",
    "fastest_angular_frequency",
    "modes",
    "slowest_decay_rate",
    "time_step",
]
