"""Sensing options, the correction (7.16–7.20), and a sensorless wipe end to end."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from forcectl.api import load, run
from forcectl.errors import SpecError
from forcectl.estimation.sensing import correct_onto_normal
from forcectl.spec.sensing import CorrectionSpec, SensingSpec
from tests.locations import TASKS


def test_observer_options_are_refused_for_ideal_sensing():
    with pytest.raises(ValidationError, match="two_sigma, torque_noise apply to mode: observer"):
        SensingSpec(mode="ideal", two_sigma=0.01, torque_noise=0.1)
    assert SensingSpec(mode="observer", torque_noise=0.01).deadzone == "weighted"


def test_correction_rotates_the_offsets_back_onto_the_normal():
    """(7.18–7.20): f_x,corr = |[f_x, α_y f_x, α_z f_x]| (a rotation keeps the length), and
    the tangential parts lose their offsets."""
    c = CorrectionSpec(alpha_y=0.3774, alpha_z=0.3120)
    f = np.array([3.0, 1.5, 0.8])
    out = correct_onto_normal(f, c)
    assert out[0] == pytest.approx(3.0 * np.sqrt(1 + 0.3774**2 + 0.3120**2), rel=1e-12)
    np.testing.assert_allclose(out[1:], [1.5 - 0.3774 * 3.0, 0.8 - 0.3120 * 3.0])
    zero = correct_onto_normal(np.array([0.0, 0.2, -0.1]), c)
    np.testing.assert_allclose(zero, [0.0, 0.2, -0.1])


def test_a_missing_true_friction_file_is_a_located_error(tmp_path: Path):
    task = tmp_path / "t.yaml"
    text = (TASKS / "wipe_circle_sensorless.yaml").read_text()
    text = text.replace("../robots/baxter.yaml", str(TASKS.parent / "robots" / "baxter.yaml"))
    text = text.replace("mode: observer", "mode: observer\n  true_friction: nowhere.yaml")
    task.write_text(text)
    with pytest.raises(SpecError) as info:
        load(task)
    assert "true_friction" in str(info.value) and "nowhere.yaml" in str(info.value)
    assert f"{task}:" in str(info.value)


@pytest.mark.slow
def test_sensorless_wipe_holds_3_n_of_true_force(tmp_path: Path):
    """Noise-free torques and the true friction known to the observer: the force the
    controller sees is the estimate, and the true force settles on 3 N (unit static gain
    of the force loop, 4.29, with the observer's first-order lag inside it)."""
    task = load(TASKS / "wipe_circle_sensorless.yaml", ["phases.wipe.path.circle.turns=0.1"])
    result = run(task, results=tmp_path)
    assert result.outcome.status == "completed", result.outcome.message
    log = result.log
    phase = np.array(log.strings("/force", "phase"))
    t, true, seen = (log.column("/force", k) for k in ("t", "true", "measured"))
    wipe = phase == "wipe"
    steady = wipe & (t - t[wipe][0] >= 1.0)
    assert abs(true[steady].mean() - 3.0) < 0.05 * 3.0
    assert not np.array_equal(true[steady], seen[steady])  # it is an estimate
    # free motion with exact friction and no noise: no phantom force on the way home
    assert np.abs(seen[phase == "home"]).max() < 0.1
    tangential = log.matrix("/force", "tangential")
    assert np.isfinite(tangential[wipe]).all()
    effort = log.matrix("/joint_state", "effort")
    assert effort.shape[1] == 14 and np.isfinite(effort[10:]).all()
    # the report shows the estimate with the truth, and the tangential components
    assert (result.out_dir / "force_tangential.png").stat().st_size > 0
    assert "force_tangential.png" in (result.out_dir / "report.md").read_text()


def test_the_state_is_read_once_per_plant_step(tmp_path: Path):
    """A cycle that only switches phase does not step the plant: reading the torques again
    would integrate a cycle that never happened into the observer."""
    from forcectl.recording.writer import LogWriter
    from forcectl.run.loop import Runner
    from forcectl.solvers import get_solver

    task = load(TASKS / "wipe_circle_sensorless.yaml", ["phases.wipe.path.circle.turns=0.02"])
    log = LogWriter(tmp_path / "log.mcap")
    runner = Runner(task, log, get_solver(task.task.spec.solver))
    reads: list[float] = []
    inner = runner.sensing.read

    def counting(kin, seen, surface):
        reads.append(runner.t)
        return inner(kin, seen, surface)

    runner.sensing.read = counting  # type: ignore[method-assign]
    assert runner.run().status == "completed"
    log.close()
    assert len(reads) == len(set(reads))  # never twice at the same time
    assert len(reads) >= 100


def test_friction_files_must_name_the_robots_joints(tmp_path: Path):
    bad = tmp_path / "f.yaml"
    bad.write_text("joints: {left_s9: {d_p: 1, tc_p: 1, d_n: 1, tc_n: 1}}\n")
    with pytest.raises(SpecError, match=r"does not have: \['left_s9'\]"):
        load(TASKS / "wipe_circle_sensorless.yaml", [f"sensing.true_friction={bad}"])


def test_filter_and_correction_need_observer_sensing_and_explicit_offsets():
    with pytest.raises(ValidationError, match="filter apply to mode: observer"):
        SensingSpec(mode="ideal", filter=0.1)
    with pytest.raises(ValidationError, match="alpha_y"):
        CorrectionSpec()  # type: ignore[call-arg]
