"""``bench.json``, ``report.md`` and the scaling figures of ``forcectl bench``."""

from __future__ import annotations

import json
import platform
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from forcectl.bench.study import Recorded
from forcectl.compare.figures import COLORS
from forcectl.compare.replay import StackReplay, summarise
from forcectl.report.document import clean_json
from forcectl.report.figures import pyplot, save_figure


def _times(stack: StackReplay, backend: str) -> np.ndarray:
    return np.array(stack.backends[backend].times)


def _median_us(stack: StackReplay, backend: str) -> float:
    return float(np.median(_times(stack, backend))) * 1e6


def scaling_figure(
    stacks: Sequence[StackReplay], values: Sequence[int], xlabel: str, path: Path
) -> None:
    """Median solve time (band: 10th–90th percentile) against the study's parameter."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4))
    for backend in stacks[0].backends:
        t = [_times(s, backend) * 1e6 for s in stacks]
        median = [float(np.median(x)) for x in t]
        color = COLORS.get(backend, "tab:gray")
        ax.plot(values, median, "o-", color=color, label=backend)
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


def _scaling_table(
    stacks: Sequence[StackReplay], values: Sequence[int], what: str
) -> tuple[list[str], list[list[str]]]:
    """One row per value of the parameter, one column per backend, and the growth."""
    backends = list(stacks[0].backends)
    rows = [
        [str(v), *(f"{_median_us(s, b):.0f}" for b in backends)]
        for v, s in zip(values, stacks, strict=True)
    ]
    growth = [f"{_median_us(stacks[-1], b) / _median_us(stacks[0], b):.1f}×" for b in backends]
    rows.append(["last/first", *growth])
    return [what, *backends], rows


def _recorded_table(runs: Sequence[Recorded]) -> list[list[str]]:
    rows = []
    for run in runs:
        summary = summarise(run.stacks)
        for backend, b in summary["backends"].items():
            t = b["time"]
            rows.append(
                [
                    run.task,
                    backend,
                    f"{t['median'] * 1e6:.0f}",
                    f"{t['p99'] * 1e6:.0f}",
                    f"{t['max'] * 1e6:.0f}",
                    str(b["failures"]),
                    f"{b['agree']}/{b['compared']}",
                ]
            )
    return rows


RECORDED_HEADER = ["task", "backend", "median µs", "p99 µs", "max µs", "failed", "agree"]


def _markdown(header: list[str], rows: list[list[str]]) -> list[str]:
    return [
        "| " + " | ".join(header) + " |",
        "|" + "---|" * len(header),
        *("| " + " | ".join(r) + " |" for r in rows),
    ]


def write_bench(
    out_dir: Path,
    runs: Sequence[Recorded],
    levels: Sequence[StackReplay],
    level_values: Sequence[int],
    variables: Sequence[StackReplay],
    variable_values: Sequence[int],
) -> dict[str, Any]:
    """Write the bench's outputs; returns the tables as ``{title: (header, rows)}``."""
    tables: dict[str, Any] = {}
    machine = (
        f"{platform.machine()}, {platform.processor() or 'cpu'}, Python {platform.python_version()}"
    )
    lines = ["# forcectl bench", "", f"- machine: {machine}", ""]
    data: dict[str, Any] = {"machine": machine}
    if runs:
        rows = _recorded_table(runs)
        tables["recorded problems"] = (RECORDED_HEADER, rows)
        data["recorded"] = {
            run.task: {"run_dir": str(run.run_dir), **summarise(run.stacks)} for run in runs
        }
        lines += [
            "## Recorded problems of the shipped tasks",
            "",
            "Every backend on the same problems, interleaved; *agree*: problems where every "
            "level's residual equals the reference's (`hqp-proxsuite`).",
            "",
            *_markdown(RECORDED_HEADER, rows),
            "",
        ]
    for title, stacks, values, name, xlabel in (
        (
            "levels",
            levels,
            level_values,
            "scaling_levels.png",
            "task levels (30 rows in all, 15 variables)",
        ),
        (
            "variables",
            variables,
            variable_values,
            "scaling_variables.png",
            "variables (5 task levels, 2 rows a variable)",
        ),
    ):
        if not stacks:
            continue
        scaling_figure(stacks, values, xlabel, out_dir / name)
        header, rows = _scaling_table(stacks, values, title)
        tables[f"median solve time [µs] against {title}"] = (header, rows)
        data[f"scaling_{title}"] = {
            "values": list(values),
            "median_us": {b: [_median_us(s, b) for s in stacks] for b in stacks[0].backends},
            "agreement": summarise(stacks)["backends"],
        }
        lines += [
            f"## Scaling: median solve time [µs] against {xlabel}",
            "",
            *_markdown(header, rows),
            "",
            f"![scaling against {title}]({name})",
            "",
        ]
    (out_dir / "bench.json").write_text(json.dumps(clean_json(data), indent=2) + "\n")
    (out_dir / "report.md").write_text("\n".join(lines))
    return tables
