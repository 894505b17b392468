"""When a phase is over (§5.1): ``until`` time, contact, path_done and motion_done."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from forcectl.api import load
from forcectl.run.paths import Segment
from forcectl.run.phase import PhaseRun, enter_phase, until_text
from forcectl.run.planner import Planner
from forcectl.spec.task import UntilTime
from forcectl.stack import CompiledTask, Phase
from tests.locations import TASKS


@pytest.fixture(scope="module")
def task() -> CompiledTask:
    return load(TASKS / "wipe_circle.yaml")


def named(task: CompiledTask, name: str, **until: object) -> Phase:
    phase = next(p for p in task.phases if p.name == name)
    if until:
        return replace(phase, spec=phase.spec.model_copy(update=until))
    return phase


def run_of(phase: Phase, start: float = 2.0) -> PhaseRun:
    path = Segment.between(np.zeros(3), np.array([0.1, 0.0, 0.0])) if phase.is_path else None
    return PhaseRun(phase, start, Planner(0.004, np.zeros(1), np.ones(1), np.ones(1)), path)


REST = np.zeros(14)


def test_time_counts_from_the_phase_start(task: CompiledTask) -> None:
    run = run_of(named(task, "wipe", until=UntilTime(time=1.5)))
    assert not run.ended(3.49, REST, True, 0.0, 0.0)
    assert run.ended(3.5, REST, False, 0.0, 0.0)


def test_contact_is_the_force_passing_the_threshold(task: CompiledTask) -> None:
    run = run_of(named(task, "approach"))
    assert run.phase.until == "contact"
    assert not run.ended(5.0, REST, True, 0.5, 0.5)  # at the threshold: not yet
    assert run.ended(5.0, REST, False, 0.51, 0.5)


def test_path_done_needs_the_end_and_rest(task: CompiledTask) -> None:
    run = run_of(named(task, "retract"))
    assert not run.ended(0.0, REST, False, 0.0, 0.0)  # s = 0: not at the end
    run.sd = 0.01
    assert not run.ended(0.0, REST, True, 0.0, 0.0)  # planner done but still moving
    run.sd = 0.0
    assert run.ended(0.0, REST, True, 0.0, 0.0)
    run.s = 0.1  # passed the end at rest, even if the planner never says finished (4.67)
    assert run.ended(0.0, REST, False, 0.0, 0.0)


def test_motion_done_needs_every_joint_at_rest(task: CompiledTask) -> None:
    run = run_of(named(task, "home"))
    assert run.phase.until == "motion_done"
    qd = np.zeros(14)
    qd[13] = 2e-3
    assert not run.ended(0.0, qd, True, 0.0, 0.0)
    qd[13] = 5e-4
    assert not run.ended(0.0, qd, False, 0.0, 0.0)
    assert run.ended(0.0, qd, True, 0.0, 0.0)


def test_entering_a_path_phase_starts_at_the_tool(task: CompiledTask) -> None:
    """The path starts at the tool's position in the path frame; the planner gets the
    phase's ṡ_max; the path error rows are those the phase declares."""
    wipe = named(task, "wipe")
    q, qd = np.array(task.q0, dtype=float), np.zeros(len(task.q0))
    run = enter_phase(task, wipe, q, qd, 7.0)
    kin = task.model.kinematics(q, qd)
    surface = task.surface.pose(kin)
    assert run.path is not None and run.frame is not None
    np.testing.assert_allclose(
        run.path.g(0.0), surface.to_local(kin.arm("left").position), atol=1e-12
    )
    assert run.start_t == 7.0
    assert list(run.tracked_rows) == [1, 2]


def test_until_text() -> None:
    assert until_text(UntilTime(time=2)) == "time 2 s"
    assert until_text("contact") == "contact"
