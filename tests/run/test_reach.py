"""The reach check: inverse kinematics along each path within the joint limits (run.reach).

Expected values come from elsewhere than the check: the clamped step is compared with a
least-squares solve of the free joints, the reached postures with Pinocchio's forward
kinematics, the contact point with the surface plane, and (in tests/e2e/test_faults.py)
the predicted stall point with where a real run stalls.
"""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.api import load, reach
from forcectl.model.ik import DAMPING, clamped_step
from forcectl.run import reach as rc
from forcectl.run.paths import path_from_spec
from tests.locations import TASKS

SHIPPED = sorted(TASKS.glob("*.yaml"))
RADIUS = "phases.wipe.path.circle.radius"


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_every_shipped_task_is_within_reach(path):
    assert reach(load(path)) is None


def test_a_free_step_is_damped_least_squares():
    rng = np.random.default_rng(3)
    J = rng.normal(size=(5, 7))
    e = 0.01 * rng.normal(size=5)
    q = np.zeros(7)
    step = clamped_step(J, e, q, q - 1.0, q + 1.0)
    expected = J.T @ np.linalg.solve(J @ J.T + DAMPING**2 * np.eye(5), e)
    np.testing.assert_allclose(step, expected, atol=1e-12)


def test_a_clamped_joint_stays_on_its_limit_and_the_others_take_its_share():
    rng = np.random.default_rng(4)
    J = rng.normal(size=(3, 7))
    e = np.array([0.05, -0.02, 0.03])
    q = np.zeros(7)
    free_step = np.linalg.pinv(J) @ e
    j = int(np.argmax(np.abs(free_step)))
    lo, hi = np.full(7, -1.0), np.full(7, 1.0)
    limit = 0.1 * abs(free_step[j])  # joint j can move a tenth of what it would
    lo[j], hi[j] = -limit, limit
    step = clamped_step(J, e, q, lo, hi)
    assert np.all(step >= lo - 1e-12) and np.all(step <= hi + 1e-12)
    assert abs(step[j]) == pytest.approx(limit)
    # the other six joints solve the rest: J_free d = e - J_j step_j (a 3 x 6 system)
    others = np.arange(7) != j
    np.testing.assert_allclose(J @ step, e, atol=1e-5)
    rest = np.linalg.pinv(J[:, others]) @ (e - J[:, j] * step[j])
    np.testing.assert_allclose(step[others], rest, atol=1e-5)


def test_the_approach_is_followed_up_to_the_surface_not_past_it():
    """The approach aims 1 cm past the surface but ends at contact: the posture the wipe
    starts from has the tool on the surface plane."""
    task = load(TASKS / "wipe_circle.yaml")
    home, approach = task.phases[0], task.phases[1]
    q = task.q0.copy()
    q[home.active] = home.joint_target
    assert rc._follow(task, approach, q) is None
    kin = task.model.kinematics(q, np.zeros(task.model.n))
    surface = task.surface.pose(kin)
    position, _ = task.model.tool_pose(task.task.spec.task_arm)
    assert surface.to_local(position)[0] == pytest.approx(0.0, abs=1e-4)
    assert np.all(q >= task.model.lower) and np.all(q <= task.model.upper)


def test_an_out_of_reach_circle_is_named_with_the_point_and_the_closest_posture():
    task = load(TASKS / "wipe_circle.yaml", [f"{RADIUS}=0.12"])
    found = rc.find_unreachable(task)
    assert found is not None and found.phase.name == "wipe"
    assert 0.0 < found.fraction < 1.0
    assert found.position_error > rc.POSITION_TOL
    # the point lies on the 12 cm circle in the surface's y–z plane
    assert found.point[0] == pytest.approx(0.0, abs=1e-4)
    message = reach(task)
    assert message is not None
    assert message.startswith(f"{TASKS / 'wipe_circle.yaml'}:")
    assert "phase 'wipe'" in message and " mm and " in message and "stall" in message


def test_the_reported_distance_is_that_of_the_posture_reached():
    """The closest posture is within the limits, and forward kinematics puts its tool
    the reported distance from the point."""
    task = load(TASKS / "wipe_circle.yaml", [f"{RADIUS}=0.12"])
    found = rc.find_unreachable(task)
    assert found is not None
    q = found.posture
    model = task.model
    assert np.all(q >= model.lower - 1e-12) and np.all(q <= model.upper + 1e-12)
    kin = model.kinematics(q, np.zeros(model.n))
    surface = task.surface.pose(kin)
    tool, _ = kin.pose(task.task.spec.task_arm)
    assert np.linalg.norm(surface.to_local(tool) - found.point) == pytest.approx(
        found.position_error, rel=1e-6
    )


def test_a_small_circle_is_checked_at_points_2_mm_apart():
    task = load(TASKS / "wipe_circle.yaml")
    wipe = task.phases[2]
    assert wipe.spec.path is not None
    path = path_from_spec(wipe.spec.path, np.zeros(3), np.zeros(3), np.array([1.0, 0, 0]))
    s = rc._samples(path)
    gaps = np.linalg.norm(np.diff([path.g(v) for v in s], axis=0), axis=1)
    assert np.max(gaps) <= rc.ARC_STEP + 1e-9
    assert s[0] == 0.0 and s[-1] == pytest.approx(path.s_end)
