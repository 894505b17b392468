"""``forcectl sweep``: plan the points, check them all, run them, tabulate what ran.

Nothing is written until every point has loaded and compiled and the executor is ready;
then ``results/sweep-<name>-<UTC time>/`` gets ``sweep.json`` at once (the plan, so that
a sweep whose driver was killed can be resumed), a run folder per point under ``runs/``,
and at the end the tables, figures and report of every run that has a report.
``--resume`` takes the plan from ``sweep.json``, keeps every run whose summary says it
ended by itself (completed, failed, crashed), and reruns the others.
"""

from __future__ import annotations

import datetime as dt
import json
import shutil
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from forcectl.errors import ForcectlError
from forcectl.run.outcome import EXIT_FAULT, EXIT_INTERRUPTED, EXIT_OK, EXIT_TERMINATED
from forcectl.run.reach import find_unreachable
from forcectl.run.session import new_run_dir
from forcectl.series.document import write_sweep
from forcectl.series.executors import ExecutorChoice
from forcectl.series.plan import (
    Axis,
    Point,
    SweepPlan,
    check_points,
    digest,
    load_base,
    parse_grid,
    plan_from_json,
    plan_to_json,
    safe_name,
    yaml_text,
)
from forcectl.series.plant import check_plant_name
from forcectl.series.progress import SweepProgress
from forcectl.series.runs import Executor, RunReport, RunRequest, SeriesInterrupted, read_summary
from forcectl.series.spec import DEFAULT_FIGURES, DEFAULT_METRICS, is_sweep_file, plan_from_file
from forcectl.spec.yamlload import load_yaml
from forcectl.stack import CompiledTask

ENDED_BY_ITSELF = ("completed", "failed", "crashed")
"""Outcomes a resumed sweep keeps; a run stopped from outside (Ctrl-C, SIGTERM) reruns."""
EXIT_CODES = {"completed": EXIT_OK, "interrupted": EXIT_INTERRUPTED, "terminated": EXIT_TERMINATED}


@dataclass
class SweepResult:
    out_dir: Path
    status: str
    """``completed`` (every point ran), ``interrupted`` (Ctrl-C) or ``terminated``."""
    exit_code: int
    """0: every run completed; 3: a run failed, crashed or could not start; 130 / 143:
    the sweep was interrupted / terminated."""
    header: list[str]
    rows: list[list[str]]
    """The report's table of the runs."""
    notes: list[str]
    reports: list[RunReport]
    wall_time: float


def plan_sweep(
    target: Path,
    grids: Sequence[str] = (),
    zip_axes: bool = False,
    overrides: Sequence[str] = (),
    name: str | None = None,
    plant: str | None = None,
) -> SweepPlan:
    """The plan of a sweep file, or of a task file and ``--grid`` axes; ``plant``
    (``--plant``) puts every point on that plant (``series.plant``)."""
    check_plant_name(plant)
    doc = load_yaml(target)
    if is_sweep_file(doc):
        if grids or zip_axes:
            raise ForcectlError(
                f"{target} is a sweep file: it declares the axes (drop --grid/--zip)"
            )
        return replace(plan_from_file(doc, tuple(overrides), name), plant=plant)
    axes = []
    for text in grids:
        key, values = parse_grid(text)
        wheres = tuple(f"--grid {key}={yaml_text(v)}" for v in values)
        axes.append(Axis(key, values, None, f"--grid {key}", wheres))
    if len({a.key for a in axes}) < len(axes):
        raise ForcectlError("--grid: a key is given twice; list its values in one --grid")
    return SweepPlan(
        safe_name(name or target.stem),
        target,
        tuple(overrides),
        tuple(axes),
        "zip" if zip_axes else "product",
        DEFAULT_METRICS,
        DEFAULT_FIGURES,
        None,
        tuple(f"--set {o}" for o in overrides),
        plant=plant,
    )


def choose_plan(
    target: Path | None,
    grids: Sequence[str],
    zip_axes: bool,
    overrides: Sequence[str],
    name: str | None,
    resume: Path | None,
    plant: str | None = None,
) -> tuple[SweepPlan, tuple[Path, dict[str, Any]] | None]:
    """The plan of a new sweep (``plan_sweep``), or, ``resume``, the one stored in that
    folder with its state (a ``ForcectlError`` if a new sweep's inputs are given too)."""
    if resume is not None:
        given = (target, name, plant)
        if any(x is not None for x in given) or grids or zip_axes or overrides:
            raise ForcectlError(
                "--resume takes the task, axes, overrides, name and plant from the sweep it "
                "continues: drop TASK, --grid, --zip, --set, --name and --plant"
            )
        plan, stored = resume_plan(resume)
        return plan, (resume, stored)
    if target is None:
        raise ForcectlError("give a task file with --grid, a sweep file, or --resume DIR")
    return plan_sweep(target, grids, zip_axes, overrides, name, plant), None


def resume_plan(out_dir: Path) -> tuple[SweepPlan, dict[str, Any]]:
    """The plan and the stored state of the sweep in ``out_dir``."""
    path = out_dir / "sweep.json"
    try:
        stored = json.loads(path.read_text())
    except FileNotFoundError:
        raise ForcectlError(
            f"--resume {out_dir}: no sweep.json there (not a sweep folder)"
        ) from None
    except (OSError, ValueError) as exc:
        raise ForcectlError(f"--resume {out_dir}: sweep.json cannot be read ({exc})") from None
    if not isinstance(stored, dict):
        raise ForcectlError(f"{path}: not a sweep's record")
    return plan_from_json(stored.get("plan"), str(path)), stored


def run_sweep(
    plan: SweepPlan,
    executor: ExecutorChoice,
    results: Path = Path("results"),
    resume: tuple[Path, dict[str, Any]] | None = None,
    progress: SweepProgress | None = None,
    run_unreachable: bool = False,
) -> SweepResult:
    """Check every point, then run them (or, ``resume``, those left in that folder).

    A point whose path the reach check (``run.reach``) finds out of reach is not run
    but listed as ``unreachable`` with the reason, unless ``run_unreachable``."""
    start = time.perf_counter()
    check_plant_name(plan.plant)  # a resumed plan's, as its sweep.json has it
    base = load_base(plan)
    points = plan.points()
    compiled = check_points(plan, points)
    hopeless = {} if run_unreachable else _unreachable(points, compiled)
    inputs = {str(p.resolve()): digest(p) for p in (base.path, base.robot_path)}
    if resume is not None:
        _same_inputs(resume[1].get("inputs", {}), inputs)
    with executor.open() as ready:
        out_dir = resume[0] if resume is not None else new_run_dir(results, f"sweep-{plan.name}")
        header: dict[str, Any] = {
            "forcectl": "sweep",
            "name": plan.name,
            "plan": plan_to_json(plan),
            "plant": plan.plant,
            "inputs": inputs,
            "executor": executor.record(ready),
            "started": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
        }
        try:
            reports = _kept(points, out_dir, resume[1] if resume is not None else {})
            for point in points:
                if point.label in hopeless:
                    reports[point.label] = RunReport.not_run(
                        point.label,
                        out_dir / "runs" / point.folder,
                        hopeless[point.label],
                        "unreachable",
                    )
            write_sweep(out_dir, plan, points, reports, "running", header, final=False)
        except OSError as exc:
            if resume is None:
                shutil.rmtree(out_dir, ignore_errors=True)
            raise ForcectlError(f"cannot write the sweep in {out_dir}: {exc}") from None
        todo = [p for p in points if p.label not in reports]
        requests = [
            RunRequest(p.label, plan.task, p.overrides, out_dir / "runs" / p.folder, plan.plant)
            for p in todo
        ]
        got, status = run_series(ready, requests, progress, len(points), len(reports))
    reports.update({r.label: r for r in got})
    header["wall_time"] = time.perf_counter() - start
    try:
        tables = write_sweep(out_dir, plan, points, reports, status, header)
    except OSError as exc:
        raise ForcectlError(f"cannot write the sweep's tables in {out_dir}: {exc}") from None
    ordered = [reports[p.label] for p in points if p.label in reports]
    code = EXIT_CODES[status]
    if status == "completed" and any(r.status != "completed" for r in ordered):
        code = EXIT_FAULT
    wall = float(header["wall_time"])
    return SweepResult(
        out_dir, status, code, tables.header, tables.rows, tables.notes, ordered, wall
    )


def run_series(
    ready: Executor,
    requests: Sequence[RunRequest],
    progress: SweepProgress | None,
    total: int,
    done: int = 0,
) -> tuple[list[RunReport], str]:
    """Run ``requests`` on a ready executor, telling ``progress``; the reports received and
    the series' status: ``completed``, or ``interrupted`` / ``terminated`` (Ctrl-C,
    SIGTERM: the reports are those of the runs that ended, finalised)."""
    if progress is not None:
        progress.begin(total, done)
    try:
        got = ready.run(
            requests,
            progress.start if progress is not None else None,
            progress.done if progress is not None else None,
        )
    except SeriesInterrupted as stop:
        return stop.reports, "terminated" if stop.terminated else "interrupted"
    return got, "completed"


def _unreachable(points: Sequence[Point], compiled: Sequence[CompiledTask]) -> dict[str, str]:
    """``{label: why}`` of the points whose path leaves the arm's reach."""
    out = {}
    for point, task in zip(points, compiled, strict=True):
        found = find_unreachable(task)
        if found is not None:
            out[point.label] = found.message()
    return out


def _same_inputs(stored: dict[str, str], now: dict[str, str]) -> None:
    for path, sha in now.items():
        if stored.get(path, sha) != sha:
            raise ForcectlError(
                f"--resume: {path} changed since the sweep started: start a new sweep"
            )


def _kept(points: Sequence[Point], out_dir: Path, stored: dict[str, Any]) -> dict[str, RunReport]:
    """The runs a resumed sweep keeps (their summary says they ended by themselves); the
    folders of the others are removed, to be run again."""
    walls = {
        p.get("label"): p.get("wall_time") for p in stored.get("points", []) if isinstance(p, dict)
    }
    kept: dict[str, RunReport] = {}
    for point in points:
        run_dir = out_dir / "runs" / point.folder
        if not run_dir.exists():
            continue
        summary = read_summary(run_dir)
        outcome = summary.get("outcome", {}) if summary is not None else {}
        if outcome.get("status") in ENDED_BY_ITSELF:
            wall = walls.get(point.label)
            kept[point.label] = RunReport(
                point.label,
                outcome["status"],
                int(outcome.get("exit_code") or 0),
                str(outcome.get("message", "")),
                summary,
                run_dir,
                float(wall) if isinstance(wall, int | float) else float("nan"),
            )
        else:
            shutil.rmtree(run_dir)
    return kept
