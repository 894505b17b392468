"""``forcectl compare solvers``: open loop on a recorded run, or closed loop on a task file.

Writes ``results/compare-<UTC time>/`` with ``compare.json``, ``report.md`` and figures;
returns the terminal table.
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
from forcectl.compare.replay import REFERENCE, StackReplay, replay, summarise
from forcectl.errors import ForcectlError
from forcectl.recording.reader import read_log
from forcectl.report.document import clean_json, fmt
from forcectl.solvers import available_solvers, get_solver

OPEN_HEADER = [
    "backend",
    "median µs",
    "p99 µs",
    "max µs",
    "failed",
    "not honoured",
    "agree",
    "max |Δu|",
    "first deviation",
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


@dataclass
class Comparison:
    out_dir: Path
    kind: str
    """``open_loop`` (recorded problems replayed) or ``closed_loop`` (one run per backend)."""
    summary: dict[str, Any]
    header: list[str]
    rows: list[list[str]]


def resolve_backends(names: Sequence[str] | None) -> list[str]:
    """The backends to compare: the named ones (each must be installed), or all installed."""
    if not names:
        return available_solvers()
    for name in names:
        get_solver(name)  # raises SolverUnavailable with an install hint
    return list(dict.fromkeys(names))


def compare_solvers(
    target: Path,
    backends: Sequence[str] | None = None,
    results: Path = Path("results"),
    stride: int = 1,
    progress: Callable[[str, float], None] | None = None,
    overrides: Sequence[str] = (),
) -> Comparison:
    """Compare on a run folder (or its ``log.mcap``) recorded with ``--record-problems``,
    or on a task file (closed loop, with ``--set`` style ``overrides``). ``stride``
    replays every n-th recorded problem."""
    names = resolve_backends(backends)
    if target.is_dir() or target.suffix == ".mcap":
        if overrides:
            raise ForcectlError("--set applies to a task file, not to a recorded run")
        return _open_loop(target, names, results, stride, progress)
    task = api.load(target, overrides)
    out_dir = api.new_run_dir(results, "compare")
    runs = run_each(task, names, out_dir, progress)
    return _closed_loop_document(target, runs, out_dir)


def _open_loop(
    target: Path,
    names: list[str],
    results: Path,
    stride: int,
    progress: Callable[[str, float], None] | None,
) -> Comparison:
    log_path = target / "log.mcap" if target.is_dir() else target
    log = read_log(log_path)
    recorded = log.problems()
    if not recorded:
        raise ForcectlError(
            f"{log_path}: no /problem channel in this log; record the problems with "
            f"'forcectl run TASK.yaml --record-problems'"
        )
    if stride < 1:
        raise ForcectlError(f"--stride must be >= 1, got {stride}")
    problems = [(phase, problem) for _, phase, problem in recorded[::stride]]

    def step(done: int, total: int) -> None:
        if progress is not None:
            progress("replay", done / total)

    stacks = replay(problems, names, step)
    out_dir = api.new_run_dir(results, "compare")
    summary = summarise(stacks)
    summary["source"] = str(log_path)
    summary["stride"] = stride
    return _open_loop_document(summary, stacks, out_dir)


def _open_rows(summary: dict[str, Any]) -> list[list[str]]:
    rows = []
    for name, b in summary["backends"].items():
        firsts: dict[str, int] = {}
        for phase in summary["phases"]:
            for level in phase["backends"][name]["levels"]:
                if level["first_deviation"]:
                    key = f"{phase['phase']}/{level['level']}"
                    firsts[key] = firsts.get(key, 0) + level["first_deviation"]
        worst = max(firsts, key=lambda k: firsts[k]) if firsts else "–"
        rows.append(
            [
                name,
                _us(b["time"]["median"]),
                _us(b["time"]["p99"]),
                _us(b["time"]["max"]),
                str(b["failures"]),
                str(b["statuses"].get("hierarchy_not_honoured", 0)),
                f"{b['agree']}/{b['compared']}",
                fmt(b["max_u_diff"], digits=2),
                f"{worst} ({firsts[worst]})" if firsts else "–",
            ]
        )
    return rows


def _us(seconds: float | None) -> str:
    return "–" if seconds is None else f"{seconds * 1e6:.0f}"


def _markdown_table(header: list[str], rows: list[list[str]]) -> list[str]:
    return [
        "| " + " | ".join(header) + " |",
        "|" + "---|" * len(header),
        *("| " + " | ".join(r) + " |" for r in rows),
    ]


def _open_loop_document(
    summary: dict[str, Any], stacks: list[StackReplay], out_dir: Path
) -> Comparison:
    names = list(summary["backends"])
    times = {
        n: np.concatenate([np.array(s.backends[n].times) for s in stacks]) * 1e6 for n in names
    }
    figures.timing_histogram(times, out_dir / "solve_time.png", "solve time per problem")
    figures.agreement_figure(stacks, out_dir / "agreement.png")
    rows = _open_rows(summary)
    summary["kind"] = "open_loop"
    lines = [
        "# forcectl compare solvers (open loop)",
        "",
        f"- recorded problems: `{summary['source']}` ({summary['problems']} replayed, "
        f"stride {summary['stride']})",
        f"- reference: `{REFERENCE}`; residuals equal when within "
        f"{summary['agree_tol']:g}·(1 + r_ref) row units",
        "- every backend solved the same problems in interleaved rounds, in one process",
        "",
        *_markdown_table(OPEN_HEADER, rows),
        "",
        "*agree*: problems where every level's residual equals the reference's. *first "
        "deviation*: the phase/level where answers most often first leave the reference's "
        "hierarchy (levels below it are then not comparable).",
        "",
        "## Per phase and level: largest residual excess over the reference [row units]",
        "",
    ]
    for phase in summary["phases"]:
        lines += [f"### {phase['phase']} ({phase['problems']} problems)", ""]
        header = ["level", *names]
        level_rows = []
        for k, level in enumerate(phase["levels"]):
            cells = [level]
            for n in names:
                entry = phase["backends"][n]["levels"][k]
                first = entry["first_deviation"]
                cells.append(fmt(entry["max_excess"]) + (f" (first in {first})" if first else ""))
            level_rows.append(cells)
        lines += [*_markdown_table(header, level_rows), ""]
    lines += [
        "## Figures",
        "",
        "![solve time](solve_time.png)",
        "",
        "*Solve time per problem, every backend on the same problems.*",
        "",
        "![agreement](agreement.png)",
        "",
        "*Largest residual excess over the reference per level (dotted: 1e-6).*",
        "",
    ]
    (out_dir / "compare.json").write_text(json.dumps(clean_json(summary), indent=2) + "\n")
    (out_dir / "report.md").write_text("\n".join(lines))
    return Comparison(out_dir, "open_loop", summary, OPEN_HEADER, rows)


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
                f"{_us(b['solve_time']['median'])}/{_us(b['solve_time']['p99'])}",
                f"{_us(b['cycle_time']['median'])}/{_us(b['cycle_time']['p99'])}",
            ]
        )
    return rows


def _closed_loop_document(task_path: Path, runs: list[BackendRun], out_dir: Path) -> Comparison:
    summary: dict[str, Any] = {
        "kind": "closed_loop",
        "task": str(task_path),
        "backends": {run.backend: summarise_run(run) for run in runs},
    }
    figures.force_overlay(runs, out_dir / "force.png")
    figures.path_error_overlay(runs, out_dir / "path_error.png")
    cycle = {r.backend: r.log.column("/solver", "cycle_time") * 1e6 for r in runs}
    figures.timing_histogram(cycle, out_dir / "cycle_time.png", "control cycle time")
    rows = _closed_rows(summary)
    lines = [
        "# forcectl compare solvers (closed loop)",
        "",
        f"- task: `{task_path}`, run once per backend (runs under `runs/`)",
        "",
        *_markdown_table(CLOSED_HEADER, rows),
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
    return Comparison(out_dir, "closed_loop", summary, CLOSED_HEADER, rows)
