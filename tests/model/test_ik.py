"""Inverse kinematics within the joint limits, and ``tool_pose`` phases compiled with it.

What is checked comes from forward kinematics (Pinocchio, through the model) and geometry:
the tool sits where it was asked, its z axis along the asked direction, every joint inside
its limits; a pose out of reach is a located error.
"""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.api import load, reach
from forcectl.errors import SpecError
from forcectl.model.ik import aligned_rotation, solve_tool_pose
from tests.locations import TASKS

PANDA = TASKS / "wipe_circle_panda.yaml"
UR5 = TASKS / "wipe_circle_ur5.yaml"
HOME = "phases.home={name: home, tool_pose: {position: [-0.05, 0, 0]}}"


def _rot(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


@pytest.mark.parametrize("angle", [0.0, 0.3, 1.2, np.pi - 1e-3, np.pi])
def test_aligned_rotation_is_the_smallest_turn_onto_the_direction(angle):
    current = _rot([0.2, -0.5, 1.0], 0.7)
    z = current[:, 2]
    normal = np.cross(z, [1.0, 0.0, 0.0])
    direction = _rot(normal, angle) @ z  # z turned by ``angle``
    R = aligned_rotation(current, np.array([0.0, 0.0, 1.0]), direction)
    np.testing.assert_allclose(R[:, 2], direction, atol=1e-9)
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    turn = np.arccos(np.clip((np.trace(R @ current.T) - 1) / 2, -1, 1))
    assert turn == pytest.approx(angle, abs=1e-6)


def test_a_tool_pose_is_reached_within_the_limits():
    task = load(PANDA)
    model = task.model
    kin = model.kinematics(task.q0, np.zeros(model.n))
    surface = task.surface.pose(kin)
    target = surface.position + surface.rotation @ np.array([-0.05, 0.02, 0.01])
    R = aligned_rotation(kin.arm("arm").rotation, np.array([0.0, 0.0, 1.0]), surface.rotation[:, 0])
    found = solve_tool_pose(model, "arm", task.q0, target, R)
    assert np.all(found.q >= model.lower) and np.all(found.q <= model.upper)
    position, rotation = model.kinematics(found.q, np.zeros(model.n)).pose("arm")
    np.testing.assert_allclose(position, target, atol=1e-6)
    np.testing.assert_allclose(rotation[:, 2], surface.rotation[:, 0], atol=1e-6)


def test_a_tool_pose_phase_finds_the_hand_solved_home_of_the_panda_task():
    """The shipped Panda task's home was solved by hand for "5 cm above the surface,
    perpendicular to it"; the tool pose gives a posture with the tool at the same place
    (the rotation about the tool's own z axis is free, so joint 7 may differ)."""
    by_hand, solved = load(PANDA), load(PANDA, [HOME])
    model = solved.model
    q = solved.q0.copy()
    q[solved.phases[0].active] = solved.phases[0].joint_target
    q_hand = by_hand.q0.copy()
    q_hand[by_hand.phases[0].active] = by_hand.phases[0].joint_target
    zero = np.zeros(model.n)
    p, R = model.kinematics(q, zero).pose("arm")
    p_hand, R_hand = model.kinematics(q_hand, zero).pose("arm")
    np.testing.assert_allclose(p, p_hand, atol=2e-4)
    np.testing.assert_allclose(R[:, 2], R_hand[:, 2], atol=1e-3)
    assert any("tool pose reached by arm" in note for note in solved.notes)


def test_a_pose_out_of_reach_is_a_located_error():
    far = "phases.home={name: home, tool_pose: {position: [-3.0, 0, 0]}}"
    with pytest.raises(SpecError) as info:
        load(PANDA, [far])
    message = str(info.value)
    assert "phases[0].tool_pose" in message and "no posture within the joint limits" in message
    assert "mm and" in message


def test_the_ur5_task_compiles_its_homes_and_its_paths_are_within_reach():
    task = load(UR5)
    assert [p.name for p in task.phases[:2]] == ["above", "home"]
    for phase in task.phases[:2]:
        assert phase.joint_target is not None and len(phase.active) == 6
        lo, hi = task.model.lower[phase.active], task.model.upper[phase.active]
        assert np.all(phase.joint_target >= lo) and np.all(phase.joint_target <= hi)
    assert reach(task) is None
