"""``report.md`` and ``reproduction.json`` of ``forcectl reproduce``."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from forcectl.report.document import Document, fmt
from forcectl.reproduce.evidence import Finding
from forcectl.series.runs import RunReport

SUMMARY_HEADER = ["finding", "thesis", "verdict", "checks passed"]


def verdict_text(result: Any) -> str:
    outcome = result.outcome
    if outcome is None:
        return f"not judged: {result.beyond_plant}" if result.beyond_plant else "not judged"
    if outcome.holds is None:
        return "reported"
    return "holds" if outcome.holds else "does NOT hold"


def summary_rows(results: Sequence[Any]) -> list[list[str]]:
    rows = []
    for r in results:
        checks = r.outcome.checks if r.outcome is not None else {}
        passed = f"{sum(checks.values())}/{len(checks)}" if checks else "–"
        rows.append([r.finding.name, r.finding.figures, verdict_text(r), passed])
    return rows


def _figures(finding: Finding, out_dir: Path, outcome: Any) -> list[tuple[str, str]]:
    figures = [
        f for f in (outcome.figures if outcome is not None else []) if (out_dir / f[0]).is_file()
    ]
    for study in finding.studies:
        for name, caption in (
            ("force_time.png", "force against time"),
            ("force_s.png", "force against the path abscissa s"),
        ):
            if (out_dir / study.name / name).is_file():
                figures.append((f"{study.name}/{name}", f"{study.name}: {caption}."))
    return figures


def write_reproduction(
    out_dir: Path,
    results: Sequence[Any],
    reports: Sequence[RunReport],
    status: str,
    wall: float,
    quick: bool,
    header: dict[str, Any],
) -> None:
    doc = Document("The thesis, reproduced")
    size = "quick (CI-sized: a quarter of each circle)" if quick else "full"
    plants = ", ".join(header["plants"]) or "none run"
    asked = f"`--plant {header['plant']}`" if header["plant"] else "the tasks' own"
    doc.bullets(
        [
            f"plant: **{plants}** ({asked})",
            f"size: {size}; status: **{status}**; {len(reports)} runs in {fmt(wall)} s "
            f"({header['executor']['kind']}, {header['executor']['workers']} at once)",
            "Each finding is judged on orderings and ratios measured here; the thesis' robot "
            "(ABB FRIDA) and ours (the simulated Baxter) differ, so numbers are not compared "
            "one to one.",
        ]
    )
    doc.table(SUMMARY_HEADER, summary_rows(results))
    data: dict[str, Any] = {
        **header,
        "status": status,
        "quick": quick,
        "wall_time": wall,
        "findings": [],
    }
    for r in results:
        f = r.finding
        doc.section(f"{f.title} ({f.figures}): {verdict_text(r)}")
        doc.paragraph(f"**The thesis:** {f.claim}")
        entry: dict[str, Any] = {
            "name": f.name,
            "claim": f.claim,
            "verdict": verdict_text(r),
            "studies": [s.name for s in f.studies],
        }
        if r.outcome is None:
            doc.paragraph(f"Not judged: {r.problem}")
            entry["problem"] = r.problem
            entry["beyond_plant"] = bool(r.beyond_plant)
        else:
            o = r.outcome
            if not f.studies:
                doc.paragraph("Analytical: no run, whatever the plant.")
            doc.paragraph("**Measured here:**")
            doc.bullets(o.measured)
            if o.checks:
                doc.bullets([f"{'✓' if ok else '✗'} {name}" for name, ok in o.checks.items()])
            if o.note:
                doc.paragraph(o.note)
            entry.update(measured=o.measured, checks=o.checks, note=o.note)
        for study in f.studies:
            if (out_dir / study.name / "report.md").is_file():
                doc.paragraph(f"Runs: [`{study.name}/report.md`]({study.name}/report.md)")
        for file, caption in _figures(f, out_dir, r.outcome):
            doc.figure(file, caption)
        data["findings"].append(entry)
    doc.write(out_dir, "reproduction.json", data)
