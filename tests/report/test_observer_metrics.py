"""The true force beside the estimate (``sensing: observer`` only) and the solver status
counts, on synthetic logs with known answers.

Stated behaviour (``forcectl/report/metrics.py``, ``document.py``): a run whose force was
estimated gets, per force phase, the true force's peak and steady mean, its steady error
against the reference, and the estimate − truth RMS and max; an ideal run's force metrics
do not change. Every phase and the run count their solves per status, every status
named. The report's phase table has the true-force columns for observer runs only.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from forcectl.recording.reader import RunLog
from forcectl.report.metrics import run_metrics, status_counts, true_force_metrics
from forcectl.report.run_report import OBSERVER_HEADER, PHASE_HEADER, phase_table

DT = 2.0**-8
"""Sample period [s], exact in binary."""


def test_true_force_metrics_of_a_known_gap() -> None:
    """Truth 3 N throughout; the estimate reads 0.1 N high in the first second (the
    transient) and 0.01 N low after it: RMS and max of the gap, steady truth exact."""
    t = 5.0 + DT * np.arange(3 * 256 + 1)  # 3 s from a phase start at 5 s
    true = np.full_like(t, 3.0)
    true[10] = 3.5  # a true peak the estimate misses
    transient = t - 5.0 < 1.0
    estimate = np.where(transient, 3.1, 2.99)
    m = true_force_metrics(t, estimate, true, np.full_like(t, 3.0))
    assert m["true_peak"] == 3.5
    assert m["true_steady_mean"] == 3.0
    assert m["true_steady_mean_abs_error"] == 0.0
    gap = estimate - true
    assert m["estimate_error_rms"] == pytest.approx(math.sqrt(np.mean(gap**2)), rel=1e-12)
    assert m["estimate_error_max"] == pytest.approx(0.4, rel=1e-12)  # 3.1 − 3.5 at sample 10


def test_no_reference_no_true_error() -> None:
    """Force bounds only: no reference to measure the true force's error against."""
    t = DT * np.arange(512)
    f = np.full_like(t, 1.0)
    m = true_force_metrics(t, f, f, np.full_like(t, np.nan))
    assert "true_steady_mean_abs_error" not in m
    assert m["estimate_error_max"] == 0.0


def test_status_counts_name_every_status() -> None:
    assert status_counts(["optimal", "optimal", "failed"]) == {
        "optimal": 2,
        "hierarchy_not_honoured": 0,
        "failed": 1,
    }


def synthetic_log(mode: str) -> RunLog:
    """A wipe of 2 s after a 1 s approach: truth 3 N, the estimate 0.05 N above it."""
    t = DT * np.arange(3 * 256)
    phase = np.where(t < 1.0, "approach", "wipe")
    force, tool, solver = [], [], []
    for ti, ph in zip(t, phase, strict=True):
        wipe = ph == "wipe"
        force.append(
            {
                "t": ti, "phase": ph, "measured": 3.05 if wipe else 0.0,
                "true": 3.0 if wipe else 0.0, "reference": 3.0 if wipe else None,
                "lower": 1.0 if wipe else None, "upper": 5.0 if wipe else None,
            }
        )  # fmt: skip
        tool.append({"t": ti, "phase": ph, "path_error": 1e-6})
        status = "hierarchy_not_honoured" if ti == 0.0 else "optimal"
        times = {f"{k}_time": 1e-4 for k in ("cycle", "model", "constraints", "solve")}
        solver.append({"t": ti, "phase": ph, "status": status, **times})
    config = {"resolved": json.dumps({"sensing": {"mode": mode}})}
    return RunLog({"/force": force, "/tool": tool, "/solver": solver}, {"config": config})


def test_observer_runs_get_the_true_force_and_ideal_runs_do_not() -> None:
    ideal = run_metrics(synthetic_log("ideal"))
    observer = run_metrics(synthetic_log("observer"))
    added = {
        "true_peak",
        "true_steady_mean",
        "true_steady_mean_abs_error",
        "estimate_error_rms",
        "estimate_error_max",
    }
    wipe_ideal = ideal["phases"]["wipe"]["force"]
    wipe_observer = observer["phases"]["wipe"]["force"]
    assert set(wipe_observer) - set(wipe_ideal) == added
    assert not added & set(wipe_ideal)
    assert {k: wipe_observer[k] for k in wipe_ideal} == wipe_ideal  # the estimate's: same
    assert wipe_observer["true_steady_mean"] == 3.0
    assert wipe_observer["estimate_error_rms"] == pytest.approx(0.05, rel=1e-12)
    assert wipe_observer["steady_mean"] == pytest.approx(3.05, rel=1e-12)
    # statuses per phase and in all
    assert observer["phases"]["approach"]["solver_status"]["hierarchy_not_honoured"] == 1
    assert observer["phases"]["wipe"]["solver_status"] == {
        "optimal": 512,
        "hierarchy_not_honoured": 0,
        "failed": 0,
    }
    assert observer["solver_status"]["optimal"] == 3 * 256 - 1
    # the report's phase table: the true force's columns for the observer run only
    header, rows = phase_table(ideal)
    assert header == PHASE_HEADER and all(len(r) == len(PHASE_HEADER) for r in rows)
    header, rows = phase_table(observer)
    assert len(header) == len(PHASE_HEADER + OBSERVER_HEADER)
    assert header[len(PHASE_HEADER) :] == OBSERVER_HEADER
    # the estimate's columns say they are the estimate's
    assert [h for h in header[: len(PHASE_HEADER)] if h.startswith("est.")] == [
        "est. steady f [N]",
        "est. steady |e| [N]",
        "est. e RMS [N]",
        "est. f peak [N]",
    ]
    wipe_row = rows[1]
    assert wipe_row[len(PHASE_HEADER) :] == ["3", "0", "0.05", "0.05"]
    assert rows[0][len(PHASE_HEADER) :] == ["–"] * 4  # the approach has no force target


def test_a_phase_without_force_rows_peaks_at_its_true_contact() -> None:
    """Outside the force phases no row uses the estimate: a phantom estimate (friction the
    observer reads as force, surface out of reach) is not a contact; ``contact_peak``
    covers every phase, the approach's true contact too."""
    log = synthetic_log("observer")
    for row in log.messages["/force"]:
        if row["phase"] == "approach":
            row["measured"], row["true"] = 6.5, 0.0  # estimate only
    log.messages["/force"][100]["true"] = 4.0  # a true touch in the approach
    summary = run_metrics(log)
    assert summary["phases"]["approach"]["force_peak"] == 4.0
    assert summary["contact_peak"] == 4.0  # above the wipe's 3.05
