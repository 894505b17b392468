"""A world that cannot go on, and a stop on a physics engine, through the run.

A ``WorldFault`` (here: the MuJoCo plant's state made non-finite mid-wipe, as a
diverging simulation leaves it) ends the run as a fault, exit 3, its log, summary and
report finalised, and nothing braked (there is no state to brake). A fault of the
controller on the MuJoCo plant (the run's time limit) brakes the engine's robot to rest
and stops, though its velocities are the command's only to rounding.
"""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.api import load, run
from forcectl.run import braking as stop
from forcectl.run import worlds
from forcectl.run.outcome import EXIT_FAULT
from forcectl.stack import CompiledTask
from tests.locations import TASKS

pytest.importorskip("mujoco", reason="the MuJoCo plant needs pip install 'forcectl[mujoco]'")

SHORT = ["phases.wipe.path.circle.turns=0.02", "plant=mujoco"]


def test_a_diverged_engine_is_a_fault_finalised_and_not_braked(tmp_path, monkeypatch):
    def diverging(task: CompiledTask):
        world = worlds.mujoco_world(task)
        engine_cycle = world.drive.cycle

        def cycle_then_diverge(*args) -> None:  # the engine's steps leave it non-finite
            engine_cycle(*args)
            if world.steps == 300:  # its 301st cycle, moving home
                world.data.qvel[3] = np.inf

        world.drive.cycle = cycle_then_diverge  # type: ignore[method-assign]
        return world

    monkeypatch.setitem(worlds.WORLDS, "mujoco", diverging)
    result = run(load(TASKS / "wipe_circle.yaml", SHORT), results=tmp_path)
    assert result.outcome.exit_code == EXIT_FAULT and result.outcome.status == "failed"
    assert "the MuJoCo simulation diverged at t = 1.204 s" in result.outcome.message
    kinds = [e["kind"] for e in result.log.events]
    assert kinds[-1] == "world_fault" and "stopped" not in kinds
    assert result.metrics["outcome"]["status"] == "failed"
    assert "did not complete" in (result.out_dir / "report.md").read_text()


def test_a_stop_on_the_engine_brakes_to_rest(tmp_path):
    result = run(load(TASKS / "wipe_circle.yaml", SHORT), results=tmp_path, time_limit=0.6)
    assert result.outcome.exit_code == EXIT_FAULT
    kinds = [e["kind"] for e in result.log.events]
    assert "time_limit" in kinds and kinds[-1] == "stopped"
    qd = result.log.matrix("/joint_state", "velocity")
    assert np.abs(qd[-1]).max() <= stop.REST
    braking = len(qd) - np.flatnonzero(result.log.column("/joint_state", "t") <= 0.6)[-1]
    # Baxter stops within 0.5 s (its largest q̇_max / q̈_max), then REST_CYCLES at rest
    assert braking <= 0.5 / 0.004 + stop.REST_CYCLES + 1
