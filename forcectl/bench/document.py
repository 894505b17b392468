"""``bench.json``, ``report.md`` and the scaling figures of ``forcectl bench``."""

from __future__ import annotations

import os
import platform
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from forcectl.bench.study import Recorded
from forcectl.compare.replay import StackReplay, summarise
from forcectl.report.document import Document, fmt_us
from forcectl.report.plotting import pyplot, save_figure
from forcectl.solvers import backend_info

RECORDED_HEADER = [
    "task",
    "backend",
    "median µs",
    "p99 µs",
    "max µs",
    "failed",
    "not honoured",
    "agree",
]
AGREEMENT_HEADER = ["backend", "failed", "not honoured", "agree", "worse", "better"]

Table = tuple[list[str], list[list[str]]]


def _median_us(stack: StackReplay, backend: str) -> float:
    """One backend's median solve time [µs] on one point of a study."""
    return float(np.median(stack.backends[backend].times)) * 1e6


def scaling_figure(
    stacks: Sequence[StackReplay], values: Sequence[int], xlabel: str, path: Path
) -> None:
    """Median solve time (band: 10th–90th percentile) against the study's parameter."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4))
    for backend in stacks[0].backends:
        t = [np.array(s.backends[backend].times) * 1e6 for s in stacks]
        color = backend_info(backend).color
        ax.plot(values, [float(np.median(x)) for x in t], "o-", color=color, label=backend)
        ax.fill_between(
            values,
            [float(np.percentile(x, 10)) for x in t],
            [float(np.percentile(x, 90)) for x in t],
            color=color,
            alpha=0.15,
        )
    ax.set_yscale("log")
    ax.set_xticks(list(values))
    ax.set_xlabel(xlabel)
    ax.set_ylabel("solve time [µs]")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    save_figure(fig, path)


def _scaling_table(stacks: Sequence[StackReplay], values: Sequence[int], what: str) -> Table:
    """One row per value of the parameter, one column per backend, and the growth."""
    backends = list(stacks[0].backends)
    rows = [
        [str(v), *(f"{_median_us(s, b):.0f}" for b in backends)]
        for v, s in zip(values, stacks, strict=True)
    ]
    growth = [f"{_median_us(stacks[-1], b) / _median_us(stacks[0], b):.1f}×" for b in backends]
    rows.append(["last/first", *growth])
    return [what, *backends], rows


def _agreement_table(stacks: Sequence[StackReplay]) -> Table:
    rows = []
    for backend, b in summarise(stacks)["backends"].items():
        rows.append(
            [
                backend,
                str(b["failures"]),
                str(b["statuses"].get("hierarchy_not_honoured", 0)),
                f"{b['agree']}/{b['compared']}",
                str(b["worse"]),
                str(b["better"]),
            ]
        )
    return AGREEMENT_HEADER, rows


def _recorded_table(runs: Sequence[Recorded]) -> Table:
    rows = []
    for run in runs:
        task = run.task if run.outcome == "completed" else f"{run.task} ({run.outcome})"
        for backend, b in summarise(run.stacks)["backends"].items():
            t = b["time"]
            rows.append(
                [
                    task,
                    backend,
                    fmt_us(t["median"]),
                    fmt_us(t["p99"]),
                    fmt_us(t["max"]),
                    str(b["failures"]),
                    str(b["statuses"].get("hierarchy_not_honoured", 0)),
                    f"{b['agree']}/{b['compared']}",
                ]
            )
    return RECORDED_HEADER, rows


def write_bench(
    out_dir: Path,
    runs: Sequence[Recorded],
    levels: Sequence[StackReplay],
    level_values: Sequence[int],
    variables: Sequence[StackReplay],
    variable_values: Sequence[int],
    notes: Sequence[str] = (),
) -> dict[str, Table]:
    """Write the bench's outputs; returns the tables as ``{title: (header, rows)}``."""
    tables: dict[str, Table] = {}
    machine = f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"
    doc = Document("forcectl bench")
    doc.bullets([f"machine: {machine}", *notes])
    data: dict[str, Any] = {"machine": machine, "notes": list(notes)}
    if runs:
        header, rows = _recorded_table(runs)
        tables["recorded problems"] = (header, rows)
        data["recorded"] = {
            run.task: {"run_dir": str(run.run_dir), "outcome": run.outcome, **summarise(run.stacks)}
            for run in runs
        }
        doc.section("Recorded problems")
        doc.paragraph(
            "Every backend on the same problems, interleaved; *agree*: problems where every "
            "level's residual equals the reference's (`hqp-proxsuite`). A task whose recording "
            "run did not complete is marked."
        )
        doc.table(header, rows)
    studies = (
        ("levels", levels, level_values, "task levels (30 rows in all, 15 variables)"),
        ("variables", variables, variable_values, "variables (5 task levels, 2 rows a variable)"),
    )
    for title, stacks, values, xlabel in studies:
        if not stacks:
            continue
        name = f"scaling_{title}.png"
        scaling_figure(stacks, values, xlabel, out_dir / name)
        header, rows = _scaling_table(stacks, values, title)
        tables[f"median solve time [µs] against {title}"] = (header, rows)
        agreement = _agreement_table(stacks)
        tables[f"agreement with the reference, {title} study"] = agreement
        data[f"scaling_{title}"] = {
            "values": list(values),
            "median_us": {b: [_median_us(s, b) for s in stacks] for b in stacks[0].backends},
            "agreement": summarise(stacks)["backends"],
        }
        doc.section(f"Scaling: median solve time [µs] against {xlabel}")
        doc.table(header, rows)
        doc.figure(
            name,
            f"Median solve time against the number of {xlabel}, per backend "
            "(band: 10th–90th percentile).",
        )
        doc.paragraph(
            "Agreement with the reference over this study (unit rows, so `hqp-daqp`'s row "
            "normalisation changes nothing here):"
        )
        doc.table(*agreement)
    doc.write(out_dir, "bench.json", data)
    return tables
