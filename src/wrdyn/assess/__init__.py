"""Network assessment: the dynamic wheel force per section, vehicle and speed, in seam-free chunks.

A section is a measured profile on a uniform grid (positions ``x0 + j*step`` [m], irregularity
[m]), linear between grid points as in :class:`wrdyn.excitations.MeasuredProfile`. For one vehicle
at one speed it is run through the exact first-order-hold solver (:func:`wrdyn.timedomain.simulate_lti`)
from static equilibrium at its first value, and summarised as:

* ``max_force_N`` / ``min_force_N`` of ``dq = m_w z''`` and their positions, located between
  samples on the exact continuous response (every candidate peak, see :func:`.chunks._peak`);
* ``rms_force_N`` over the computation samples;
* ``q9985_force_N`` (and ``q0015_force_N``): the 99.85 % (0.15 %) percentile of the force
  low-pass filtered at 20 Hz, EN 14363-style. The filter is a causal 4th-order Butterworth
  (bilinear, prewarped, at the computation rate: :mod:`wrdyn.timedomain.butterworth`, the design
  of ``scipy.signal.butter``), started in its steady state for
  the first force value. Causal, so a chunk needs only the past, like the solver.

Everything is a pure function of the inputs and the chunk partition (a function of the section
and ``chunk_points`` only), so results do not depend on where the chunks run.

Modules: :mod:`.vehicles` (the vehicles), :mod:`.plan` (computation step, filter and warm-up;
chunk seams), :mod:`.chunks` (sections, the run over one chunk, peaks, chunk tasks), :mod:`.stats`
(mergeable statistics, exact percentiles), :mod:`.synthetic` (seeded sections), :mod:`.input`
(the vehicles and section files), :mod:`.cases` (a section's speeds and run plans), :mod:`.rows`
(the table rows), :mod:`.scheduler` (where the tasks run) and :mod:`.run` (whole files on a
scheduler, the library side of ``wrdyn assess``). Their public names are re-exported
here.
"""

from __future__ import annotations

from .chunks import (
    ChunkTask,
    Section,
    assess_chunk,
    assess_section,
    chunk_cores,
    chunk_tasks,
    force_history,
    lead_in_points,
)
from .input import read_sections, read_vehicles
from .plan import LOWPASS_HZ, LOWPASS_ORDER, SAMPLES_PER_PERIOD, TRANSIENT_TOL, RunPlan, run_plan
from .run import assess_files
from .scheduler import DaskScheduler, InProcessScheduler, SchedulerUnavailable, open_scheduler
from .stats import Q_HIGH, Q_LOW, Partial, SectionStats, merge_partials, tail_sizes, total_samples
from .synthetic import SyntheticSectionTask, synthetic_section
from .vehicles import PAPER_VEHICLE, Vehicle, vehicle_keys

__all__ = [
    "LOWPASS_HZ",
    "LOWPASS_ORDER",
    "vehicle_keys",
    "PAPER_VEHICLE",
    "Q_HIGH",
    "Q_LOW",
    "SAMPLES_PER_PERIOD",
    "TRANSIENT_TOL",
    "assess_chunk",
    "assess_files",
    "assess_section",
    "chunk_cores",
    "chunk_tasks",
    "force_history",
    "lead_in_points",
    "merge_partials",
    "open_scheduler",
    "read_sections",
    "read_vehicles",
    "run_plan",
    "synthetic_section",
    "tail_sizes",
    "total_samples",
    "ChunkTask",
    "DaskScheduler",
    "InProcessScheduler",
    "Partial",
    "RunPlan",
    "SchedulerUnavailable",
    "Section",
    "SectionStats",
    "SyntheticSectionTask",
    "Vehicle",
]
