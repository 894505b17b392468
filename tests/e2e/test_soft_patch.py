"""``forcectl run`` of wipe_circle with a soft patch of 300 N/m at its default place: the
disc of 2.5 cm about the circle's point opposite its start, (−0.1, 0) in the surface frame.
The circle runs 0.6 turns, in and out of the patch (s from acos(−7/8) = 0.84 π to
1.16 π). Where the tool enters, its penetration is what it was a cycle before, so the
force drops to K_patch/K_amb = 0.3 of the 3 N it held, and rises by K_amb/K_patch where it
leaves; the force loop brings it back to 3 N inside (R = K/K_patch = 3.3: a slower loop,
pole 0.964 of 4.27, but a stable one). The log's own truth says which spring the tool
pressed: its true force over its penetration is 300 N/m inside, 1000 N/m out."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from forcectl.cli import app
from forcectl.recording.reader import read_log
from tests.locations import TASKS

pytestmark = pytest.mark.slow

runner = CliRunner()
CENTRE, RADIUS, K_AMB, K_PATCH = (-0.1, 0.0), 0.025, 1000.0, 300.0
"""The default patch of wipe_circle's 5 cm circle, the surface's and the patch's K [N/m]."""


def test_the_force_dips_where_the_tool_enters_the_patch(tmp_path: Path) -> None:
    result = runner.invoke(
        app,
        [
            "run",
            str(TASKS / "wipe_circle.yaml"),
            "--results",
            str(tmp_path),
            "--no-log-process",
            "-q",
            "--set",
            "scene.soft_patch={stiffness: 300}",
            "--set",
            "phases.wipe.path.circle.turns=0.6",
        ],
    )
    assert result.exit_code == 0, result.output
    (run_dir,) = tmp_path.glob("wipe_circle-*")
    log = read_log(run_dir / "log.mcap")
    wipe = np.array([p == "wipe" for p in log.strings("/force", "phase")])
    assert log.strings("/tool", "phase") == log.strings("/force", "phase")  # cycle by cycle
    force = log.column("/force", "measured")
    position = log.matrix("/tool", "position")  # in the surface frame [m]
    rho = np.hypot(position[:, 1] - CENTRE[0], position[:, 2] - CENTRE[1])
    inside = np.flatnonzero(wipe & (rho <= RADIUS))
    assert len(inside) > 1000  # ~10 s of the wipe at ṡ_max = 0.1 rad/s
    assert np.all(np.diff(inside) == 1)  # entered once, left once
    enter, leave = inside[0], inside[-1]
    assert force[enter - 1] == pytest.approx(3.0, rel=0.01)  # held before the patch
    assert force[enter] / force[enter - 1] == pytest.approx(K_PATCH / K_AMB, rel=0.01)
    assert force[leave] == pytest.approx(3.0, rel=0.01)  # brought back inside
    assert force[leave + 1] / force[leave] == pytest.approx(K_AMB / K_PATCH, rel=0.01)
    # the truth: the spring the tool pressed on, at every cycle in contact
    true, depth = log.column("/force", "true"), log.column("/force", "penetration")
    touching = wipe & (depth > 0)
    K = true[touching] / depth[touching]
    expected = np.where(rho[touching] <= RADIUS, K_PATCH, K_AMB)
    np.testing.assert_allclose(K, expected, rtol=1e-9)
