"""``forcectl compare solvers``: open loop on a recorded run, or closed loop on a task file.

Writes ``results/compare-<UTC time>/`` with ``compare.json``, ``report.md`` and figures;
returns the terminal table. Every input is checked before the folder is made.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from forcectl import api
from forcectl.compare import figures
from forcectl.compare.closed_loop import BackendRun, run_each, summarise_run
from forcectl.compare.replay import AGREE_TOL, REFERENCE, StackReplay, replay, summarise
from forcectl.errors import ForcectlError
from forcectl.recording.reader import read_log
from forcectl.report.document import clean_json, fmt, fmt_us, markdown_table
from forcectl.solvers import available_solvers, get_solver, unavailable_solvers

OPEN_HEADER = [
    "backend",
    "median µs",
    "p99 µs",
    "max µs",
    "failed",
    "not honoured",
    "agree",
    "worse",
    "better",
    "max |Δu|",
    "first worse at",
]
CLOSED_HEADER = [
    "backend",
    "outcome",
    "force err N",
    "path err mm",
    "q margin rad",
    "max q̈/q̈max",
    "solve µs med/p99",
    "cycle µs med/p99",
]

SEMANTICS = {
    "hqp-proxsuite": "the reference: strict priority, violations in row units (row weights "
    "inside a level count, 7.14), least-norm tie-break, every QP verified",
    "hqp-daqp": "DAQP's hierarchical mode: strict priority, but each row's slack is measured "
    "after normalising the row, so where a level conflicts, row weights inside it (7.14) "
    "have no effect; 'not honoured' counts the solves where a level was relaxed",
    "cascade-osqp": "one full QP per level (3.11–3.15) on OSQP: strict to OSQP's accuracy "
    "(about 1e-6 row units), at the cost of a QP per level",
    "nullspace": "projection (3.1–3.10), inequalities by saturation: exact only without "
    "saturation; a saturated row is never released, and higher levels' inequalities can break",
    "weighted": "one weighted QP (3.16), level 0 hard: no strict hierarchy at all; lower "
    "levels trade against higher ones by the weight ratio",
}


@dataclass
class Comparison:
    out_dir: Path
    kind: str
    """``open_loop`` (recorded problems replayed) or ``closed_loop`` (one run per backend)."""
    summary: dict[str, Any]
    header: list[str]
    rows: list[list[str]]
    notes: list[str]
    """Lines for the terminal under the table (unavailable backends, interrupted runs)."""
    interrupted: bool = False


def resolve_backends(names: Sequence[str] | None) -> list[str]:
    """The backends to compare: the named ones (each must be installed), or all installed."""
    if not names:
        return available_solvers()
    for name in names:
        get_solver(name)  # raises SolverUnavailable with an install hint
    return list(dict.fromkeys(names))


def unavailable_notes(asked: Sequence[str] | None) -> list[str]:
    """When every backend was asked for, say which could not run here and how to get them."""
    if asked:
        return []
    return [f"not available here: {name}: {hint}" for name, hint in unavailable_solvers().items()]


def compare_solvers(
    target: Path,
    backends: Sequence[str] | None = None,
    results: Path = Path("results"),
    stride: int | None = None,
    progress: Callable[[str, float], None] | None = None,
    overrides: Sequence[str] = (),
) -> Comparison:
    """Compare on a run folder (or its ``log.mcap``) recorded with ``--record-problems``,
    or on a task file (closed loop, with ``--set`` style ``overrides``). ``stride``
    replays every n-th recorded problem (open loop only; default 1)."""
    names = resolve_backends(backends)
    notes = unavailable_notes(backends)
    if target.is_dir() or target.suffix == ".mcap":
        if overrides:
            raise ForcectlError("--set applies to a task file, not to a recorded run")
        if stride is not None and stride < 1:
            raise ForcectlError(f"--stride must be >= 1, got {stride}")
        return _open_loop(target, names, results, stride or 1, progress, notes)
    if stride is not None:
        raise ForcectlError("--stride applies to a recorded run, not to a task file")
    task = api.load(target, overrides)
    out_dir = api.new_run_dir(results, "compare")
    runs = run_each(task, names, out_dir, progress)
    return _closed_loop_document(target, runs, out_dir, notes)


def _open_loop(
    target: Path,
    names: list[str],
    results: Path,
    stride: int,
    progress: Callable[[str, float], None] | None,
    notes: list[str],
) -> Comparison:
    log_path = target / "log.mcap" if target.is_dir() else target
    log = read_log(log_path)
    recorded = log.problems()
    if not recorded:
        raise ForcectlError(
            f"{log_path}: no /problem channel in this log; record the problems with "
            f"'forcectl run TASK.yaml --record-problems'"
        )
    problems = [(phase, problem) for _, phase, problem in recorded[::stride]]

    def step(done: int, total: int) -> None:
        if progress is not None:
            progress("replay", done / total)

    stacks = replay(problems, names, step)
    out_dir = api.new_run_dir(results, "compare")
    summary = summarise(stacks)
    summary["source"] = str(log_path)
    summary["stride"] = stride
    summary["unavailable"] = unavailable_solvers()
    return _open_loop_document(summary, stacks, out_dir, notes)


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
                str(b["statuses"].get("hierarchy_not_honoured", 0)),
                f"{b['agree']}/{b['compared']}",
                str(b["worse"]),
                str(b["better"]),
                fmt(b["max_u_diff"], digits=2),
                _first_worse(summary, name),
            ]
        )
    return rows


def _semantics(names: Sequence[str]) -> list[str]:
    return ["## What each backend promises", ""] + [
        f"- `{name}`: {SEMANTICS.get(name, '')}" for name in names
    ]


def _open_loop_document(
    summary: dict[str, Any], stacks: list[StackReplay], out_dir: Path, notes: list[str]
) -> Comparison:
    names = list(summary["backends"])
    times = {
        n: np.concatenate([np.array(s.backends[n].times) for s in stacks]) * 1e6 for n in names
    }
    figures.timing_histogram(times, out_dir / "solve_time.png", "solve time per problem")
    figures.agreement_figure(stacks, out_dir / "agreement.png", AGREE_TOL)
    rows = _open_rows(summary)
    summary["kind"] = "open_loop"
    lines = [
        "# forcectl compare solvers (open loop)",
        "",
        f"- recorded problems: `{summary['source']}` ({summary['problems']} replayed, "
        f"stride {summary['stride']})",
        f"- reference: `{REFERENCE}`; residuals equal when within "
        f"{summary['agree_tol']:g}·(1 + r_ref) row units; the reference did not solve "
        f"{summary['reference_failures']} problem(s), left out of *agree*",
        "- every backend solved the same problems in interleaved rounds, in one process",
        *(f"- {note}" for note in notes),
        "",
        *markdown_table(OPEN_HEADER, rows),
        "",
        "*agree*: problems where every level's residual equals the reference's. At the first "
        "level that differs, the backend is *worse* (it left the reference's hierarchy there) "
        "or *better*: the reference was not optimal there (worth a report), or the backend "
        "gave up less than the tolerance at a higher level to gain it (a non-strict backend "
        "can). *first worse at*: the "
        "phase/level where that happens most often; the levels below it are then not "
        "comparable.",
        "",
        *_semantics(names),
        "",
        "## Per phase and level: largest residual minus the reference's [row units]",
        "",
    ]
    for phase in summary["phases"]:
        lines += [f"### {phase['phase']} ({phase['problems']} problems)", ""]
        level_rows = []
        for k, level in enumerate(phase["levels"]):
            cells = [level]
            for n in names:
                entry = phase["backends"][n]["levels"][k]
                worse = entry["first_worse"]
                cells.append(
                    fmt(entry["max_excess"])
                    + (f" (first worse in {worse} problems)" if worse else "")
                )
            level_rows.append(cells)
        lines += [*markdown_table(["level", *names], level_rows), ""]
    lines += [
        "## Figures",
        "",
        "![solve time](solve_time.png)",
        "",
        "*Solve time per problem, every backend on the same problems.*",
        "",
        "![agreement](agreement.png)",
        "",
        "*Largest residual excess over the reference per level; no bar: never above the "
        "reference (dotted: the agreement tolerance).*",
        "",
    ]
    (out_dir / "compare.json").write_text(json.dumps(clean_json(summary), indent=2) + "\n")
    (out_dir / "report.md").write_text("\n".join(lines))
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
                fmt(_worst(b["phases"], "path_error_max"), 1e3, digits=2),
                fmt(lim.get("position_min_margin"), digits=2),
                fmt(lim.get("acceleration_max_ratio"), digits=3),
                f"{fmt_us(b['solve_time']['median'])}/{fmt_us(b['solve_time']['p99'])}",
                f"{fmt_us(b['cycle_time']['median'])}/{fmt_us(b['cycle_time']['p99'])}",
            ]
        )
    return rows


def _closed_loop_document(
    task_path: Path, runs: list[BackendRun], out_dir: Path, notes: list[str]
) -> Comparison:
    summary: dict[str, Any] = {
        "kind": "closed_loop",
        "task": str(task_path),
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
    lines = [
        "# forcectl compare solvers (closed loop)",
        "",
        f"- task: `{task_path}`, run once per backend (runs under `runs/`)",
        *(f"- {note}" for note in notes),
        "",
        *markdown_table(CLOSED_HEADER, rows),
        "",
        "*force err*: the largest steady mean |f − f_ref| over the phases with a force "
        "reference; *path err*: the largest path error over the path phases; *q margin*: the "
        "smallest distance to a joint limit; *max q̈/q̈max*: above 1, an acceleration limit "
        "was broken.",
        "",
    ]
    for name, b in summary["backends"].items():
        statuses = ", ".join(f"{k} {v}" for k, v in b["solver_statuses"].items())
        lines.append(f"- `{name}`: {b['outcome']}; solver statuses per cycle: {statuses}")
        if b["outcome"] != "completed":
            lines.append(f"  - {b['message']}")
        for w in b["warnings"]:
            lines.append(f"  - warning: {w}")
    lines += [
        "",
        *_semantics(list(summary["backends"])),
        "",
        "## Figures",
        "",
        "![force](force.png)",
        "",
        "*True normal force for every backend, with the reference and bounds.*",
        "",
        "![path error](path_error.png)",
        "",
        "*Path error for every backend.*",
        "",
        "![cycle time](cycle_time.png)",
        "",
        "*Control-cycle compute time (model, constraints, planner, solve).*",
        "",
    ]
    (out_dir / "compare.json").write_text(json.dumps(clean_json(summary), indent=2) + "\n")
    (out_dir / "report.md").write_text("\n".join(lines))
    return Comparison(out_dir, "closed_loop", summary, CLOSED_HEADER, rows, notes, interrupted)
