"""The Ruckig planner: unlimited-jerk profiles, and the state Ruckig itself cannot plan."""

from __future__ import annotations

import numpy as np
import ruckig

from forcectl.run.planner import Planner

TS = 0.004
# A joint exactly on its braking curve: v²/2a = 0.0837 rad, 0.0837 rad from the target
# (logged in an identification run, where it crashed the planner).
EDGE = dict(position=-0.670289742716014, velocity=-0.7087041298764356, target=-0.754)


def test_ruckig_alone_fails_on_the_braking_edge_with_unlimited_jerk():
    otg, inp, out = ruckig.Ruckig(1, TS), ruckig.InputParameter(1), ruckig.OutputParameter(1)
    inp.current_position, inp.current_velocity = [EDGE["position"]], [EDGE["velocity"]]
    inp.current_acceleration = [0.0]
    inp.target_position, inp.target_velocity, inp.target_acceleration = (
        [EDGE["target"]],
        [0.0],
        [0.0],
    )
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [0.9], [3.0], [float("inf")]
    try:
        otg.update(inp, out)
    except ruckig.RuckigError:
        return
    raise AssertionError("Ruckig planned it: the fallback in Planner.step may be dropped")


def test_planner_brakes_from_the_edge_state_at_the_acceleration_limit():
    planner = Planner(TS, np.array([EDGE["target"]]), np.array([0.9]), np.array([3.0]))
    step = planner.step(np.array([EDGE["position"]]), np.array([EDGE["velocity"]]))
    accel = (step.velocity[0] - EDGE["velocity"]) / TS
    assert 0 < accel <= 3.0 + 1e-6  # braking (velocity is negative), within the limit
    assert abs(accel - 3.0) < 0.05  # on the braking curve: full deceleration
    # and it is unlimited-jerk again afterwards
    assert planner._inp.max_jerk == [float("inf")]
