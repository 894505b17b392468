"""``forcectl reproduce``: the helpers that measure the runs, the choice of findings, and a
small reproduction end to end.

Expected values are built by hand: a period-2 oscillation reverses its change every cycle,
a first-order step reaches 90 % at τ ln 10 and stays within 2 % after τ ln 50.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

from forcectl.errors import ForcectlError
from forcectl.reproduce.evidence import chatter, rise_time, settle_time
from forcectl.reproduce.findings import FINDINGS
from forcectl.reproduce.workflow import select, study_plan, study_points
from forcectl.series.plan import check_points
from tests.clirun import forcectl

FOLDER = re.compile(r"[A-Za-z0-9._=+-]+")
"""A file name a shell takes unquoted."""


def test_a_period_two_oscillation_reverses_every_cycle():
    f = 3.0 + 0.1 * (-1.0) ** np.arange(200) * np.exp(-np.arange(200) / 400)
    assert chatter(f, window=125) == 123  # 124 changes, each reversing the one before
    assert chatter(np.linspace(0, 3, 200)) == 0


def test_rise_and_settling_of_a_first_order_step():
    tau, Ts = 0.1, 0.001
    t = np.arange(0, 2, Ts)
    f = 3.0 * (1 - np.exp(-t / tau))
    assert rise_time(t, f, 3.0) == pytest.approx(tau * math.log(10), abs=Ts)
    assert settle_time(t, f, 3.0, 0.06) == pytest.approx(tau * math.log(50), abs=Ts)
    assert settle_time(t, np.full_like(t, 2.0), 3.0, 0.06) == math.inf


def test_unknown_names_list_the_valid_ones():
    with pytest.raises(ForcectlError, match="unknown finding 'nope'; valid: soth1, soth2"):
        select(["nope"])
    assert [f.name for f in select([])] == [f.name for f in FINDINGS]


@pytest.mark.parametrize("quick", [True, False], ids=["quick", "full"])
def test_every_study_point_loads_and_compiles(quick):
    """Every run the reproduction would make is a valid task (the same check it makes
    before running anything), and its folder's name is ASCII without spaces, whatever
    its label (``flat,δ1 0.03 s``)."""
    for finding in FINDINGS:
        for study in finding.studies:
            plan = study_plan(study, quick)
            points = study_points(plan)
            check_points(plan, points)
            assert all(FOLDER.fullmatch(p.folder) for p in points), [p.folder for p in points]


def test_the_cli_refuses_an_unknown_finding_and_writes_nothing(tmp_path):
    proc = forcectl("reproduce", "--only", "soth2,nope", "--results", str(tmp_path / "r"))
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "valid: soth1" in proc.stderr
    assert not (tmp_path / "r").exists()


@pytest.mark.slow
def test_a_small_reproduction_states_and_judges_its_findings(tmp_path):
    proc = forcectl(
        "reproduce",
        "--quick",
        "--only",
        "stability,stiffness",
        "--results",
        str(tmp_path),
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    (out,) = tmp_path.iterdir()
    data = json.loads((out / "reproduction.json").read_text())
    verdicts = {f["name"]: f["verdict"] for f in data["findings"]}
    assert verdicts == {"stiffness": "holds", "stability": "holds"}
    report = (out / "report.md").read_text()
    assert "Contact stiffness (Fig. 5.11–5.12): holds" in report
    for figure in ("stability/bode_S.png", "stiffness/force_time.png", "stiffness/force_s.png"):
        assert (out / figure).is_file() and f"]({figure})" in report
    assert (out / "stiffness" / "sweep.csv").is_file()
