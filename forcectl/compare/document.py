"""``compare.json``, ``report.md`` and figures of ``forcectl compare solvers``."""

from __future__ import annotations

import shutil
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from forcectl.compare import figures
from forcectl.compare.closed_loop import BackendRun, run_each, summarise_run
from forcectl.compare.replay import AGREE_TOL, REFERENCE, StackReplay
from forcectl.compare.solvers import Comparison
from forcectl.errors import ForcectlError
from forcectl.report.document import Document, fmt, fmt_us
from forcectl.run.session import new_run_dir
from forcectl.solvers import backend_info, unavailable_solvers
from forcectl.stack import CompiledTask
from forcectl.types import StageProgress

OPEN_HEADER = [
    "backend",
    "median [µs]",
    "p99 [µs]",
    "max [µs]",
    "failed",
    "priority not kept",
    "same as ref.",
    "worse",
    "better",
    "max |u − u_ref|",
    "first worse at",
]
CLOSED_HEADER = [
    "backend",
    "outcome",
    "force err [N]",
    "path err [mm]",
    "q margin [rad]",
    "max q̈/q̈max",
    "solve med/p99 [µs]",
    "cycle med/p99 [µs]",
]
LIMIT_SLACK = 1e-6
"""A ratio above 1 + this is a broken limit (the QP's feasibility tolerance is below)."""


def budget_notes(times: dict[str, dict[str, float]], budget: float, what: str) -> list[str]:
    """A line per backend whose median or p99 ``what`` time [s] exceeds the cycle."""
    out = []
    for name, t in times.items():
        over = [(k, t[k]) for k in ("median", "p99") if t.get(k) is not None and t[k] > budget]
        if over:
            worst = ", ".join(f"{k} {fmt_us(v)} µs" for k, v in over)
            out.append(
                f"`{name}`: {what} {worst} exceeds the {fmt_us(budget)} µs cycle: it could not "
                "run in real time here"
            )
    return out


def limit_notes(backends: dict[str, dict[str, Any]]) -> list[str]:
    """A line per backend that completed its run but broke a joint limit on the way."""
    out = []
    for name, b in backends.items():
        lim = b["limits"]
        broken = [
            f"{label} up to {fmt(lim[key], digits=3)} × its limit"
            for key, label in (("velocity_max_ratio", "q̇"), ("acceleration_max_ratio", "q̈"))
            if lim.get(key) is not None and lim[key] > 1 + LIMIT_SLACK
        ]
        if lim.get("position_min_margin") is not None and lim["position_min_margin"] < 0:
            broken.append(f"q {fmt(-lim['position_min_margin'], digits=3)} rad past a limit")
        if broken and b["outcome"] == "completed":
            out.append(f"`{name}` completed but broke a limit: {'; '.join(broken)}")
    return out


def _reference_failures(summary: dict[str, Any]) -> str:
    """The problems the reference found no optimal answer to (left out of the agreement
    counts), or nothing."""
    failed = summary["reference_failures"]
    if not failed:
        return ""
    return (
        f"; `{REFERENCE}` found no optimal answer to {failed} of the {summary['problems']} "
        "problems: those are left out of *same as ref.*"
    )


def _semantics(doc: Document, names: Sequence[str]) -> None:
    """What each backend's answer means, and whether it is built for strict priority."""
    doc.section("What each backend promises")
    infos = [backend_info(name) for name in names]
    doc.bullets(
        f"`{i.name}` ({'strict' if i.strict else 'not strict'}): {i.semantics}" for i in infos
    )


def _first_worse(summary: dict[str, Any], name: str) -> str:
    """The phase/level where the backend most often first falls behind the reference."""
    counts: dict[str, int] = {}
    for phase in summary["phases"]:
        for level in phase["backends"][name]["levels"]:
            if level["first_worse"]:
                key = f"{phase['phase']}/{level['level']}"
                counts[key] = counts.get(key, 0) + level["first_worse"]
    if not counts:
        return "–"
    worst = max(counts, key=lambda k: counts[k])
    return f"{worst} ({counts[worst]})"


def _open_rows(summary: dict[str, Any]) -> list[list[str]]:
    rows = []
    for name, b in summary["backends"].items():
        rows.append(
            [
                name,
                fmt_us(b["time"]["median"]),
                fmt_us(b["time"]["p99"]),
                fmt_us(b["time"]["max"]),
                str(b["failures"]),
                f"{b['statuses'].get('hierarchy_not_honoured', 0)}/{summary['problems']}",
                f"{b['agree']}/{b['compared']}",
                str(b["worse"]),
                str(b["better"]),
                fmt(b["max_u_diff"], digits=2),
                _first_worse(summary, name),
            ]
        )
    return rows


def _level_rows(phase: dict[str, Any], names: Sequence[str]) -> list[list[str]]:
    """Per level of one phase, each backend's largest residual excess over the reference."""
    rows = []
    for k, level in enumerate(phase["levels"]):
        cells = [level]
        for name in names:
            entry = phase["backends"][name]["levels"][k]
            worse = entry["first_worse"]
            cells.append(
                fmt(entry["max_excess"]) + (f" (first worse in {worse} problems)" if worse else "")
            )
        rows.append(cells)
    return rows


def open_loop_document(
    summary: dict[str, Any], stacks: Sequence[StackReplay], out_dir: Path, notes: list[str]
) -> Comparison:
    """Figures, ``compare.json`` and ``report.md`` of a replay of recorded problems."""
    names = list(summary["backends"])
    times = {
        n: np.concatenate([np.array(s.backends[n].times) for s in stacks]) * 1e6 for n in names
    }
    figures.timing_histogram(times, out_dir / "solve_time.png", "solve time per problem")
    figures.agreement_figure(stacks, out_dir / "agreement.png", AGREE_TOL)
    rows = _open_rows(summary)
    summary["kind"] = "open_loop"
    doc = Document("forcectl compare solvers (open loop)")
    doc.bullets(
        [
            f"recorded problems: `{summary['source']}` ({summary['problems']} replayed, "
            f"stride {summary['stride']})",
            f"reference: `{REFERENCE}`; residuals equal when within "
            f"{summary['agree_tol']:g}·(1 + r_ref) row units" + _reference_failures(summary),
            "every backend solved the same problems in interleaved rounds, in one process",
            *notes,
        ]
    )
    doc.table(OPEN_HEADER, rows)
    budget = float(summary.get("cycle_time", 0.004))
    doc.bullets(
        budget_notes({n: b["time"] for n, b in summary["backends"].items()}, budget, "solve")
    )
    doc.paragraph(
        "*priority not kept*: of the problems, those whose answer the backend itself "
        "reported as `hierarchy_not_honoured` (it knows the answer may break strict "
        "priority; a non-strict backend says so of every answer). "
        "*max |u − u_ref|*: the largest difference from the reference's solution over the "
        "problems, u = [q̈; s̈] (rad/s² for q̈; for s̈ m/s² on a segment, rad/s² on a circle). "
        "*same as ref.*: of the problems both solved, those where every level's residual "
        "equals the reference's. At the first "
        "level that differs, the backend is *worse* (it left the reference's hierarchy there) "
        "or *better*: the reference was not optimal there (worth a report), or the backend "
        "gave up less than the tolerance at a higher level to gain it (a non-strict backend "
        "can). *first worse at*: the phase/level where that happens most often; the levels "
        "below it are then not comparable."
    )
    _semantics(doc, names)
    doc.section("Per phase and level: largest residual minus the reference's [row units]")
    for phase in summary["phases"]:
        doc.section(f"{phase['phase']} ({phase['problems']} problems)", level=3)
        doc.table(["level", *names], _level_rows(phase, names))
    doc.section("Figures")
    doc.figure("solve_time.png", "Solve time per problem, every backend on the same problems.")
    doc.figure(
        "agreement.png",
        "Largest residual excess over the reference per level; no bar: never above the "
        "reference (dotted: the agreement tolerance).",
    )
    doc.write(out_dir, "compare.json", summary)
    return Comparison(out_dir, "open_loop", summary, OPEN_HEADER, rows, notes)


def _worst(phases: dict[str, Any], key: str) -> float | None:
    values = [p[key] for p in phases.values() if p.get(key) is not None]
    return max(values) if values else None


def _closed_rows(summary: dict[str, Any]) -> list[list[str]]:
    rows = []
    for name, b in summary["backends"].items():
        lim = b["limits"]
        rows.append(
            [
                name,
                b["outcome"],
                fmt(_worst(b["phases"], "force_steady_mean_abs_error"), digits=2),
                fmt(_worst(b["phases"], "path_error_max_mm"), digits=2),
                fmt(lim.get("position_min_margin"), digits=2),
                fmt(lim.get("acceleration_max_ratio"), digits=3),
                f"{fmt_us(b['solve_time']['median'])}/{fmt_us(b['solve_time']['p99'])}",
                f"{fmt_us(b['cycle_time']['median'])}/{fmt_us(b['cycle_time']['p99'])}",
            ]
        )
    return rows


def _run_notes(name: str, b: dict[str, Any]) -> tuple[str, list[str]]:
    """One backend's run: outcome and solver statuses, with its message and warnings."""
    statuses = ", ".join(f"{k} {v}" for k, v in b["solver_statuses"].items())
    sub = [b["message"]] if b["outcome"] != "completed" else []
    sub += [f"warning: {w}" for w in b["warnings"]]
    return f"`{name}`: {b['outcome']}; solver statuses per cycle: {statuses}", sub


def closed_loop_document(
    task_path: Path, runs: Sequence[BackendRun], out_dir: Path, notes: list[str]
) -> Comparison:
    """Figures, ``compare.json`` and ``report.md`` of one run per backend on a task."""
    plants = sorted({str(run.log.metadata.get("plant", {}).get("kind")) for run in runs})
    summary: dict[str, Any] = {
        "kind": "closed_loop",
        "task": str(task_path),
        "plant": plants[0] if len(plants) == 1 else plants,
        "backends": {run.backend: summarise_run(run) for run in runs},
        "unavailable": unavailable_solvers(),
    }
    interrupted = any(run.result.outcome.status == "interrupted" for run in runs)
    if interrupted:
        notes = [*notes, "interrupted: the backends after the interrupted run were not run"]
    figures.force_overlay(runs, out_dir / "force.png")
    figures.path_error_overlay(runs, out_dir / "path_error.png")
    cycle = {r.backend: r.log.column("/solver", "cycle_time") * 1e6 for r in runs}
    figures.timing_histogram(cycle, out_dir / "cycle_time.png", "control cycle time")
    rows = _closed_rows(summary)
    doc = Document("forcectl compare solvers (closed loop)")
    on = f" on the {summary['plant']} plant" if isinstance(summary["plant"], str) else ""
    doc.bullets([f"task: `{task_path}`, run once per backend{on} (runs under `runs/`)", *notes])
    doc.table(CLOSED_HEADER, rows)
    doc.paragraph(
        "*force err*: the largest steady mean |f − f_ref| over the phases with a force "
        "reference; *path err*: the largest path error over the path phases; *q margin*: the "
        "smallest distance to a joint limit; *max q̈/q̈max*: above 1, an acceleration limit "
        "was broken."
    )
    first = summary["backends"][runs[0].backend] if runs else {}
    budget = float(first.get("cycle_budget", 0.004))
    warnings = limit_notes(summary["backends"]) + budget_notes(
        {n: b["cycle_time"] for n, b in summary["backends"].items()}, budget, "cycle"
    )
    if warnings:
        doc.section("Warnings")
        doc.bullets(warnings)
    doc.bullets(_run_notes(name, b) for name, b in summary["backends"].items())
    _semantics(doc, list(summary["backends"]))
    doc.section("Figures")
    doc.figure("force.png", "True normal force for every backend, with the reference and bounds.")
    doc.figure("path_error.png", "Path error for every backend.")
    doc.figure("cycle_time.png", "Control-cycle compute time (model, constraints, planner, solve).")
    doc.write(out_dir, "compare.json", summary)
    return Comparison(out_dir, "closed_loop", summary, CLOSED_HEADER, rows, notes, interrupted)


def closed_loop_comparison(
    target: Path,
    task: CompiledTask,
    names: Sequence[str],
    notes: list[str],
    results: Path,
    progress: StageProgress | None = None,
) -> Comparison:
    """The closed loop on ``task`` (``target`` loaded, on its plant: ``--plant``), one run
    per backend, and its document, in a new ``results/compare-<UTC time>/``, removed again
    when filling it fails or is interrupted, as ``api.compare_solvers`` does."""
    out_dir = new_run_dir(results, "compare")
    try:
        return closed_loop_document(
            target, run_each(task, names, out_dir, progress), out_dir, notes
        )
    except (Exception, KeyboardInterrupt) as exc:
        shutil.rmtree(out_dir, ignore_errors=True)
        if isinstance(exc, OSError):
            raise ForcectlError(f"cannot write the results: {exc}") from exc
        raise
