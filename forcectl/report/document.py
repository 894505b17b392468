"""``summary.json`` and ``report.md`` for a run directory, rebuilt from ``log.mcap`` alone."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from forcectl.recording.reader import RunLog, read_log
from forcectl.report.figures import all_figures
from forcectl.report.metrics import run_metrics


def fmt(value: Any, scale: float = 1.0, digits: int = 3) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    return f"{value * scale:.{digits}g}"


def fmt_us(seconds: float | None) -> str:
    """A time in whole microseconds; "–" when there is none."""
    if seconds is None or not math.isfinite(seconds):
        return "–"
    return f"{seconds * 1e6:.0f}"


def clean_json(obj: Any) -> Any:
    """NaN -> None, so summary.json is strict JSON."""
    if isinstance(obj, float):
        return None if math.isnan(obj) or math.isinf(obj) else obj
    if isinstance(obj, dict):
        return {k: clean_json(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [clean_json(v) for v in obj]
    return obj


def markdown_table(header: list[str], rows: list[list[str]]) -> list[str]:
    """The lines of a Markdown table."""
    return [
        "| " + " | ".join(header) + " |",
        "|" + "---|" * len(header),
        *("| " + " | ".join(r) + " |" for r in rows),
    ]


def _target(force: dict[str, Any]) -> str:
    bounds = f"{fmt(force['lower'])}–{fmt(force['upper'])}" if "lower" in force else ""
    if "reference" in force:
        return fmt(force["reference"]) + (f" ({bounds})" if bounds else "")
    return bounds or "–"


def phase_rows(metrics: dict[str, Any]) -> list[list[str]]:
    """The short per-phase table (also printed at the end of a run)."""
    rows = []
    for name, p in metrics["phases"].items():
        force = p.get("force", {})
        rows.append(
            [
                name,
                fmt(p["duration"]),
                _target(force),
                fmt(force.get("steady_mean")),
                fmt(force.get("steady_mean_abs_error")),
                fmt(force.get("error_rms")),
                fmt(force.get("peak", p.get("force_peak"))),
                fmt(p.get("path_error_max"), 1000),
            ]
        )
    return rows


PHASE_HEADER = [
    "phase",
    "time [s]",
    "f ref (bounds) [N]",
    "steady f [N]",
    "steady |e| [N]",
    "e RMS [N]",
    "f peak [N]",
    "path err [mm]",
]


def write_report(run_dir: Path, log: RunLog | None = None) -> dict[str, Any]:
    """Compute metrics, draw figures, write summary.json and report.md; return the metrics."""
    log = log if log is not None else read_log(run_dir / "log.mcap")
    metrics = run_metrics(log)
    task = log.metadata.get("task", {})
    config = json.loads(log.metadata.get("config", {}).get("resolved", "{}"))
    budget = float(config.get("cycle_time", 0.004))
    figures = all_figures(log, run_dir, budget)
    metrics["task"] = {"path": task.get("path", ""), "name": task.get("name", "")}
    (run_dir / "summary.json").write_text(json.dumps(clean_json(metrics), indent=2) + "\n")
    outcome = metrics["outcome"]
    lines = [
        f"# forcectl run: {task.get('name', run_dir.name)}",
        "",
        f"- task file: `{task.get('path', '?')}`",
        f"- outcome: **{outcome.get('status') or 'unknown'}** (exit {outcome.get('exit_code')})"
        + (f": {outcome['message']}" if outcome.get("message") else ""),
        f"- solver: `{config.get('solver', '?')}`, cycle time {budget * 1000:g} ms",
        f"- contact peak: {fmt(metrics['contact_peak'])} N",
        "",
    ]
    if outcome.get("status") not in ("completed", ""):
        lines += [f"> **The run did not complete: {outcome.get('message')}**", ""]
    if metrics["warnings"]:
        lines += ["## Warnings", ""] + [f"- {w}" for w in metrics["warnings"]] + [""]
    lines += ["## Phases", "", *markdown_table(PHASE_HEADER, phase_rows(metrics))]
    lines += ["", f"Steady values are taken {metrics['transient']:g} s after a phase starts.", ""]
    lim = metrics["limits"]
    if lim:
        lines += [
            "## Limits",
            "",
            f"- smallest joint position margin: {fmt(lim['position_min_margin'])} rad",
            f"- largest |q̇|/q̇_max: {fmt(lim['velocity_max_ratio'])}, "
            f"largest |q̈|/q̈_max: {fmt(lim['acceleration_max_ratio'])}",
        ]
        if "sd_min" in lim:
            lines.append(
                f"- ṡ: min {fmt(lim['sd_min'])}, largest excess over ṡ_max "
                f"{fmt(lim['sd_max_excess'])}"
            )
        lines.append("")
    ct = metrics["compute_time"]
    lines += [
        "## Compute time per cycle",
        "",
        "| part | median [µs] | p99 [µs] | max [µs] |",
        "|---|---|---|---|",
    ]
    for part, st in ct.items():
        lines.append(
            f"| {part} | {fmt(st['median'], 1e6)} | {fmt(st['p99'], 1e6)} | {fmt(st['max'], 1e6)} |"
        )
    lines += ["", "## Figures", ""]
    for name, caption in figures:
        lines += [f"![{caption}]({name})", "", f"*{caption}*", ""]
    lines += (
        ["## Events", ""]
        + [
            f"- t = {e['t']:.3f} s [{e['phase']}] {e['kind']}: {e['message']}"
            for e in metrics["events"]
        ]
        + [""]
    )
    (run_dir / "report.md").write_text("\n".join(lines))
    return metrics
