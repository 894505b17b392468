"""``stiffness: estimate`` with ``delta1: auto`` on wipe_circle, run as a user runs it.

What must hold (issue 28), each against the log's own truth (the true force over the
true penetration, 5.6) or the loop's analysis (4.27): the estimate ends within 5 % of
the true stiffness in steady wiping on a flat surface, starting a factor of three off; δ1
starts slow (safe for the whole declared range) and ends at the bandwidth goal's, the
thesis' 0.03 s; the force neither overshoots nor turns back; the report says what K̂ and
δ1 did; after the steps in stiffness of a soft patch's rim the estimate is back within
5 % in well under 1 s; and the estimate's bad input is a located error, exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from forcectl.recording.reader import read_log
from forcectl.report.contact_estimate import true_stiffness
from forcectl.stability.force_loop import LoopAnalysis
from tests.clirun import forcectl
from tests.locations import TASKS, line_of

pytestmark = pytest.mark.slow

WIPE = TASKS / "wipe_circle.yaml"
ESTIMATE = "{estimate: {guess: 1000, range: [50, 20000]}}"
GAINS = (
    "--set", f"phases.wipe.force.stiffness={ESTIMATE}",
    "--set", f"phases.wipe.force_bounds.stiffness={ESTIMATE}",
    "--set", "phases.wipe.force.delta1=auto",
    "--set", "phases.wipe.force_bounds.delta1=auto",
)  # fmt: skip


def run(tmp_path: Path, *sets: str) -> Path:
    result = forcectl(
        "run", str(WIPE), "--results", str(tmp_path), "-q", "--no-log-process", *GAINS, *sets,
        timeout=120,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    return next(tmp_path.iterdir())


def test_the_estimate_finds_a_stiffness_three_times_the_guess(tmp_path: Path) -> None:
    out = run(
        tmp_path,
        "--set", "scene.surface.stiffness=3000",
        "--set", "phases.wipe.path.circle.turns=0.1",
    )  # fmt: skip
    summary = json.loads((out / "summary.json").read_text())
    wipe = summary["phases"]["wipe"]
    estimate, force = wipe["stiffness_estimate"], wipe["force"]
    log = read_log(out / "log.mcap")
    truth = true_stiffness(log)
    assert np.nanmax(np.abs(truth / 3000.0 - 1)) < 1e-9  # the scene: one spring
    assert abs(estimate["final"] / 3000.0 - 1) < 0.05
    assert estimate["final_low"] <= 3000.0 <= estimate["final_high"]
    # δ1: first safe for K in [50, 20000] with K̂ = 1000 (R_min = 0.05: real poles need a
    # slow loop, 4.27), then the goal's once K̂ is known
    delta1 = log.column("/contact_estimate", "delta1")
    first = LoopAnalysis.of(delta1[0] / 0.004, 1000.0 / 20000.0)
    assert delta1[0] > 0.1 and first.real and first.stable
    assert delta1[-1] == pytest.approx(0.03, rel=1e-3)
    assert force["reversals"] == 0 and force["overshoot"] < 0.01
    report = (out / "report.md").read_text()
    assert "stiffness estimate (wipe): K̂ 3000 N/m" in report
    assert (out / "stiffness_estimate.png").stat().st_size > 10_000


def test_after_a_soft_patch_s_rims_it_is_back_within_5_percent_within_a_second(
    tmp_path: Path,
) -> None:
    """Half a turn into the 300 N/m patch and out (0.6 turns): two steps of the stiffness."""
    out = run(
        tmp_path,
        "--set", "scene.soft_patch={stiffness: 300}",
        "--set", "phases.wipe.path.circle.turns=0.6",
    )  # fmt: skip
    log = read_log(out / "log.mcap")
    wipe = np.array(log.strings("/force", "phase")) == "wipe"
    truth = true_stiffness(log)[wipe]
    K = log.column("/contact_estimate", "stiffness")
    t = log.column("/contact_estimate", "t")
    steps = np.nonzero(np.abs(np.diff(truth)) > 100)[0] + 1  # the rims, from the truth
    assert len(steps) == 2
    for k in steps:
        within = np.nonzero(np.abs(K[k:] / truth[k:] - 1) <= 0.05)[0]
        assert within.size and t[k + within[0]] - t[k] < 1.0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["phases"]["wipe"]["stiffness_estimate"]["catch_up_max"] < 1.0


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("phases.wipe.force.stiffness", "{estimate: {guess: 50, range: [100, 5000]}}",
         "guess 50 N/m lies outside range [100, 5000] N/m"),
        ("phases.wipe.force.delta1", "{auto: {bandwidth: 200}}",
         "bandwidth goal 200 Hz is at or above Nyquist"),
    ],
)  # fmt: skip
def test_a_bad_estimate_or_goal_is_a_located_error_exit_2(
    tmp_path: Path, key: str, value: str, message: str
) -> None:
    sets = ["--set", f"{key}={value}"]
    if key.endswith("delta1"):
        sets += ["--set", "phases.wipe.force.stiffness=estimate"]
    result = forcectl("run", str(WIPE), "--results", str(tmp_path), "-q", *sets)
    assert result.returncode == 2
    line = line_of(WIPE, "force: {reference: 3")
    assert f"wipe_circle.yaml:{line}:" in result.stderr and message in result.stderr
    assert not any(tmp_path.iterdir())  # nothing written
