"""The run loop sees the world only through its seam (``forcectl.world.seam``).

A second world, written here and nowhere else, replays what a first run's log recorded:
the joint state the controller saw each cycle and the force its sensor read. Commands are
ignored: the replay moves as the recording did. If the loop read anything of the
simulator behind the seam (its plant, its scene, its torque sensors), the replayed run's
decisions would part from the first run's; through the seam alone they are the same to
the bit, cycle by cycle, phase by phase.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from forcectl.api import load
from forcectl.errors import ForcectlError
from forcectl.recording.reader import RunLog, read_log
from forcectl.recording.writer import LogWriter
from forcectl.run.loop import Runner
from forcectl.solvers import get_solver
from forcectl.stack import CompiledTask
from forcectl.world.seam import (
    Command,
    Contact,
    JointState,
    Observation,
    Truth,
    World,
)
from tests.locations import TASKS


class ReplayWorld:
    """Reports the recorded cycle ``k`` until the ``k``-th command arrives, then the next;
    the commands themselves are counted, not carried out."""

    def __init__(self, log: RunLog, Ts: float, joint_names: tuple[str, ...]) -> None:
        self.Ts = Ts
        self.joint_names = joint_names
        self.q = log.matrix("/joint_state", "position")
        self.qd = log.matrix("/joint_state", "velocity")
        self.force = log.column("/force", "true")
        self.applied: list[Command] = []

    def observe(self) -> Observation:
        k = min(len(self.applied), len(self.q) - 1)
        normal = np.array([0.0, 0.0, -1.0])
        contact = Contact(float(self.force[k]), normal)
        return Observation(k, self.q[k], self.qd[k], contact, None, Truth(contact, contact.on_tool))

    def joint_state(self) -> JointState:
        k = min(len(self.applied), len(self.q) - 1)
        return JointState(self.q[k], self.qd[k])

    def apply(self, command: Command) -> None:
        self.applied.append(Command(command.joints.copy(), command.qdd.copy()))


def run_in(task: CompiledTask, out: Path, world: World | None = None) -> RunLog:
    log = LogWriter(out)
    runner = Runner(task, log, get_solver(task.task.spec.solver), world=world)
    outcome = runner.run()
    log.close()
    assert outcome.status == "completed", outcome.message
    return read_log(out)


def test_a_replayed_world_gets_the_same_decisions_through_the_unchanged_loop(tmp_path: Path):
    task = load(TASKS / "wipe_circle.yaml", ["phases.wipe.path.circle.turns=0.05"])
    first = run_in(task, tmp_path / "first.mcap")
    world = ReplayWorld(first, task.Ts, tuple(task.model.names))
    replayed = run_in(task, tmp_path / "replayed.mcap", world)

    # the controller decided the same accelerations from the same observations...
    qdd = first.matrix("/joint_state", "acceleration")
    np.testing.assert_array_equal(replayed.matrix("/joint_state", "acceleration"), qdd)
    np.testing.assert_array_equal(
        replayed.column("/force", "measured"), first.column("/force", "measured")
    )
    np.testing.assert_array_equal(replayed.column("/path", "sdd"), first.column("/path", "sdd"))
    # ...handed each one to the world, the phase's joints only...
    assert len(world.applied) == len(qdd)
    for k in (0, len(qdd) // 2, len(qdd) - 1):
        command = world.applied[k]
        np.testing.assert_array_equal(command.qdd, qdd[k][command.joints])
        assert not np.any(np.delete(qdd[k], command.joints))
    # ...and went through the same phases at the same times
    events = [(e["t"], e["phase"], e["kind"]) for e in first.events]
    assert [(e["t"], e["phase"], e["kind"]) for e in replayed.events] == events
    assert {e[1] for e in events} == {"home", "approach", "wipe", "retract"}


def test_a_world_of_another_cycle_or_other_joints_is_refused(tmp_path: Path):
    task = load(TASKS / "wipe_circle.yaml")
    first = ReplayWorld.__new__(ReplayWorld)
    for Ts, names in ((0.001, tuple(task.model.names)), (task.Ts, ("a", "b"))):
        first.Ts, first.joint_names = Ts, names
        log = LogWriter(tmp_path / "x.mcap")
        with pytest.raises(ForcectlError, match="the world steps at"):
            Runner(task, log, get_solver("hqp"), world=first)
        log.close()
