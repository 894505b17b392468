"""A run names what made it: overrides, solver, forcectl's version and commit, and the
versions of the packages that compute it, in summary.json and report.md; read from the
log, so a report rebuilt later keeps them."""

from __future__ import annotations

import json
import subprocess
from importlib.metadata import version

import pytest

from forcectl.api import load, rebuild_report, run
from forcectl.provenance import PACKAGES, git_commit, provenance
from tests.locations import ROOT, TASKS


def test_versions_are_the_installed_ones():
    """Against the versions the imported modules report themselves (not the package
    metadata the code reads), and every recorded package is named."""
    import numpy
    import pinocchio
    import proxsuite
    import ruckig

    made = provenance()
    assert made["numpy"] == numpy.__version__
    assert made["pin"] == pinocchio.__version__
    assert made["proxsuite"] == proxsuite.__version__
    assert made["ruckig"] == ruckig.__version__
    assert set(PACKAGES) <= set(made) and made["forcectl"] == version("forcectl")


def test_the_commit_of_a_checkout_and_none_elsewhere(tmp_path):
    head = subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True
    ).stdout.strip()
    if not head:  # not a checkout (an sdist): nothing to compare
        assert git_commit() == ""
        return
    assert git_commit().removesuffix("+modified") == head
    assert git_commit(tmp_path) == ""


@pytest.mark.slow
def test_a_run_records_its_overrides_solver_and_versions(tmp_path):
    overrides = ["phases.wipe.path.circle.turns=0.02", "phases.wipe.force.reference=2.5"]
    result = run(load(TASKS / "wipe_circle.yaml", overrides), results=tmp_path, solver="hqp-daqp")
    summary = json.loads((result.out_dir / "summary.json").read_text())["provenance"]
    assert summary["overrides"] == overrides and summary["solver"] == "hqp-daqp"
    assert summary["proxsuite"] == version("proxsuite") and summary["pin"] == version("pin")
    report = (result.out_dir / "report.md").read_text()
    assert "`--set phases.wipe.force.reference=2.5`" in report
    assert f"forcectl {version('forcectl')}" in report and f"ruckig {version('ruckig')}" in report
    # rebuilt from the log alone: the same record
    (result.out_dir / "summary.json").unlink()
    assert rebuild_report(result.out_dir)["provenance"] == summary
