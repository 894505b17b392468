"""A sweep's tables and report: ``sweep.json``, ``sweep.csv``, ``report.md`` and figures.

Every table has one row per run that has a report, in the order of the points. The
metrics are the numeric (and string) leaves of each run's summary.json, flattened to
dotted keys; the timings among them (``TIMINGS``) are the only fields that differ
between executors, workers and reruns.
"""

from __future__ import annotations

import csv
import fnmatch
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from forcectl.recording.reader import LogError, read_log
from forcectl.report.checks import failed_checks
from forcectl.report.document import Document, fmt
from forcectl.report.run_report import check_line
from forcectl.series.figures import OVERLAYS, Curve, Series, metric_figure
from forcectl.series.plan import Point, SweepPlan, safe_name, short_keys, yaml_text
from forcectl.series.runs import RunReport

SKIPPED = ("task", "events", "warnings", "outcome", "provenance")
"""summary.json entries that are not metrics (the outcome has its own columns)."""
TIMINGS = ("wall_time", "compute_time_us.*", "checks.cycle_budget.*")
"""Fields that are timings (patterns): the machine's, not the run's."""
CHECK_TEXT = ("checks.*.declared", "checks.*.unit", "checks.*.note", "checks.*.tolerance")
"""The checks' fixed wording, left out of the flattened metrics (each run's report.md and
summary.json have it)."""
RUN_COLUMNS = ["status", "exit_code", "message", "wall_time"]


def flatten(summary: dict[str, Any] | None) -> dict[str, Any]:
    """``{"phases.wipe.force.error_rms": 0.25, …}``: the summary's scalar leaves."""
    out: dict[str, Any] = {}

    def walk(prefix: str, node: Any) -> None:
        if isinstance(node, dict):
            for key, value in node.items():
                walk(f"{prefix}.{key}", value)
        elif node is None or isinstance(node, bool | int | float | str):
            out[prefix] = node

    for key, value in (summary or {}).items():
        if key not in SKIPPED:
            walk(key, value)
    return {k: v for k, v in out.items() if not any(fnmatch.fnmatchcase(k, p) for p in CHECK_TEXT)}


def is_timing(column: str) -> bool:
    return any(fnmatch.fnmatchcase(column, pattern) for pattern in TIMINGS)


@dataclass
class SweepTables:
    """What the terminal prints: the report's run table, and notes under it."""

    header: list[str]
    rows: list[list[str]]
    notes: list[str]


def chosen_metrics(patterns: Sequence[str], columns: Sequence[str]) -> tuple[list[str], list[str]]:
    """The metric columns the patterns select (pattern by pattern, each in column order),
    and the patterns that select none."""
    chosen: dict[str, None] = {}
    for pattern in patterns:
        chosen.update(dict.fromkeys(c for c in columns if fnmatch.fnmatchcase(c, pattern)))
    unmatched = [p for p in patterns if not any(fnmatch.fnmatchcase(c, p) for c in columns)]
    return list(chosen), unmatched


def _columns(flat: Sequence[dict[str, Any]]) -> list[str]:
    seen: dict[str, None] = {}
    for row in flat:
        seen.update(dict.fromkeys(row))
    return list(seen)


def write_sweep(
    out_dir: Path,
    plan: SweepPlan,
    points: Sequence[Point],
    reports: dict[str, RunReport],
    status: str,
    header: dict[str, Any],
    final: bool = True,
) -> SweepTables:
    """Write sweep.json and sweep.csv; with ``final`` also the figures and report.md."""
    ran = [p for p in points if p.label in reports]
    flat = [flatten(reports[p.label].metrics) for p in ran]
    columns = _columns(flat)
    keys = [a.key for a in plan.axes]
    _write_csv(out_dir / "sweep.csv", keys, ran, reports, flat, columns)
    data = {
        **header,
        "status": status,
        "timing_fields": list(TIMINGS),
        "points": [_point_json(p, reports.get(p.label), out_dir) for p in points],
    }
    metrics, unmatched = chosen_metrics(plan.metrics, columns)
    short = short_keys(keys)
    table_header = ["run", *short, "status", *metrics, "limits", "wall [s]"]
    rows = [
        [
            p.label,
            *(param_text(plan, k, p.params[k]) for k in keys),
            reports[p.label].status,
            *(fmt(f.get(m)) if _is_number(f.get(m)) else str(f.get(m, "–")) for m in metrics),
            limits_cell(reports[p.label].metrics),
            fmt(reports[p.label].wall_time),
        ]
        for p, f in zip(ran, flat, strict=True)
    ]
    notes = [
        f"metric {m!r}: no run has it" + (" (none has completed)" if not columns else "")
        for m in unmatched
    ]
    for p in ran:
        r = reports[p.label]
        if r.status != "completed":
            notes.append(f"{p.label}: {r.status} (exit {r.exit_code}): {r.message}")
        notes += [f"{p.label}: {check_line(n, c)}" for n, c in failed_checks(r.metrics).items()]
    doc = Document(f"forcectl sweep: {plan.name}")
    if not final:
        doc.paragraph("The sweep is running.")
        doc.write(out_dir, "sweep.json", data)
        return SweepTables(table_header, rows, notes)
    doc.bullets(_facts(plan, points, reports, status, header))
    if status != "completed":
        doc.paragraph(
            f"> **The sweep stopped ({status}) after {len(ran)} of {len(points)} runs; "
            f"continue it with `forcectl sweep --resume {out_dir}`.**"
        )
    doc.section("Runs")
    doc.table(table_header, rows)
    doc.paragraph(
        "Every run's summary metrics, flattened, are in `sweep.csv` and `sweep.json`; "
        f"the timings among them ({', '.join(f'`{t}`' for t in TIMINGS)}) depend on the "
        "machine and its load, every other field is reproduced by any executor or rerun."
    )
    doc.bullets(notes)
    figures = _figures(out_dir, plan, ran, reports, flat, metrics)
    if figures:
        doc.section("Figures")
        for name, caption in figures:
            doc.figure(name, caption)
    doc.write(out_dir, "sweep.json", data)
    return SweepTables(table_header, rows, notes)


def limits_cell(summary: dict[str, Any] | None) -> str:
    """The table's ``limits`` cell of a run: ``held``, the checks it failed, or "–" for a
    run without checks (no summary)."""
    if not (summary or {}).get("checks"):
        return "–"
    return ", ".join(failed_checks(summary)) or "held"


def param_text(plan: SweepPlan, key: str, value: Any) -> str:
    """A parameter's value as the table shows it: its label if its axis has labels (a
    whole stack reads better as "dynamic limit"), else its YAML text."""
    axis = next(a for a in plan.axes if a.key == key)
    text = yaml_text(value)
    if axis.labels:
        return axis.labels[[yaml_text(v) for v in axis.values].index(text)]
    return text


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _facts(
    plan: SweepPlan,
    points: Sequence[Point],
    reports: dict[str, RunReport],
    status: str,
    header: dict[str, Any],
) -> list[Any]:
    counts: dict[str, int] = {}
    for r in reports.values():
        counts[r.status] = counts.get(r.status, 0) + 1
    axes = [f"`{a.key}`: {', '.join(yaml_text(v) for v in a.values)}" for a in plan.axes]
    facts: list[Any] = [f"task file: `{plan.task}`"]
    if plan.sweep_file is not None:
        facts.append(f"sweep file: `{plan.sweep_file}`")
    if plan.fixed:
        facts.append(("fixed overrides:", [f"`{o}`" for o in plan.fixed]))
    if plan.plant is not None:
        facts.append(f"plant: {plan.plant} (`--plant`, every point)")
    facts += [
        (f"axes ({plan.mode}, {len(points)} points):", axes),
        f"status: **{status}**; runs: "
        + (", ".join(f"{n} {s}" for s, n in sorted(counts.items())) or "none"),
        f"executor: {header['executor']['kind']}, {header['executor']['workers']} at once; "
        f"wall time {fmt(header.get('wall_time'))} s",
    ]
    return facts


def _point_json(point: Point, report: RunReport | None, out_dir: Path) -> dict[str, Any]:
    entry: dict[str, Any] = {
        "label": point.label,
        "params": point.params,
        "overrides": list(point.overrides),
        "run_dir": f"runs/{point.folder}",
    }
    if report is not None and not report.out_dir.exists():
        entry["run_dir"] = None  # skipped before it ran (unreachable)
    if report is None:
        not_run = {"status": "not run", "exit_code": None, "message": "", "wall_time": None}
        return {**entry, **not_run, "metrics": None}
    return {
        **entry,
        "status": report.status,
        "exit_code": report.exit_code,
        "message": report.message,
        "wall_time": report.wall_time,
        "metrics": flatten(report.metrics) if report.metrics is not None else None,
    }


def _write_csv(
    path: Path,
    keys: list[str],
    ran: Sequence[Point],
    reports: dict[str, RunReport],
    flat: Sequence[dict[str, Any]],
    columns: list[str],
) -> None:
    with path.open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["label", *keys, *RUN_COLUMNS, *columns])
        for point, metrics in zip(ran, flat, strict=True):
            r = reports[point.label]
            run = [r.status, r.exit_code, r.message, _cell(r.wall_time)]
            writer.writerow(
                [
                    point.label,
                    *(yaml_text(point.params[k]) for k in keys),
                    *run,
                    *(_cell(metrics.get(c)) for c in columns),
                ]
            )


def _cell(value: Any) -> str:
    """Full precision; empty for none (NaN, missing)."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    return repr(value) if isinstance(value, float) else str(value)


def _figures(
    out_dir: Path,
    plan: SweepPlan,
    ran: Sequence[Point],
    reports: dict[str, RunReport],
    flat: Sequence[dict[str, Any]],
    metrics: list[str],
) -> list[tuple[str, str]]:
    curves = []
    for point in ran:
        log_path = reports[point.label].out_dir / "log.mcap"
        try:
            curves.append(Curve(point.label, read_log(log_path)))
        except LogError:  # a run that never started, or whose worker died
            continue
    out = []
    if curves:
        for name in plan.figures:
            figure, caption = OVERLAYS[name]
            figure(curves, out_dir / f"{name}.png")
            out.append((f"{name}.png", caption))
    if metrics and ran:
        for axis, short in zip(plan.axes, short_keys([a.key for a in plan.axes]), strict=True):
            file = f"metrics_{safe_name(short)}.png"
            _metric_figure(plan, axis.key, ran, flat, metrics, out_dir / file)
            out.append((file, f"The chosen metrics against `{axis.key}`."))
    return out


def _metric_figure(
    plan: SweepPlan,
    key: str,
    ran: Sequence[Point],
    flat: Sequence[dict[str, Any]],
    metrics: list[str],
    path: Path,
) -> None:
    """``metrics`` against the parameter ``key``: one line per setting of the others."""
    axis = next(a for a in plan.axes if a.key == key)
    numeric = all(_is_number(v) for v in axis.values)
    texts = [yaml_text(v) for v in axis.values]
    others = [a.key for a in plan.axes if a.key != key]
    panels: dict[str, list[Series]] = {}
    for metric in metrics:
        groups: dict[str, Series] = {}
        for point, values in zip(ran, flat, strict=True):
            y = values.get(metric)
            if not isinstance(y, int | float) or isinstance(y, bool):
                continue
            group = ", ".join(f"{k}={yaml_text(point.params[k])}" for k in others)
            line = groups.setdefault(group, Series(group, [], []))
            value = point.params[key]
            line.x.append(value if numeric else texts.index(yaml_text(value)))
            line.y.append(float(y))
        for line in groups.values():  # left to right
            pairs = sorted(zip(line.x, line.y, strict=True), key=lambda xy: xy[0])
            line.x[:], line.y[:] = [x for x, _ in pairs], [y for _, y in pairs]
        panels[metric] = list(groups.values())
    ticks = list(axis.labels) if axis.labels else texts  # a long value reads by its label
    metric_figure(key, None if numeric else ticks, panels, path)
