"""What a run tells a progress display: each phase's share done, then the report stage."""

from __future__ import annotations

import pytest

from forcectl.api import load, run
from forcectl.run.outcome import RunProgress
from tests.locations import TASKS


@pytest.mark.slow
def test_a_run_reports_how_far_each_phase_is_and_then_the_report(tmp_path):
    seen: list[RunProgress] = []
    task = load(TASKS / "wipe_circle.yaml", ["phases.wipe.path.circle.turns=0.05"])
    run(task, results=tmp_path, progress=seen.append)
    assert seen[-1].stage == "writing the report" and seen[-1].fraction == 1.0
    simulating = [p for p in seen if p.stage == "simulating"]
    assert [p.phase_index for p in simulating] == sorted(p.phase_index for p in simulating)
    assert {p.phase for p in simulating} == {"home", "approach", "wipe", "retract"}
    for name in ("home", "wipe", "retract"):
        shares = [p.fraction for p in simulating if p.phase == name]
        assert all(f is not None and 0.0 <= f <= 1.0 for f in shares), name
        assert shares == sorted(shares), name  # never backwards
    # the joint move's share follows its planned duration: it ends near 1
    home = [p.fraction for p in simulating if p.phase == "home"]
    assert home[-1] > 0.8
    times = [p.t for p in simulating]
    assert times == sorted(times)
