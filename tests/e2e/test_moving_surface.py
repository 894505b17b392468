"""Both arms in one problem: the surface moved by its holding arm, the wipe in its frame.

The expected behaviour is physical: with the relative terms the force and the path in the
moving frame are those of a still surface; with the still-frame J_Δ the same motion leaves
an error; ``hold`` keeps the surface where it was.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from forcectl.api import load, run
from tests.clirun import forcectl
from tests.locations import TASKS

TASK = TASKS / "wipe_moving_surface.yaml"
QUARTER = ["phases.wipe.path.circle.turns=0.25"]


def _surface_tilt(result) -> float:
    """The largest rotation of the holding tool from its pose at the wipe's start [deg]."""
    task = load(TASK)
    log = result.log
    Q = log.matrix("/joint_state", "position")
    wipe = np.flatnonzero(np.array(log.strings("/joint_state", "phase")) == "wipe")
    zero = np.zeros(task.model.n)
    R0 = task.model.kinematics(Q[wipe[0]], zero).pose("right")[1]
    angles = [
        np.linalg.norm(pin.log3(task.model.kinematics(Q[k], zero).pose("right")[1] @ R0.T))
        for k in wipe[::25]
    ]
    return float(np.degrees(max(angles)))


@pytest.mark.slow
def test_the_relative_terms_remove_the_error_of_a_moving_surface(tmp_path):
    moving = run(load(TASK, QUARTER), results=tmp_path / "relative")
    still = run(
        load(TASK, [*QUARTER, "phases.wipe.relative_terms=false"]), results=tmp_path / "still"
    )
    assert moving.outcome.exit_code == still.outcome.exit_code == 0
    assert 9.5 < _surface_tilt(moving) < 10.5  # the surface did tilt by ±10°
    m, s = moving.metrics["phases"]["wipe"], still.metrics["phases"]["wipe"]
    # with the relative terms: 3 N and the path as on a still surface
    assert m["force"]["steady_mean_abs_error"] < 1e-4
    assert m["path_error_max_mm"] < 0.01
    # the still-frame J_Δ: the tilt shows in the force and in the path
    assert s["force"]["steady_mean_abs_error"] > 100 * m["force"]["steady_mean_abs_error"]
    assert s["force"]["steady_mean_abs_error"] > 0.005
    assert s["path_error_max_mm"] > 0.05


@pytest.mark.slow
def test_hold_keeps_the_surface_where_it_was(tmp_path):
    result = run(
        load(TASK, [*QUARTER, "phases.wipe.stack.0=[joint_limits, hold]"]), results=tmp_path
    )
    assert result.outcome.exit_code == 0
    assert _surface_tilt(result) < 1e-3
    wipe = result.metrics["phases"]["wipe"]
    assert wipe["force"]["steady_mean_abs_error"] < 1e-6
    assert wipe["path_error_max_mm"] < 0.01


@pytest.mark.parametrize(
    "override, expected",
    [
        ("phases.wipe.arms=[left, left]", "arm 'left' is named twice"),
        ("phases.wipe.arms=[left, middle]", "no arm 'middle'"),
        ("phases.wipe.arms=[right]", "the task arm 'left' must be in the problem"),
        ("phases.wipe.arms=[left]", "'present' needs the arm that holds the surface"),
        ("phases.wipe.present.tilt_deg=90", "tilt_deg"),
        ("phases.approach.stack.0=[joint_limits, hold]", "'hold' needs the arm that holds"),
        ("scene.surface.held_by=left", "the task arm cannot also hold the surface"),
    ],
)
def test_bad_two_arm_input_is_a_located_error(override: str, expected: str):
    proc = forcectl("validate", str(TASK), "--set", override)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert expected in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr
    assert str(TASK) in proc.stderr  # located: the file (and its line)
