"""The lead-in rule (timedomain/leadin.py): after the lead-in, a start-up mismatch of any direction
moves the force and the filtered force by at most TRANSIENT_TOL of the mismatch's force scale.

The check is independent of the modal bound: the free response is iterated with the transition
matrix itself (``g_{k+1} = g_k M`` for both output rows), and the exact worst case over every
mismatch whose states lie within their stationary sizes (``sum_j |g_j| sigma_j``) is compared
with the tolerance; random mismatches inside that box are propagated too.
"""

from __future__ import annotations

import numpy as np
import pytest

from wrdyn.models import make_model, model_names
from wrdyn.timedomain.grid import TRANSIENT_TOL, grid_steps, lowpass, transient_steps
from wrdyn.timedomain.hold_wheels import wheel_inputs, wheel_systems
from wrdyn.timedomain.leadin import cascade


def _case(name: str, kmh: float):
    positions, systems = wheel_systems(make_model(name))
    ss = systems[0]
    _, dt = grid_steps(ss, kmh / 3.6, 0.25)
    return ss, dt, lowpass(dt), wheel_inputs(systems)


@pytest.mark.parametrize("name", model_names())
@pytest.mark.parametrize("kmh", [40.0, 160.0])
def test_the_force_error_after_the_lead_in_is_below_the_tolerance(name, kmh):
    ss, dt, sos, inputs = _case(name, kmh)
    N = transient_steps(ss, dt, sos, inputs=inputs)
    casc = cascade(ss, dt, sos, inputs)
    g = casc.rows.copy()  # the force and filtered-force rows of M^k, by iteration
    rows_at = {}
    for k in range(1, N + 1):
        g = g @ casc.M
        if k in (N // 2, N):
            rows_at[k] = g.copy()
    worst = np.abs(rows_at[N]) @ casc.sigma / casc.force_scale  # every mismatch in the box
    assert np.all(worst <= TRANSIENT_TOL)
    rng = np.random.default_rng(7)
    e0 = casc.sigma[:, None] * rng.uniform(-1.0, 1.0, (casc.sigma.size, 200))
    e0[:, :2] = casc.sigma[:, None] * np.sign(rows_at[N]).T  # the worst case of each output
    scale = casc.force_scale * np.max(np.abs(e0) / np.where(casc.sigma > 0, casc.sigma, 1.0)[:, None], axis=0)
    assert np.all(np.abs(rows_at[N] @ e0) <= TRANSIENT_TOL * scale)
    # the rule is not vacuous: half the lead-in leaves far more than the tolerance in the box
    assert np.max(np.abs(rows_at[N // 2]) @ casc.sigma / casc.force_scale) > 1e3 * TRANSIENT_TOL
    # and the bound meets the tolerance first at N
    assert casc.bound(N) <= TRANSIENT_TOL < casc.bound(N - 1)


def test_the_car_body_no_longer_sets_a_kilometre_lead_in():
    # vertical_vehicle at 120 km/h: 1248.25 m by cond(V) rho^N (states with c = 0 counted in
    # metres as newtons); the force-weighted bound gives 510 m (docs/assess.md).
    ss, dt, sos, inputs = _case("vertical_vehicle", 120.0)
    substeps, _ = grid_steps(ss, 120 / 3.6, 0.25)
    lead_m = 0.25 * -(-transient_steps(ss, dt, sos, inputs=inputs) // substeps)
    assert lead_m == 510.0


def test_an_undamped_model_is_refused():
    ss, dt, sos, _ = _case("wheel_track", 120.0)
    undamped = type(ss)(ss.A * np.array([[1.0, 1.0], [1.0, 0.0]]), ss.B, ss.C, ss.D, ss.E, ss.output_names)
    with pytest.raises(ValueError, match="does not decay"):
        transient_steps(undamped, dt, sos)
