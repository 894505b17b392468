"""A compiled task serves several runs (``compare solvers TASK.yaml`` runs one per backend):
nothing of one run leaks into the next, with the stateful pieces of ch. 6 and ch. 8 on."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.api import load, run
from tests.locations import TASKS

SHORT = "phases.wipe.path.circle.turns=0.05"
CH8 = [
    SHORT,
    "scene.orientation_error.z_deg=-10",
    "phases.wipe.force.delta1=0.5",
    "phases.wipe.force_bounds.delta1=0.5",
    "phases.wipe.stack.4=[{dynamic_velocity_limit: {}}, {path_tracking: {}}]",
]


@pytest.mark.slow
@pytest.mark.parametrize(
    ("task", "overrides"),
    [("wipe_circle_sensorless", [SHORT]), ("wipe_circle", CH8)],
    ids=["observer", "orientation-error-and-dynamic-limit"],
)
def test_two_runs_of_one_compiled_task_are_identical(task, overrides, tmp_path) -> None:
    compiled = load(TASKS / f"{task}.yaml", overrides)
    first, second = (run(compiled, results=tmp_path) for _ in range(2))
    assert first.outcome.status == second.outcome.status == "completed"
    for topic, key in (("/force", "measured"), ("/force", "true"), ("/path", "sd")):
        np.testing.assert_array_equal(first.log.column(topic, key), second.log.column(topic, key))


@pytest.mark.slow
def test_the_dynamic_limit_slows_the_path_where_the_force_is_off(tmp_path) -> None:
    """(8.1): with a surface orientation error the force is off along the circle, and the
    limit lowers ṡ below the ṡ_max that the plain stack reaches: the same path takes longer."""

    def wipe_speed(overrides: list[str]) -> tuple[np.ndarray, float]:
        result = run(load(TASKS / "wipe_circle.yaml", overrides), results=tmp_path)
        log = result.log
        wipe = np.array(log.strings("/path", "phase")) == "wipe"
        return log.column("/path", "sd")[wipe], result.metrics["phases"]["wipe"]["duration"]

    limited, t_limited = wipe_speed(CH8)
    plain, t_plain = wipe_speed(CH8[:-1])
    assert limited.mean() < 0.9 * plain.mean()
    assert t_limited > t_plain
