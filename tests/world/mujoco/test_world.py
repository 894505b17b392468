"""``MujocoWorld`` behind the seam: the drive ``ideal`` lands the engine on the exact
integration of the commands (2.2–2.3) at every cycle boundary, contact or not; what it
reports; and a state it cannot go on from is a ``WorldFault``."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.api import load
from forcectl.spec.plant import MujocoOptions
from forcectl.world.kinematic.plant import Plant
from forcectl.world.mujoco.drive import cycle_profile
from forcectl.world.mujoco.world import MujocoWorld, plant_model, steps_per_cycle
from forcectl.world.seam import Command, WorldFault
from tests.locations import TASKS
from tests.world.pressing import pressing


def world_of(task_name: str, options: MujocoOptions, surface=None) -> tuple[MujocoWorld, object]:
    task = load(TASKS / f"{task_name}.yaml")
    spec = task.task.spec
    plant = plant_model(task.model, surface or spec.scene.surface, spec.task_arm, options)
    q0 = task.phases[0].joint_target
    return MujocoWorld(plant, q0, task.Ts, tuple(task.model.names)), task


@pytest.mark.parametrize("n", range(2, 9))
def test_the_cycle_profile_lands_euler_steps_on_the_exact_end_state(n: int):
    """n semi-implicit Euler steps of the profile's accelerations from (q0, v0) end at the
    exact integration's (q, v) of the commanded acceleration, from any start."""
    rng = np.random.default_rng(n)
    dt, a_cmd = 1e-3, rng.normal(size=5)
    q0, v0 = rng.normal(size=5), rng.normal(size=5)
    qr, vr = rng.normal(size=5), rng.normal(size=5)  # a reference apart from the engine
    T = n * dt
    q_end, v_end = qr + vr * T + 0.5 * a_cmd * T**2, vr + a_cmd * T
    r = np.vstack([(v_end - v0) / dt - n * a_cmd, (q_end - q0 - n * dt * v0) / dt**2])
    r[1] -= n * (n + 1) / 2 * a_cmd
    q, v = q0.copy(), v0.copy()
    for a in a_cmd + cycle_profile(n) @ r:
        v = v + a * dt
        q = q + v * dt
    np.testing.assert_allclose(q, q_end, atol=1e-12)
    np.testing.assert_allclose(v, v_end, atol=1e-9)


def test_one_engine_step_a_cycle_is_refused():
    with pytest.raises(ValueError, match="2 engine steps"):
        cycle_profile(1)
    with pytest.raises(ValueError, match="2 steps or more"):
        steps_per_cycle(0.004, 0.004)
    with pytest.raises(ValueError, match="does not divide"):
        steps_per_cycle(0.004, 0.0015)
    assert steps_per_cycle(0.004, 0.0005) == 8


@pytest.mark.parametrize("timestep", [0.002, 0.001, 0.0005])
@pytest.mark.parametrize("pressing_surface", [False, True], ids=["free", "in contact"])
def test_the_engine_is_the_exact_integration_at_every_cycle(timestep, pressing_surface):
    surface = pressing("wipe_circle_panda", 1000.0, 0.003) if pressing_surface else None
    world, task = world_of("wipe_circle_panda", MujocoOptions(timestep=timestep), surface)
    plant = Plant(world.engine_state().q, task.Ts)
    joints = np.arange(task.model.n)
    worst_q = worst_qd = 0.0
    for k in range(200):  # 0.8 s of smooth accelerations, ±0.5 rad/s²
        qdd = 0.5 * np.sin(2 * np.pi * k * task.Ts + np.arange(task.model.n))
        world.apply(Command(joints, qdd))
        plant.step(joints, qdd)
        state = world.engine_state()  # the engine's own joints, not the reference reported
        worst_q = max(worst_q, np.abs(state.q - plant.q).max())
        worst_qd = max(worst_qd, np.abs(state.qd - plant.qd).max())
    assert worst_q <= 1e-12 and worst_qd <= 1e-11
    if pressing_surface:  # still in contact: the tool moved under a millimetre
        assert world.observe().contact.force > 0


def test_what_the_world_reports():
    world, task = world_of("wipe_circle_panda", MujocoOptions())
    first = world.observe()
    assert first.stamp == 0 and first.torques is None
    assert first.contact.force == 0.0  # home: 5 cm before the surface
    np.testing.assert_allclose(first.contact.normal, [0.0, 0.0, -1.0], atol=1e-12)
    assert first.truth.contact is first.contact
    np.testing.assert_array_equal(first.truth.on_tool, first.contact.on_tool)
    joints = np.arange(task.model.n)
    world.apply(Command(joints[:2], np.array([0.1, -0.1])))  # the others held
    seen = world.observe()
    assert seen.stamp == 1
    assert np.all(seen.qd[2:] == pytest.approx(0.0, abs=1e-12))
    np.testing.assert_allclose(seen.qd[:2], [0.1 * task.Ts, -0.1 * task.Ts], rtol=1e-9)
    # observations are copies: the next step does not change what was reported
    kept = seen.q.copy()
    world.apply(Command(joints, np.ones(task.model.n)))
    np.testing.assert_array_equal(seen.q, kept)


def test_a_non_finite_state_is_a_world_fault_and_said_once(tmp_path, monkeypatch, capfd):
    """MuJoCo resets a state it finds bad; the world says so as its fault, one line, and
    the engine's own warning is neither printed nor left in MUJOCO_LOG.TXT here."""
    monkeypatch.chdir(tmp_path)
    world, task = world_of("wipe_circle_panda", MujocoOptions())
    world.data.qvel[0] = np.nan
    with pytest.raises(WorldFault, match=r"diverged at t = 0\.004 s: a non-finite joint state"):
        world.apply(Command(np.arange(task.model.n), np.zeros(task.model.n)))
    assert not list(tmp_path.iterdir())
    assert capfd.readouterr().out == ""


def test_a_tool_through_the_plate_is_a_world_fault():
    thickness = 0.05  # the task's default plate
    surface = pressing("wipe_circle_panda", 1000.0, thickness + 0.001)
    world, task = world_of("wipe_circle_panda", MujocoOptions(), surface)
    with pytest.raises(WorldFault, match=r"through the surface .* 51.0 mm deep, beyond .* 50 mm"):
        world.apply(Command(np.arange(task.model.n), np.zeros(task.model.n)))
