"""What ``forcectl check`` writes: ``check.json`` and ``report.md`` in its folder, the
Markdown summary for a CI page (``--markdown``) and the JUnit cases (``--junit``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from forcectl.check.junit import JUnitCase, write_junit
from forcectl.check.workflow import HEADER, CheckResult
from forcectl.errors import ForcectlError
from forcectl.report.document import Bullet, Document


def check_document(result: CheckResult) -> Document:
    """The summary: the verdict, the regressions first, then every row."""
    doc = Document("forcectl check")
    n_base = len({r.baseline for r in result.rows})
    failures = result.failures
    regressions = sum(not r.declared_limit for r in failures)
    broken = len(failures) - regressions
    verdict = ", ".join(
        [f"**{regressions} regression{'s' if regressions != 1 else ''}**"] * (regressions > 0)
        + [f"**{broken} declared limit{'s' if broken != 1 else ''} not held**"] * (broken > 0)
    )
    verdict = verdict or "**everything holds**"
    bullets: list[Bullet] = [
        f"{verdict}: {len(result.rows)} checks of {n_base} baselines in {result.wall_time:.0f} s",
        f"runs: `{result.out_dir / 'runs'}`",
    ]
    on = sorted(set(result.plants.values()))
    if on:
        asked = f" (`--plant {result.plant}`)" if result.plant is not None else ""
        bullets.append(f"plant{'s' if len(on) > 1 else ''}: {', '.join(on)}{asked}")
    if result.skipped:
        bullets.append(
            "not in the default set (`default: false`), not run: "
            + ", ".join(f"`{b.path}`" for b in result.skipped)
        )
    if result.updated:
        bullets.append("stored values updated in: " + ", ".join(f"`{p}`" for p in result.updated))
    if not broken and result.limits_not_held:  # without --strict: said, not failed
        bullets.append(("declared limits not held (`--strict` fails):", result.limits_not_held))
    doc.bullets(bullets)
    if failures:
        doc.section("Regressions")
        doc.table(
            ["baseline", "metric", "what"], [[r.baseline, r.metric, r.message] for r in failures]
        )
    doc.section("Checks")
    doc.table(HEADER, result.table)
    doc.paragraph(
        "Tolerances: `± a + r %` around the stored value; bounds are inclusive. "
        "Timings are never baselined."
    )
    return doc


def check_data(result: CheckResult) -> dict[str, Any]:
    """What ``check.json`` holds."""
    return {
        "exit_code": result.exit_code,
        "wall_time": result.wall_time,
        "plant": result.plant,
        "rows": [
            {
                "baseline": r.baseline,
                "metric": r.metric,
                "stored": r.stored,
                "now": r.now,
                "test": r.test,
                "verdict": r.verdict,
                "message": r.message,
            }
            for r in result.rows
        ],
        "runs": [
            {
                "label": r.label,
                "status": r.status,
                "exit_code": r.exit_code,
                "message": r.message,
                "out_dir": str(r.out_dir),
                "wall_time": r.wall_time,
                "plant": result.plants.get(r.label),
            }
            for r in result.reports
        ],
        "skipped": [str(b.path) for b in result.skipped],
        "updated": [str(p) for p in result.updated],
    }


def check_outputs(*outputs: Path | None) -> None:
    """A ``ForcectlError`` for an output file (``--junit``, ``--markdown``) whose folder
    does not exist: said before anything runs."""
    for out in outputs:
        if out is not None and not out.parent.is_dir():
            raise ForcectlError(f"{out}: the folder {out.parent} does not exist")


def write_check(
    result: CheckResult, markdown: Path | None = None, junit: Path | None = None
) -> Document:
    """``check.json`` and ``report.md`` in the check's folder; the same Markdown to
    ``markdown`` and the JUnit XML to ``junit`` too (an ``OSError`` becomes a
    ``ForcectlError``)."""
    doc = check_document(result)
    try:
        doc.write(result.out_dir, "check.json", check_data(result))
        if markdown is not None:
            markdown.write_text(doc.markdown(), encoding="utf-8")
        if junit is not None:
            write_junit(junit, "forcectl.check", junit_cases(result), wall_times(result))
    except OSError as exc:
        raise ForcectlError(f"cannot write the check's results: {exc}") from exc
    return doc


def junit_cases(result: CheckResult) -> list[JUnitCase]:
    """One case per row; a failure names the stored and current numbers and the test."""
    cases = []
    for r in result.rows:
        stored, now = r.cells()[2:4]
        failure = None
        if r.failed:
            failure = f"{r.metric}: {r.message} (stored {stored}, now {now}, test {r.test})"
        cases.append(JUnitCase(r.baseline, r.metric, failure))
    return cases


def wall_times(result: CheckResult) -> dict[str, float]:
    """[s] per baseline: its run's wall time (reported, never tested)."""
    return {r.label: r.wall_time for r in result.reports}
