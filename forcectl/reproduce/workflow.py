"""Run the findings' studies as one series, then judge each finding on what ran.

Every point of every chosen study is loaded, overridden and compiled before anything runs
(bad input is one line, nothing written). All runs go through one executor, so the
workers stay busy across studies; each study then gets an ordinary sweep folder
(``<study>/``: runs, sweep.json, sweep.csv, report.md, overlays). The friction of the
``identify`` run is fitted to its log and compared with the simulator's true friction;
the stability finding is analytical and writes ``stability/``.
"""

from __future__ import annotations

import datetime as dt
import re
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from forcectl.analyze.document import write_stability
from forcectl.analyze.workflow import given_loop, judge
from forcectl.check.friction import identification_metrics
from forcectl.errors import ForcectlError, SpecError
from forcectl.recording.reader import RunLog, read_log
from forcectl.reproduce.evidence import Evidence, Finding, Outcome, Study
from forcectl.reproduce.findings import FINDINGS
from forcectl.run.outcome import EXIT_FAULT
from forcectl.run.session import new_run_dir
from forcectl.series.document import flatten, write_sweep
from forcectl.series.executors import ExecutorChoice
from forcectl.series.plan import Axis, Point, SweepPlan, check_points
from forcectl.series.plant import check_plant_name, load_on_plant, plant_of
from forcectl.series.progress import SweepProgress
from forcectl.series.runs import RunReport, RunRequest
from forcectl.series.spec import DEFAULT_FIGURES, DEFAULT_METRICS
from forcectl.series.sweep import EXIT_CODES, run_series
from forcectl.stack import compile_task

TASKS = Path(__file__).resolve().parents[2] / "tasks"
"""The shipped tasks, in the checkout forcectl was installed from."""
ROBOTS = TASKS.parent / "robots"
IDENTIFY_TRUTH = "baxter_friction.yaml"
IDENTIFY_EXCITED = 0.015


@dataclass
class FindingResult:
    finding: Finding
    outcome: Outcome | None
    """None when it was not judged: its runs did not all complete, or the plant cannot
    run them (``beyond_plant``)."""
    problem: str = ""
    beyond_plant: str = ""
    """Why it is not judged when its studies need what the plant does not do yet (the
    compiler's refusal, short; ``problem`` has it whole, with the point): not a fault of
    the reproduction."""


@dataclass
class Reproduction:
    out_dir: Path
    status: str
    exit_code: int
    results: list[FindingResult]
    reports: list[RunReport]
    wall_time: float
    quick: bool
    plant: str | None = None
    """``--plant``: the studies' tasks on this plant; None: the tasks' own."""


def select(only: Sequence[str]) -> list[Finding]:
    names = [f.name for f in FINDINGS]
    unknown = [n for n in only if n not in names]
    if unknown:
        raise ForcectlError(
            f"--only: unknown finding {', '.join(map(repr, unknown))}; valid: {', '.join(names)}"
        )
    return [f for f in FINDINGS if not only or f.name in only]


def study_plan(study: Study, quick: bool, plant: str | None = None) -> SweepPlan:
    task = TASKS / study.task
    if not task.is_file():
        raise ForcectlError(f"the shipped task {task} is missing (is this a checkout?)")
    fixed = (*study.fixed, *(study.quick if quick else ()))
    axes = tuple(
        Axis(key, values, labels, f"{study.name}: {key}") for key, values, labels in study.axes
    )
    return SweepPlan(
        study.name,
        task,
        fixed,
        axes,
        study.mode,
        DEFAULT_METRICS,
        DEFAULT_FIGURES,
        None,
        tuple(f"{study.name}: fixed[{i}]" for i in range(len(fixed))),
        plant=plant,
    )


def study_points(plan: SweepPlan) -> list[Point]:
    if not plan.axes:
        return [Point("run", {}, plan.fixed, ())]
    return plan.points()


@dataclass(frozen=True)
class Refusal:
    """A point of a study that its plant does not run: the compiler's ``SpecError``."""

    point: str
    """``study/label``"""
    plant: str
    message: str
    """The refusal without the task file's line (``field: why: what to do``)."""

    @property
    def why(self) -> str:
        """The refusal's reason alone: ``waviness is not built on the MuJoCo plant yet``."""
        _, _, reason = self.message.partition(": ")
        return re.split(r" \(|: ", reason or self.message, maxsplit=1)[0]

    def __str__(self) -> str:
        return f"{self.point} on the {self.plant} plant: {self.message}"


def beyond(plan: SweepPlan, points: Sequence[Point]) -> Refusal | None:
    """The first of ``points`` that ``plan``'s plant refuses (what it does not do yet,
    from the compiler's own refusal), None when it runs them all."""
    for point in points:
        try:
            compile_task(load_on_plant(plan.task, point.overrides, plan.plant))
        except SpecError as exc:
            message = re.sub(r"^\S+:\d+: ", "", str(exc))  # the task file's line, not the point's
            return Refusal(f"{plan.name}/{point.label}", str(plan.plant), message)
    return None


def reproduce(
    findings: Sequence[Finding],
    quick: bool,
    executor: ExecutorChoice,
    results: Path,
    progress: SweepProgress | None = None,
    plant: str | None = None,
) -> Reproduction:
    """Run ``findings`` (``select``; ``quick``: their CI-sized studies) on ``executor`` into
    ``results/reproduction-<UTC time>/`` and judge each. ``plant`` (``--plant``): every
    study on that plant; a finding whose studies need what it does not do yet is not run,
    and not judged, saying why (``beyond``)."""
    start = time.perf_counter()
    started = dt.datetime.now(dt.UTC).isoformat(timespec="seconds")
    check_plant_name(plant)
    lacking: dict[str, Refusal] = {}
    plans: dict[str, SweepPlan] = {}
    points: dict[str, list[Point]] = {}
    for finding in findings:
        mine = {s.name: study_plan(s, quick, plant) for s in finding.studies}
        for name, plan in mine.items():
            points[name] = study_points(plan)
            check_points(replace(plan, plant=None), points[name])  # bad input: one line
        refused = (beyond(p, points[n]) for n, p in mine.items() if plant is not None)
        why = next((w for w in refused if w is not None), None)
        if why is not None:
            lacking[finding.name] = why
        else:
            plans.update(mine)
    tasks = sorted({plan.task for plan in plans.values()})
    with executor.open() as ready:
        out_dir = new_run_dir(results, "reproduction")
        requests = [
            RunRequest(
                f"{name}/{p.label}",
                plans[name].task,
                p.overrides,
                out_dir / name / "runs" / p.folder,
                plant,
            )
            for name in plans
            for p in points[name]
        ]
        got, status = run_series(ready, requests, progress, len(requests))
    by_study: dict[str, dict[str, RunReport]] = {name: {} for name in plans}
    for report in got:
        name, label = report.label.split("/", 1)
        by_study[name][label] = report
    header = {
        "forcectl": "reproduce",
        "executor": executor.record(ready),
        "started": started,
        "plant": plant,
        "plants": sorted({plant_of(load_on_plant(t, (), plant)) for t in tasks}),
    }
    metrics: dict[str, dict[str, dict[str, Any]]] = {}
    for name, plan in plans.items():
        reports = by_study[name]
        metrics[name] = {
            label: {**flatten(r.metrics), "outcome.status": r.status}
            for label, r in reports.items()
        }
        if plan.axes:
            (out_dir / name).mkdir(exist_ok=True)
            write_sweep(
                out_dir / name,
                plan,
                points[name],
                reports,
                status,
                {**header, "name": name, "plan": None},
            )
    if "identify" in plans and "run" in by_study["identify"]:
        report = by_study["identify"]["run"]
        if report.status == "completed":
            try:
                ident = identification_metrics(
                    report.out_dir / "log.mcap",
                    ROBOTS / IDENTIFY_TRUTH,
                    IDENTIFY_EXCITED,
                    out_dir / "identify" / "identification",
                )
            except ForcectlError:  # the finding then says the identification is missing
                ident = {}
            metrics["identify"]["run"].update(flatten({"identification": ident}))

    def logs(study: str, label: str) -> RunLog:
        return read_log(by_study[study][label].out_dir / "log.mcap")

    evidence = Evidence(metrics, logs)
    out: list[FindingResult] = []
    for finding in findings:
        if finding.name in lacking:
            why = lacking[finding.name]
            out.append(FindingResult(finding, None, str(why), beyond_plant=why.why))
            continue
        if finding.name == "stability":
            (out_dir / "stability").mkdir()
            write_stability(
                [judge(given_loop(25.0, 1.0, 0.004, 1000.0))],
                out_dir / "stability",
                "the thesis' example, G = 25, R = 1",
            )
        missing = [
            f"{s.name}/{p.label}"
            for s in finding.studies
            for p in points[s.name]
            if not evidence.completed(s.name, p.label)
        ]
        if missing:
            out.append(FindingResult(finding, None, "did not complete: " + ", ".join(missing)))
            continue
        try:
            out.append(FindingResult(finding, finding.judge(evidence, quick)))
        except (KeyError, ValueError, IndexError) as exc:  # a run without what it needs
            out.append(FindingResult(finding, None, f"could not be judged: {exc}"))
    wall = time.perf_counter() - start
    code = EXIT_CODES[status]
    if status == "completed" and any(r.outcome is None and not r.beyond_plant for r in out):
        code = EXIT_FAULT
    from forcectl.reproduce.document import write_reproduction

    write_reproduction(out_dir, out, got, status, wall, quick, header)
    return Reproduction(out_dir, status, code, out, got, wall, quick, plant)
