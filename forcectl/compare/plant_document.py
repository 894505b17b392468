"""``compare.json``, ``report.md`` and the tables of ``forcectl compare plants``: each
plant's run side by side, its declared limits' margins, and what a citation needs (the
versions, the task file's hash, each plant's options, the command)."""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from forcectl.compare import plant_figures
from forcectl.compare.plant_figures import PlantRun
from forcectl.provenance import plant_provenance, provenance
from forcectl.report.checks import FAIL, NOT_APPLICABLE
from forcectl.report.document import Document, fmt
from forcectl.run.outcome import EXIT_FAULT

Table = tuple[str, list[str], list[list[str]]]
"""``(title, header, rows)``, as ``cli.common.print_tables`` takes it."""

HEADER = [
    "plant",
    "outcome",
    "f e RMS [N]",
    "steady |e| [N]",
    "contact peak [N]",
    "path err [mm]",
    "tracking err [rad]",
    "penetration [mm]",
    "yield [mm]",
    "limits held",
    "wall [s]",
]
PEAKS = ("tracking_error_peak", "penetration_peak", "normal_yield_peak")
"""What the plant's truth says, read where the summary has it (its top level or its
phases): the joints' tracking error [rad], the tool's penetration and its yield along the
normal [m]; None where absent (the kinematic plant's tracking error, an older forcectl)."""


@dataclass
class PlantComparison:
    out_dir: Path
    summary: dict[str, Any]
    """``compare.json``."""
    tables: list[Table]
    """The plants side by side, then their declared limits' margins."""


def _worst(values: Sequence[float | None]) -> float | None:
    """The largest of the values there are (not None, not NaN: a phase too short for a
    steady part), or None."""
    present = [v for v in values if v is not None and not math.isnan(v)]
    return max(present) if present else None


def _peak(metrics: dict[str, Any], key: str) -> float | None:
    """``key`` of the whole run, or the largest of its phases', or None."""
    if metrics.get(key) is not None:
        return float(metrics[key])
    return _worst([p.get(key) for p in metrics["phases"].values()])


def _phase(phase: dict[str, Any]) -> dict[str, Any]:
    force = phase.get("force", {})
    return {
        "force_error_rms": force.get("error_rms"),
        "force_steady_mean_abs_error": force.get("steady_mean_abs_error"),
        "force_true_steady_mean_abs_error": force.get("true_steady_mean_abs_error"),
        "force_estimate_error_rms": force.get("estimate_error_rms"),
        "force_peak": force.get("peak", phase.get("force_peak")),
        "path_error_max_mm": phase.get("path_error_max_mm"),
        **{key: phase.get(key) for key in PEAKS},
        "duration": phase.get("duration"),
    }


def summarise(run: PlantRun, root: Path) -> dict[str, Any]:
    """What ``compare.json`` keeps of one plant's run (``run_dir`` relative to ``root``,
    the comparison's folder)."""
    m, outcome = run.result.metrics, run.result.outcome
    plant = json.loads(run.result.log.metadata.get("plant", {}).get("config", "null"))
    phases = {name: _phase(p) for name, p in m["phases"].items()}
    t = run.result.log.column("/force", "t")
    return {
        "plant": run.kind,
        "drive": run.drive,
        "options": plant.get("mujoco", {}) if isinstance(plant, dict) else {},
        "run_dir": str(run.result.out_dir.relative_to(root)),
        "outcome": outcome.status,
        "exit_code": outcome.exit_code,
        "message": outcome.message,
        "warnings": list(outcome.warnings),
        "wall_time": run.wall_time,
        "simulated_time": float(t[-1]) if t.size else 0.0,
        "sensing": m.get("sensing", "ideal"),
        "force_error_rms": _worst([p["force_error_rms"] for p in phases.values()]),
        **{
            key: _worst([p[key] for p in phases.values()])
            for key in (
                "force_steady_mean_abs_error",
                "force_true_steady_mean_abs_error",
                "force_estimate_error_rms",
            )
        },
        "contact_peak": m.get("contact_peak"),
        "path_error_max_mm": _worst([p["path_error_max_mm"] for p in phases.values()]),
        **{key: _peak(m, key) for key in PEAKS},
        "phases": phases,
        "checks": m.get("checks", {}),
        "limits": m.get("limits", {}),
        "provenance": m.get("provenance", {}),
    }


def outcome_cell(plant: dict[str, Any]) -> str:
    """``completed``; ``fault: <message>`` for a run that ended in a fault (exit 3: the
    world's, the solver's, a timeout); else the status and its message."""
    if plant["outcome"] == "completed":
        return "completed"
    what = "fault" if plant["exit_code"] == EXIT_FAULT else plant["outcome"]
    return f"{what}: {plant['message']}"


def limits_cell(checks: dict[str, dict[str, Any]]) -> str:
    """``8 of 9``, with the checks that failed: ``8 of 9 (✗ joint_torque)``."""
    applicable = {n: c for n, c in checks.items() if c.get("status") != NOT_APPLICABLE}
    if not applicable:
        return "–"
    failed = [n for n, c in applicable.items() if c.get("status") == FAIL]
    held = f"{len(applicable) - len(failed)} of {len(applicable)}"
    return held + (f" (✗ {', '.join(failed)})" if failed else "")


def plant_table(plants: dict[str, dict[str, Any]]) -> tuple[list[str], list[list[str]]]:
    """``HEADER`` and a row per plant; where the force was estimated (``sensing:
    observer``), its columns say so and the true force's steady error follows."""
    rows = [
        [
            label,
            outcome_cell(p),
            fmt(p["force_error_rms"]),
            fmt(p["force_steady_mean_abs_error"]),
            fmt(p["contact_peak"], digits=6),
            fmt(p["path_error_max_mm"]),
            fmt(p["tracking_error_peak"]),
            fmt(p["penetration_peak"], scale=1000, digits=6),
            fmt(p["normal_yield_peak"], scale=1000),
            limits_cell(p["checks"]),
            f"{p['wall_time']:.1f}",
        ]
        for label, p in plants.items()
    ]
    if not any(p["sensing"] == "observer" for p in plants.values()):
        return HEADER, rows
    header = [*HEADER[:2], "est. f e RMS [N]", "est. steady |e| [N]", "true steady |e| [N]"]
    for row, p in zip(rows, plants.values(), strict=True):
        row.insert(4, fmt(p["force_true_steady_mean_abs_error"]))
    return [*header, "est. contact peak [N]", *HEADER[5:]], rows


def margin_rows(plants: dict[str, dict[str, Any]]) -> tuple[list[str], list[list[str]]]:
    """Per declared limit (a row), each plant's margin (limit − worst for an upper limit;
    negative, with ✗, where broken; ``n/a`` where it does not apply)."""
    names = list(dict.fromkeys(n for p in plants.values() for n in p["checks"]))

    def cell(check: dict[str, Any] | None) -> str:
        if check is None or check.get("status") == NOT_APPLICABLE:
            return "n/a"
        mark = "✗ " if check.get("status") == FAIL else ""
        return mark + fmt(check.get("margin"))

    rows = []
    for name in names:
        unit = next(p["checks"][name].get("unit") for p in plants.values() if name in p["checks"])
        rows.append([name, unit or "", *(cell(p["checks"].get(name)) for p in plants.values())])
    return ["check", "unit", *plants], rows


def _options_line(label: str, plant: dict[str, Any]) -> str:
    if plant["plant"] == "kinematic":
        return f"`{label}`: the thesis' simulator, exact integration (2.2–2.3), the spring of 5.6"
    options = ", ".join(f"{k} {v}" for k, v in plant["options"].items())
    return f"`{label}`: {options}"


def _made_by(made: dict[str, str]) -> list[str]:
    """forcectl's version and commit and MuJoCo's, then the other packages' (two lines)."""
    head = f"forcectl {made['forcectl']}" + (
        f" (commit `{made['commit']}`)" if made.get("commit") else ""
    )
    rest = ", ".join(
        f"{k} {v}" for k, v in made.items() if k not in ("forcectl", "commit", "mujoco")
    )
    return [f"made by {head}, MuJoCo {made.get('mujoco', 'not installed')}", f"with {rest}"]


GLOSSARY = (
    "*f e RMS*: the force error's RMS over the phase with a force target (the largest, if "
    "several), transient included; *steady |e|*: its mean |f − f_ref| after the phase's "
    "first second; both of the measured force (*est.*: the estimate of `sensing: observer`, "
    "and *true steady |e|* the true force's); *contact peak*: the largest force in the "
    "phases with a force target; *path err*: the largest path error; *tracking err*: the "
    "largest |q − q_ref| of a joint against the command integrated exactly (the drives "
    "that yield: `computed_torque`, `servo`); *penetration*: the tool's deepest point in "
    "the surface; *yield*: the largest gap along the normal between the tool's true depth "
    "and the one the controller commanded, in contact (a drive that gives under the "
    "contact's force; K_amb times it is the force the gap is worth, 5.6); *limits held*: "
    "the run's declared limits (summary.json's `checks`), with those broken; *wall*: the "
    "run and its report on this machine. – : not measured (the kinematic plant follows "
    "the command exactly; a run that never reached the phase)."
)


def write_comparison(
    runs: Sequence[PlantRun], out_dir: Path, task_path: Path, task_hash: str,
    overrides: Sequence[str], command: str,
) -> PlantComparison:  # fmt: skip
    """Figures, ``compare.json`` and ``report.md`` of one run per plant of a task."""
    plants = {run.label: summarise(run, out_dir) for run in runs}
    made = {**provenance(), **plant_provenance("mujoco")}
    summary = {
        "kind": "plants",
        "command": command,
        "task": {"path": str(task_path), "sha256": task_hash, "overrides": list(overrides)},
        "provenance": made,
        "plants": plants,
    }
    plant_figures.force_against_time(runs, out_dir / "force_t.png")
    along_s = plant_figures.force_against_s(runs, out_dir / "force_s.png")
    header, rows = plant_table(plants)
    margins = margin_rows(plants)
    doc = Document("forcectl compare plants")
    doc.bullets(
        [
            f"task: `{task_path}` (SHA-256 `{task_hash}`)"
            + (f", with {', '.join(f'`{o}`' for o in overrides)}" if overrides else ""),
            f"command: `{command}`",
            *_made_by(made),
            "each plant ran the task once, one after the other, in one process "
            "(the runs under `runs/`)",
        ]
    )
    doc.table(header, rows)
    doc.paragraph(GLOSSARY)
    doc.section("Declared limits: the margin on each plant")
    doc.table(*margins)
    doc.paragraph(
        "The margin is how far inside its limit the worst value stayed (limit − worst for "
        "an upper limit, worst − limit for a lower one; negative and ✗ where broken), in the "
        "check's unit; each run's `summary.json` says where."
    )
    doc.section("The plants' options")
    doc.bullets(_options_line(label, p) for label, p in plants.items())
    doc.section("Figures")
    doc.figure(
        "force_t.png",
        "True normal force of every plant against time; below, the first contact (the "
        "kinematic plant the wide grey line, which the drive `ideal` lands on).",
    )
    if along_s:
        doc.figure(
            "force_s.png",
            "True normal force of every plant against the path parameter s; under each "
            "phase, its force error once the transient is over.",
        )
    else:
        doc.paragraph("No phase controls the force along a path: no figure against s.")
    doc.write(out_dir, "compare.json", summary)
    tables = [
        (f"{task_path.name} on each plant", header, rows),
        ("declared limits: margin on each plant", *margins),
    ]
    return PlantComparison(out_dir, summary, tables)
