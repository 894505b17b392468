"""A run's report: ``write_report`` builds ``summary.json`` and ``report.md`` of a run
directory from ``log.mcap`` alone (the metrics, the declared limits' checks, the figures),
and the tables and lines the terminal prints of a run."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from forcectl.recording import foxglove
from forcectl.recording.reader import RunLog, read_log
from forcectl.report.check_rules import run_checks
from forcectl.report.checks import FAIL, NOT_APPLICABLE, checks_json
from forcectl.report.contact_estimate import estimate_lines
from forcectl.report.document import Document, fmt
from forcectl.report.figures import all_figures
from forcectl.report.metrics import run_metrics


def _target(force: dict[str, Any]) -> str:
    """``3 (1–5)``; a profile's start and end: ``2→4 (1–5)``."""

    def moved(key: str) -> str:
        end = force.get(f"{key}_end")
        return fmt(force[key]) + (f"→{fmt(end)}" if end is not None else "")

    bounds = f"{moved('lower')}–{moved('upper')}" if "lower" in force else ""
    if "reference" in force:
        return moved("reference") + (f" ({bounds})" if bounds else "")
    return bounds or "–"


def phase_rows(metrics: dict[str, Any]) -> list[list[str]]:
    """The short per-phase table (also printed at the end of a run)."""
    rows = []
    for name, p in metrics["phases"].items():
        force = p.get("force", {})
        rows.append(
            [
                name if p.get("cycles", 1) else f"{name} (no cycle)",
                fmt(p["duration"]),
                _target(force),
                fmt(force.get("steady_mean")),
                fmt(force.get("steady_mean_abs_error")),
                fmt(force.get("error_rms")),
                fmt(force.get("peak", p.get("force_peak"))),
                fmt(p.get("path_error_max_mm")),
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
OBSERVER_HEADER = [
    "true steady f [N]",
    "true steady |e| [N]",
    "est − true RMS [N]",
    "est − true max [N]",
]
"""The columns a run with ``sensing: observer`` adds: the true force beside the estimate."""
_OBSERVER_KEYS = (
    "true_steady_mean",
    "true_steady_mean_abs_error",
    "estimate_error_rms",
    "estimate_error_max",
)


def is_observer_run(metrics: dict[str, Any]) -> bool:
    """The force was estimated (``sensing: observer``): the summary has the true force."""
    if metrics.get("sensing") == "observer":
        return True
    return any("true_steady_mean" in p.get("force", {}) for p in metrics["phases"].values())


def phase_table(metrics: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """The phase table of the report and the terminal: ``PHASE_HEADER`` and ``phase_rows``;
    when the force was estimated (``sensing: observer``) its columns say so, and the true
    force's columns follow (``OBSERVER_HEADER``)."""
    rows = phase_rows(metrics)
    if not is_observer_run(metrics):
        return PHASE_HEADER, rows
    header = [
        "phase",
        "time [s]",
        "f ref (bounds) [N]",
        "est. steady f [N]",
        "est. steady |e| [N]",
        "est. e RMS [N]",
        "est. f peak [N]",
        "path err [mm]",
    ]
    for row, p in zip(rows, metrics["phases"].values(), strict=True):
        row += [fmt(p.get("force", {}).get(key)) for key in _OBSERVER_KEYS]
    return header + OBSERVER_HEADER, rows


COMPUTE_HEADER = ["part", "median [µs]", "p99 [µs]", "max [µs]"]


def _limit_lines(lim: dict[str, Any]) -> list[str]:
    lines = [
        f"smallest joint position margin: {fmt(lim['position_min_margin'])} rad",
        f"largest |q̇|/q̇_max: {fmt(lim['velocity_max_ratio'])}, "
        f"largest |q̈|/q̈_max: {fmt(lim['acceleration_max_ratio'])}",
    ]
    if "sd_min" in lim:
        lines.append(
            f"ṡ: min {fmt(lim['sd_min'])}, largest excess over ṡ_max {fmt(lim['sd_max_excess'])}"
        )
    if "torque_max_ratio" in lim:
        by_joint = ", ".join(f"{n} {fmt(r)}" for n, r in lim["torque_ratio_by_joint"].items())
        lines.append(
            f"largest |τ|/τ_max: {fmt(lim['torque_max_ratio'])} "
            f"({lim['torque_max_ratio_joint']}); per joint: {by_joint}"
        )
    return lines


def _contact_line(metrics: dict[str, Any]) -> str:
    """The contact peak, over the phases with a force target; said plainly when none has."""
    if not any("force" in p for p in metrics["phases"].values()):
        return "contact peak: no phase controls the force"
    what = " (estimated)" if is_observer_run(metrics) else ""
    return f"contact peak{what}: {fmt(metrics['contact_peak'])} N"


def plant_line(metrics: dict[str, Any]) -> str:
    """The plant the run was on and what it did that the controller did not command: the
    joints' tracking error, the tool's yield along the normal and the force that is (its
    K_amb times it, 5.6), which a phase that controls the force makes up for."""
    plant = metrics.get("plant") or {"kind": "kinematic", "config": None}
    config = plant.get("config")
    options = config.get("mujoco", {}) if isinstance(config, dict) else {}
    line = f"plant: {plant['kind']}"
    if options:
        drive = options.get("drive", "ideal")
        loop = (
            f", {options['bandwidth']:g} Hz, ζ {options['damping_ratio']:g}"
            if drive != "ideal"
            else ""
        )
        line += f" (drive {drive}{loop}, timestep {1000 * options['timestep']:g} ms)"
    tracking = metrics.get("tracking_error_peak")
    if tracking is not None:
        line += f"; joint tracking error peak {fmt(1000 * tracking)} mrad"
    yielded, force = metrics.get("normal_yield_peak"), metrics.get("normal_yield_force_peak")
    if yielded is not None and tracking is not None:
        line += f"; the tool's yield along the normal up to {fmt(1000 * yielded)} mm"
        if force is not None:
            line += f" (× K_amb: {fmt(force)} N, which a force loop makes up for)"
    return line


CHECK_HEADER = ["check", "declared", "status", "worst", "limit", "margin", "tolerance", "where"]
LINE_WIDTH = 80
"""The terminal's lines of failed checks fit in this many columns."""


def _check_where(check: dict[str, Any]) -> str:
    """``phase, t = 1.234 s, joint`` of a check's worst value (what it has of them)."""
    parts = [check.get("phase") or ""]
    if check.get("t") is not None:
        parts.append(f"t = {check['t']:.3f} s")
    parts.append(check.get("joint") or "")
    return ", ".join(p for p in parts if p)


def _worst_against_limit(check: dict[str, Any]) -> str:
    """``60.23 N·m > 50``: the worst value beside its limit, on the side it broke."""
    worst, limit, unit = check.get("worst"), check.get("limit"), check.get("unit", "")
    sign = ">" if worst is not None and limit is not None and worst > limit else "<"
    return f"{fmt(worst, digits=4)} {unit} {sign} {fmt(limit, digits=4)}".replace("  ", " ")


def check_line(name: str, check: dict[str, Any]) -> str:
    """One failed check in at most ``LINE_WIDTH`` columns: what, the worst value against
    its limit, the margin, then where: joint, phase, t (cut short with "…" if the line is
    too long)."""
    head = f"✗ {name} {_worst_against_limit(check)}, margin {fmt(check.get('margin'))}"
    t = check.get("t")
    where = [check.get("joint"), check.get("phase"), None if t is None else f"{t:.3f} s"]
    if not any(where):
        return head
    line = f"{head} ({', '.join(w for w in where if w)})"
    return line if len(line) <= LINE_WIDTH else line[: LINE_WIDTH - 2] + "…)"


def checks_verdict(checks: dict[str, dict[str, Any]], name_skipped: bool = True) -> str:
    """``all 8 declared limits held`` or ``2 of 8 declared limits not held``, with the
    checks that did not apply (by name, or ``name_skipped`` False: how many, for a line
    of the terminal)."""
    applicable = [n for n, c in checks.items() if c.get("status") != NOT_APPLICABLE]
    failed = [n for n in applicable if checks[n].get("status") == FAIL]
    skipped = [n for n in checks if n not in applicable]
    verdict = (
        f"{len(failed)} of {len(applicable)} declared limits not held"
        if failed
        else f"all {len(applicable)} declared limits held"
    )
    if not skipped:
        return verdict
    return verdict + (
        f" (not applicable: {', '.join(skipped)})"
        if name_skipped
        else f" ({len(skipped)} not applicable)"
    )


def check_rows(checks: dict[str, dict[str, Any]], only_failed: bool = False) -> list[list[str]]:
    """The rows of ``CHECK_HEADER``: every check, or the failed ones."""
    return [
        [
            name,
            c.get("declared", ""),
            c.get("status", ""),
            f"{fmt(c.get('worst'), digits=4)} {c.get('unit', '')}".strip(),
            fmt(c.get("limit"), digits=4),
            fmt(c.get("margin"), digits=4),
            fmt(c.get("tolerance"), digits=2),
            _check_where(c) or "–",
        ]
        for name, c in checks.items()
        if not only_failed or c.get("status") == FAIL
    ]


def _checks_first(doc: Document, checks: dict[str, dict[str, Any]]) -> None:
    """The report's first lines: all declared limits held, or a table of those that were
    not."""
    failed = _failed(checks)
    doc.paragraph(f"**{checks_verdict(checks)}{':' if failed else '.'}**")
    if failed:
        doc.table(CHECK_HEADER, check_rows(checks, only_failed=True))


def _failed(checks: dict[str, dict[str, Any]]) -> bool:
    return any(c.get("status") == FAIL for c in checks.values())


def _made_by(made_by: dict[str, str]) -> str:
    """forcectl's version and commit, and the packages', as one line."""
    if not made_by:
        return "made by: not recorded (a log written before forcectl recorded it)"
    head = f"forcectl {made_by.get('forcectl', '?')}"
    if made_by.get("commit"):
        head += f" (commit `{made_by['commit']}`)"
    rest = ", ".join(f"{k} {v}" for k, v in made_by.items() if k not in ("forcectl", "commit"))
    return f"made by: {head}; {rest}"


def write_run_report(run_dir: Path, log: RunLog, fork: bool = False) -> dict[str, Any]:
    """What a run leaves besides its log: ``write_report`` and the Foxglove layout."""
    metrics = write_report(run_dir, log, fork)
    (run_dir / foxglove.FILE).write_text(json.dumps(foxglove.layout(), indent=2) + "\n")
    return metrics


def write_report(run_dir: Path, log: RunLog | None = None, fork: bool = False) -> dict[str, Any]:
    """Compute metrics, draw figures, write summary.json and report.md; return the metrics.
    ``fork``: the figures two at a time, half in a forked child (``report.parallel``)."""
    log = log if log is not None else read_log(run_dir / "log.mcap")
    task = log.metadata.get("task", {})
    config = json.loads(log.metadata.get("config", {}).get("resolved", "{}"))
    budget = float(config.get("cycle_time", 0.004))
    metrics: dict[str, Any] = {}

    def compute_metrics() -> None:  # while a forked child draws the first figures
        metrics.update(run_metrics(log))
        metrics["checks"] = checks_json(run_checks(log))

    figures = all_figures(log, run_dir, budget, fork, compute_metrics)
    metrics["task"] = {"path": task.get("path", ""), "name": task.get("name", "")}
    overrides = json.loads(task.get("overrides", "[]") or "[]")
    made_by = dict(log.metadata.get("provenance", {}))
    metrics["provenance"] = {
        "solver": config.get("solver"),
        "overrides": overrides,
        **made_by,
    }
    outcome = metrics["outcome"]
    doc = Document(f"forcectl run: {task.get('name', run_dir.name)}")
    _checks_first(doc, metrics["checks"])
    doc.bullets(
        [
            f"task file: `{task.get('path', '?')}`",
            f"outcome: **{outcome.get('status') or 'unknown'}** (exit {outcome.get('exit_code')})"
            + (f": {outcome['message']}" if outcome.get("message") else ""),
            f"solver: `{config.get('solver', '?')}`, cycle time {budget * 1000:g} ms",
            _contact_line(metrics),
            plant_line(metrics),
            *estimate_lines(metrics["phases"]),
            "overrides: " + (", ".join(f"`--set {o}`" for o in overrides) or "none"),
            _made_by(made_by),
        ]
    )
    if outcome.get("status") not in ("completed", ""):
        doc.paragraph(f"> **The run did not complete: {outcome.get('message')}**")
    if metrics["warnings"]:
        doc.section("Warnings")
        doc.bullets(metrics["warnings"])
    doc.section("Phases")
    doc.table(*phase_table(metrics))
    doc.paragraph(f"Steady values are taken {metrics['transient']:g} s after a phase starts.")
    doc.section("Declared limits")
    doc.table(CHECK_HEADER, check_rows(metrics["checks"]))
    doc.paragraph(
        "A check passes while its margin (how far inside its limit the worst value "
        "stayed) is at least −tolerance: floating-point slack for the limits the solver "
        "holds as rows, the 2 % settling band for the force."
    )
    doc.bullets(f"{name}: {c['note']}" for name, c in metrics["checks"].items() if c.get("note"))
    if metrics["limits"]:
        doc.section("Limits")
        doc.bullets(_limit_lines(metrics["limits"]))
    doc.section("Compute time per cycle")
    doc.table(
        COMPUTE_HEADER,
        [
            [part, f"{st['median']:.0f}", f"{st['p99']:.0f}", f"{st['max']:.0f}"]
            for part, st in metrics["compute_time_us"].items()
        ],
    )
    doc.section("Figures")
    for name, caption in figures:
        doc.figure(name, caption)
    doc.section("Events")
    doc.bullets(
        f"t = {e['t']:.3f} s [{e['phase']}] {e['kind']}: {e['message']}" for e in metrics["events"]
    )
    doc.write(run_dir, "summary.json", metrics)
    return metrics
