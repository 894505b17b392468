"""``forcectl check``: rerun the baselines' tasks and test their metrics.

Every baseline is read and its task loaded, overridden and compiled before anything runs,
so bad input fails up front (``SpecError``, nothing written). The runs go through the
sweep executors (``forcectl.series.executors``) into ``results/check-<UTC time>/runs/
<baseline>/``, each an ordinary run folder. Each baseline gives one row per metric, after
a first row that its run completed; ``--update`` writes the values of this run into the
baseline files (``baseline_update``) and keeps their tolerances, bounds and comments.
"""

from __future__ import annotations

import difflib
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from forcectl.check.baseline import IDENTIFICATION, Baseline, MetricSpec, load_baselines
from forcectl.check.baseline_update import format_value, rewrite_values
from forcectl.check.friction import identification_metrics
from forcectl.errors import ForcectlError
from forcectl.report.checks import FAIL as CHECK_FAILED
from forcectl.report.checks import NOT_APPLICABLE, failed_checks
from forcectl.report.document import fmt
from forcectl.report.run_report import check_line
from forcectl.run.outcome import EXIT_LIMIT_NOT_HELD
from forcectl.run.session import new_run_dir
from forcectl.series.executors import execute
from forcectl.series.plant import check_plant_name
from forcectl.series.runs import RunReport, RunRequest

PASS, FAIL, UPDATED = "pass", "FAIL", "updated"
OUTCOME = "outcome.status"
"""The first row of every baseline: its run must complete."""
COMPLETED = "completed"
HEADER = ["baseline", "metric", "stored", "now", "tolerance", "verdict"]

CheckProgress = Callable[[int, int, list[str]], None]
"""``progress(done, total, running)``: runs finished, runs in all, labels running now."""


def baselines_dir() -> Path:
    """``results/baselines`` here, else in the checkout this forcectl was installed from."""
    here = Path("results") / "baselines"
    checkout = Path(__file__).resolve().parents[2] / "results" / "baselines"
    return here if here.is_dir() or not checkout.is_dir() else checkout


def select_baselines(
    paths: Sequence[Path], plant: str | None = None
) -> tuple[list[Baseline], list[Baseline]]:
    """The baselines to run and those skipped: the named files (a folder: its ``*.yaml``
    in the default set), or, with none named, the default set of ``baselines_dir()``;
    ``plant`` (``--plant``): only those on that plant, and a file named that is on another
    is an error. Each is loaded and its task compiled here."""
    check_plant_name(plant)
    files: list[tuple[Path, bool]] = []  # (file, named explicitly)
    for path in paths or [baselines_dir()]:
        if path.is_dir():
            found = sorted(path.glob("*.yaml"))
            if not found:
                raise ForcectlError(f"{path}: no baseline files (*.yaml)")
            files += [(f, False) for f in found]
        else:
            files.append((path, True))
    chosen: list[Baseline] = []
    skipped: list[Baseline] = []
    for path, named in files:
        for baseline in load_baselines(path):
            if plant is not None and baseline.plant != plant:
                if named:
                    raise ForcectlError(
                        f"{path}: a baseline on the {baseline.plant} plant; --plant {plant} "
                        f"runs the baselines on the {plant} plant"
                    )
                continue
            (chosen if named or baseline.spec.default else skipped).append(baseline)
    seen: dict[str, Path] = {}
    for b in chosen:
        if b.name in seen:
            raise ForcectlError(f"two baselines named {b.name!r}: {seen[b.name]} and {b.path}")
        seen[b.name] = b.path
    if not chosen and plant is not None and not skipped:
        raise ForcectlError(f"no baseline on the {plant} plant to run")
    if not chosen:
        raise ForcectlError("no baseline to run: every one found is 'default: false'")
    return chosen, skipped


@dataclass(frozen=True)
class Row:
    """One test of one baseline, as the table, the JUnit file and check.json show it."""

    baseline: str
    metric: str
    stored: float | str | None
    now: float | str | None
    test: str
    verdict: str
    message: str = ""
    """Why it failed, with the numbers (empty when it passed)."""
    declared_limit: bool = False
    """A declared limit of the run (``--strict``: summary.json ``checks``), not a metric
    of the baseline."""

    @property
    def failed(self) -> bool:
        return self.verdict == FAIL

    def cells(self) -> list[str]:
        stored, now = _pair(self.stored, self.now)
        return [self.baseline, self.metric, stored, now, self.test, self.verdict]


def _pair(stored: float | str | None, now: float | str | None) -> tuple[str, str]:
    """Both numbers with as many digits (4 at least, 12 at most) as it takes to tell them
    apart, unless they differ by rounding only (1e-12 relative)."""

    def text(v: float | str | None, digits: int) -> str:
        return v if isinstance(v, str) else fmt(v, digits=digits)

    digits = 4
    if isinstance(stored, float | int) and isinstance(now, float | int):
        apart = abs(stored - now) > 1e-12 * max(abs(stored), abs(now))
        while apart and text(stored, digits) == text(now, digits) and digits < 12:
            digits += 1
    return text(stored, digits), text(now, digits)


@dataclass
class CheckResult:
    out_dir: Path
    rows: list[Row]
    reports: list[RunReport]
    skipped: list[Baseline]
    """Baselines found but not in the default set (``default: false``), not run."""
    updated: list[Path] = field(default_factory=list)
    """Baseline files rewritten by ``--update``."""
    wall_time: float = 0.0
    """[s], the whole check."""
    plant: str | None = None
    """``--plant``: only the baselines on this plant ran; None: every plant's."""
    plants: dict[str, str] = field(default_factory=dict)
    """The plant of each baseline's run, by its name."""

    @property
    def failures(self) -> list[Row]:
        return [r for r in self.rows if r.failed]

    @property
    def exit_code(self) -> int:
        """0: everything holds; 1: a regression; 4: (``--strict``) no regression, but a
        run broke a declared limit."""
        if any(not r.declared_limit for r in self.failures):
            return 1
        return EXIT_LIMIT_NOT_HELD if self.failures else 0

    @property
    def limits_not_held(self) -> list[str]:
        """A line per declared limit a run broke (``--strict`` or not)."""
        return [
            f"{r.label}: {check_line(name, c)}"
            for r in self.reports
            for name, c in failed_checks(r.metrics).items()
        ]

    @property
    def table(self) -> list[list[str]]:
        return [r.cells() for r in self.rows]


def is_number(value: object) -> bool:
    """A finite int or float (not a bool): what a metric must be to be tested."""
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


class _Missing(ForcectlError):
    """A metric path that the run's metrics do not have."""


def lookup(metrics: dict[str, Any], metric: str) -> Any:
    """The value at the dotted path ``metric``; ``_Missing`` naming the nearest paths."""
    node: Any = metrics
    for part in metric.split("."):
        if not isinstance(node, dict) or part not in node:
            near = difflib.get_close_matches(metric, list(_paths(metrics)), n=1, cutoff=0.6)
            hint = f"; did you mean {near[0]}?" if near else ""
            raise _Missing(f"no such metric in the run's summary{hint}")
        node = node[part]
    if isinstance(node, dict):
        raise _Missing(f"a group of metrics, not one: {', '.join(node)}")
    return node


def _paths(node: Any, prefix: str = "") -> list[str]:
    """Every dotted path to a number in ``node``."""
    if isinstance(node, dict):
        return [p for k, v in node.items() for p in _paths(v, f"{prefix}{k}.")]
    return [prefix[:-1]] if is_number(node) or node is None else []


def evaluate(spec: MetricSpec, now: float) -> tuple[bool, str]:
    """Whether ``now`` passes the test, and if not, why (with the numbers)."""
    if spec.value is not None and spec.has_tolerance:
        allowed = spec.allowed(spec.value)
        off = abs(now - spec.value)
        if not off <= allowed * (1 + 1e-12):  # inclusive, also after rounding
            return False, (
                f"now {now:.6g}, stored {spec.value:.6g}: off by {off:.3g} > {allowed:.3g} allowed"
            )
    if spec.min is not None and not now >= spec.min:
        return False, f"now {now:.6g} < min {spec.min:g}"
    if spec.max is not None and not now <= spec.max:
        return False, f"now {now:.6g} > max {spec.max:g}"
    return True, ""


def check_baseline(
    baseline: Baseline,
    report: RunReport,
    metrics: dict[str, Any] | None,
    update: bool = False,
    identify_error: str = "",
) -> tuple[list[Row], dict[str, str]]:
    """The rows of one baseline, and (``update``) the new stored values as text.
    ``identify_error``: why the ``identification.*`` metrics are missing, if they are."""
    status = report.status if metrics is not None else f"{report.status} (no summary)"
    completed = report.status == COMPLETED and metrics is not None
    why = "" if completed else f"run {report.status} (exit {report.exit_code}): {report.message}"
    rows = [
        Row(
            baseline.name,
            OUTCOME,
            COMPLETED,
            status,
            "= completed",
            PASS if completed else FAIL,
            why,
        )
    ]
    values: dict[str, str] = {}
    for metric, spec in baseline.metrics.items():
        stored = spec.value
        try:
            now = lookup(metrics, metric) if metrics is not None else None
        except _Missing as exc:
            failed = why or (identify_error if metric.startswith(IDENTIFICATION + ".") else "")
            if not failed:  # the metric is wrong, not the run
                raise baseline.error(metric, str(exc)) from None
            rows.append(Row(baseline.name, metric, stored, None, spec.describe(), FAIL, failed))
            continue
        if now is not None and not is_number(now):
            if isinstance(now, float) and math.isnan(now):
                now = None
            else:
                raise baseline.error(metric, f"not a number in the run's summary ({now!r})")
        if now is None:
            message = why or "no value in this run (NaN)"
            rows.append(Row(baseline.name, metric, stored, None, spec.describe(), FAIL, message))
            continue
        now = float(now)
        verdict = PASS
        if update and completed and spec.has_tolerance:
            text = format_value(now, spec.allowed(now))
            values[metric] = text
            if stored is None or float(text) != stored:
                verdict, stored = UPDATED, float(text)
            spec = spec.model_copy(update={"value": float(text)})
        ok, message = evaluate(spec, now)
        verdict = verdict if ok else FAIL
        rows.append(Row(baseline.name, metric, stored, now, spec.describe(), verdict, message))
    return rows, values


def limit_rows(baseline: Baseline, metrics: dict[str, Any] | None) -> list[Row]:
    """``--strict``: a row per declared limit that applies to the run (``checks.<name>``:
    the limit, the worst value, held within its tolerance or not)."""
    rows = []
    for name, c in ((metrics or {}).get("checks") or {}).items():
        if c.get("status") == NOT_APPLICABLE:
            continue
        failed = c.get("status") == CHECK_FAILED
        rows.append(
            Row(
                baseline.name,
                f"checks.{name}",
                c.get("limit"),
                c.get("worst"),
                f"held, ± {fmt(c.get('tolerance'))}",
                FAIL if failed else PASS,
                check_line(name, c) if failed else "",
                declared_limit=True,
            )
        )
    return rows


def run_check(
    baselines: Sequence[Baseline],
    skipped: Sequence[Baseline],
    results: Path,
    workers: int | None = None,
    update: bool = False,
    progress: CheckProgress | None = None,
    strict: bool = False,
    plant: str | None = None,
) -> CheckResult:
    """Run every baseline's task on its plant, test its metrics, and (``update``) store the
    new values; ``strict``: also test every declared limit of its run (``limit_rows``).
    ``plant``: the ``--plant`` that chose them (``select_baselines``), for the record."""
    if not update:
        for b in baselines:
            for metric, spec in b.metrics.items():
                if spec.has_tolerance and spec.value is None:
                    raise b.error(metric, "no stored value yet: store one with --update")
    start = time.perf_counter()
    out_dir = new_run_dir(results, "check")
    requests = [
        RunRequest(b.name, b.task.path, b.overrides, out_dir / "runs" / b.name, b.spec.plant)
        for b in baselines
    ]
    running: list[str] = []
    done = 0

    def on_start(label: str) -> None:
        running.append(label)
        if progress is not None:
            progress(done, len(requests), list(running))

    def on_done(report: RunReport) -> None:
        nonlocal done
        done += 1
        if report.label in running:
            running.remove(report.label)
        if progress is not None:
            progress(done, len(requests), list(running))

    reports = execute(requests, workers=workers, on_start=on_start, on_done=on_done)
    by_label = {r.label: r for r in reports}
    rows: list[Row] = []
    updates: list[tuple[Baseline, dict[str, str]]] = []
    for b in baselines:
        report = by_label[b.name]
        metrics, trouble = _with_identification(b, report, out_dir)
        b_rows, values = check_baseline(b, report, metrics, update, trouble)
        rows += b_rows + (limit_rows(b, report.metrics) if strict else [])
        if values:
            updates.append((b, values))
    updated = []
    for b, values in updates:  # every baseline checked first: a bad metric writes nothing
        rewrite_values(b.path, values, b.section)
        if b.path not in updated:
            updated.append(b.path)
    wall = time.perf_counter() - start
    plants = {b.name: b.plant for b in baselines}
    return CheckResult(out_dir, rows, reports, list(skipped), updated, wall, plant, plants)


def _with_identification(
    baseline: Baseline, report: RunReport, out_dir: Path
) -> tuple[dict[str, Any] | None, str]:
    """The run's metrics, with ``identification`` for a baseline with ``identify_friction``;
    and why the identification failed, if it did (a regression: the truth file was read
    up front)."""
    metrics = report.metrics
    spec = baseline.spec.identify_friction
    if metrics is None or spec is None or baseline.truth is None:
        return metrics, ""
    try:
        found = identification_metrics(
            report.out_dir / "log.mcap",
            baseline.truth,
            spec.excited,
            out_dir / "identify" / baseline.name,
        )
    except ForcectlError as exc:
        return metrics, f"identification failed: {exc}"
    return {**metrics, IDENTIFICATION: found}, ""
