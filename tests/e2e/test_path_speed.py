"""Where ṡ can leave its limits (docs/tasks.md, *Where ṡ can leave its limits*).

A Panda wipe written as a new user wrote it: `path_limits` below `[force_bounds, clik]`.
s̈ is a variable of the CLIK rows (4.55–4.56); at the wipe's first contact the force bound
asks more than the joint limits give, that level's least-squares answer moves s, and ṡ
passes ṡ_max. With `path_limits` on the first level, beside `joint_limits`, 0 ≤ ṡ ≤ ṡ_max
holds in every phase. Both read from the log's raw `/path` columns.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from forcectl.api import load, run
from tests.locations import ROBOTS

SD_MAX = 0.02
LIMITS = f"path_limits: {{sd_max: {SD_MAX}, sdd_max: 0.1}}"


def panda_task(path_limits_first: bool) -> str:
    """The new user's task, with a 3 cm wipe; ``path_limits`` on the first level or, as
    written, on the third."""

    def stack(*levels: str) -> str:
        if path_limits_first:
            levels = (f"[joint_limits, {LIMITS}]", *levels)
        else:
            levels = ("[joint_limits]", levels[0], f"[{LIMITS}]", *levels[1:])
        return "\n".join(f"      - {level}" for level in levels)

    plain = stack("[clik]", "[path_tracking: {qp: 0.01, qv: 1}]", "[min_joint_velocity]")
    wipe = stack(
        "[force_bounds: {lower: 2, upper: 8, delta1: 0.03}, clik: {rows: [y, z, rx, ry, rz]}]",
        "[force: {reference: 5, delta1: 0.03}]",
        "[path_tracking: {qp: 0.01, qv: 1}]",
        "[min_joint_velocity]",
    )
    return f"""\
robot: {ROBOTS / "panda.yaml"}
task_arm: arm
cycle_time: 0.004
scene:
  surface: {{pose: {{position: [0.5, 0.0, 0.1], rpy_deg: [0, 90, 0]}}, stiffness: 1000}}
phases:
  - name: home
    tool_pose: {{frame: surface, position: [-0.05, -0.05, 0]}}
  - name: approach
    path: {{frame: surface, segment: {{by: [0.06, 0, 0]}}}}
    stack:
{plain}
    until: contact
    timeout: 20
  - name: wipe
    path: {{frame: surface, segment: {{by: [0, 0.03, 0]}}}}
    stack:
{wipe}
    until: path_done
"""


def path_speed(tmp_path: Path, path_limits_first: bool) -> tuple[np.ndarray, list[str]]:
    file = tmp_path / f"panda_{path_limits_first}.yaml"
    file.write_text(panda_task(path_limits_first))
    result = run(load(file), results=tmp_path)
    assert result.outcome.status == "completed"
    return result.log.column("/path", "sd"), result.log.strings("/path", "phase")


def test_the_thesis_order_lets_the_path_give_way_at_first_contact(tmp_path: Path) -> None:
    sd, phases = path_speed(tmp_path, path_limits_first=False)
    wipe = np.array([p == "wipe" for p in phases])
    assert sd[wipe].max() > 2 * SD_MAX  # the first contact moved s, past ṡ_max
    assert sd[~wipe].max() <= SD_MAX + 1e-9  # the approach, without a force row, held it


@pytest.mark.parametrize("phase", ["approach", "wipe"])
def test_path_limits_on_the_first_level_hold(tmp_path: Path, phase: str) -> None:
    sd, phases = path_speed(tmp_path, path_limits_first=True)
    in_phase = sd[np.array([p == phase for p in phases])]
    assert in_phase.size and in_phase.min() >= -1e-12 and in_phase.max() <= SD_MAX + 1e-9
