"""Baseline files (``results/baselines/<name>.yaml``): a task and its overrides, or a sweep
file, and the metrics of its runs that must hold, each around a stored value or within
bounds. A sweep baseline holds its metrics per point (``points: {<label>: {…}}``) and
becomes one baseline per point, named ``<file>/<label>``.

A metric is a dotted path into the run's ``summary.json`` (``phases.wipe.force.error_rms``);
a baseline with ``identify_friction`` also has ``identification.*``, the friction fitted to
the run's log against the true friction (``forcectl.check.workflow``). Timings
(``compute_time_us``) are never baselined: the machines are noisy.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Annotated, Any

from pydantic import BeforeValidator, Field, field_validator, model_validator

from forcectl.errors import ForcectlError, SpecError
from forcectl.estimation.friction import load_friction
from forcectl.series.plant import check_plant_name, load_on_plant, plant_of
from forcectl.spec.base import Strict
from forcectl.spec.load import LoadedTask, load_task, located_error, validate
from forcectl.spec.plant import PLANTS
from forcectl.spec.yamlload import LocatedDocument, load_yaml
from forcectl.stack import CompiledTask, compile_task

_NUMBER = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?")


def _yaml12_number(value: Any) -> Any:
    """``1e-4``: a number in YAML 1.2, a string to PyYAML (YAML 1.1 wants ``1.0e-4``)."""
    return float(value) if isinstance(value, str) and _NUMBER.fullmatch(value) else value


Number = Annotated[float, BeforeValidator(_yaml12_number), Field(allow_inf_nan=False, strict=True)]
NonNegativeNumber = Annotated[
    float, BeforeValidator(_yaml12_number), Field(ge=0, allow_inf_nan=False, strict=True)
]

TIMINGS = ("compute_time_us", "checks.cycle_budget")
"""Summary groups that are wall-clock timings: never baselined as absolute numbers."""
IDENTIFICATION = "identification"
"""The metrics group a baseline with ``identify_friction`` adds (not in summary.json)."""


class MetricSpec(Strict):
    """One metric's test: ``|now − value| ≤ abs + rel·|value|`` around a stored value,
    and/or bounds ``min ≤ now ≤ max``."""

    value: Number | None = None
    """The stored value (``forcectl check --update`` writes it)."""
    abs: NonNegativeNumber | None = None
    """Absolute tolerance around ``value``, in the metric's unit."""
    rel: NonNegativeNumber | None = None
    """Relative tolerance around ``value`` (0.05 = 5 %)."""
    min: Number | None = None
    """Lower bound, inclusive."""
    max: Number | None = None
    """Upper bound, inclusive."""

    @model_validator(mode="after")
    def _a_test(self) -> MetricSpec:
        tolerance = self.abs is not None or self.rel is not None
        if self.value is not None and not tolerance:
            raise ValueError("a stored value needs a tolerance: abs or rel")
        if not tolerance and self.min is None and self.max is None:
            raise ValueError("give a tolerance (value with abs or rel) or a bound (min, max)")
        if self.min is not None and self.max is not None and self.min > self.max:
            raise ValueError(f"min {self.min} is above max {self.max}")
        return self

    @property
    def has_tolerance(self) -> bool:
        return self.abs is not None or self.rel is not None

    def allowed(self, value: float) -> float:
        """The largest ``|now − value|`` that passes."""
        return (self.abs or 0.0) + (self.rel or 0.0) * abs(value)

    def describe(self) -> str:
        """The test as the table prints it: ``± 0.01 + 5 %``, ``≤ 0.0004``, ``≥ 0``."""
        parts = []
        if self.has_tolerance:
            tol = [_num(self.abs) if self.abs is not None else "", _percent(self.rel)]
            parts.append("± " + " + ".join(t for t in tol if t))
        if self.min is not None and self.max is not None:
            parts.append(f"in [{_num(self.min)}, {_num(self.max)}]")
        elif self.min is not None:
            parts.append(f"≥ {_num(self.min)}")
        elif self.max is not None:
            parts.append(f"≤ {_num(self.max)}")
        return ", ".join(parts)


def _num(x: float) -> str:
    """A limit as written in the file (up to 12 significant digits: 1.000001 stays so)."""
    return f"{x:.12g}"


def _percent(rel: float | None) -> str:
    return "" if rel is None else f"{_num(100 * rel)} %"


class IdentifyFrictionSpec(Strict):
    """Fit the friction model (6.11–6.12) to the run's log and compare it with the truth."""

    truth: str
    """The true friction file, relative to the baseline file."""
    excited: Annotated[float, Field(gt=0, allow_inf_nan=False, strict=True)] = 0.015
    """A parameter counts as excited when its standard error is below this fraction of
    its value (a 5 % error is then more than 3 standard errors)."""


class BaselineSpec(Strict):
    task: str | None = None
    """The task file, relative to the baseline file (or ``sweep``)."""
    sweep: str | None = None
    """Or a sweep file (``forcectl schema --sweep``), relative to the baseline file."""
    overrides: tuple[str, ...] = ()
    """``dotted.key=value`` assignments, as ``--set`` takes them (after a sweep's own)."""
    plant: str | None = None
    """The plant its run is on, ``kinematic`` or ``mujoco``, as ``forcectl run --plant``
    sets it (``series.plant``); without it, its task's own."""
    default: bool = True
    """In the default set (``forcectl check`` without arguments); ``false`` for a baseline
    too slow for every CI run, which runs when named."""
    identify_friction: IdentifyFrictionSpec | None = None
    metrics: dict[str, MetricSpec] | None = Field(default=None, min_length=1)
    """A task's: dotted path into the run's summary.json -> its test."""
    points: dict[str, dict[str, MetricSpec]] | None = Field(default=None, min_length=1)
    """A sweep's: point label -> its metrics, as ``metrics``."""

    @field_validator("plant")
    @classmethod
    def _a_plant(cls, plant: str | None) -> str | None:
        try:
            check_plant_name(plant)
        except SpecError:
            raise ValueError(f"a plant is one of {', '.join(PLANTS)}, not {plant!r}") from None
        return plant

    @model_validator(mode="after")
    def _task_or_sweep(self) -> BaselineSpec:
        if (self.task is None) == (self.sweep is None):
            raise ValueError("a baseline names exactly one of 'task' or 'sweep'")
        if self.task is not None and not self.metrics:
            raise ValueError("a task baseline needs 'metrics'")
        if self.sweep is not None:
            if not self.points or self.metrics is not None:
                raise ValueError("a sweep baseline holds its metrics per point: 'points'")
            if self.identify_friction is not None:
                raise ValueError("identify_friction applies to a task baseline")
            empty = [label for label, m in self.points.items() if not m]
            if empty:
                raise ValueError(f"point {empty[0]!r} has no metrics")
        return self


@dataclass(frozen=True)
class Baseline:
    """A validated baseline file with its task loaded, overridden and compiled."""

    name: str
    """The file's stem: the label of its run and of its rows."""
    path: Path
    spec: BaselineSpec
    doc: LocatedDocument
    task: LoadedTask
    truth: Path | None
    """The true friction file (``identify_friction``), resolved."""
    metrics: dict[str, MetricSpec] = field(default_factory=dict)
    """Metric path -> its test (a sweep point's, for a sweep baseline)."""
    overrides: tuple[str, ...] = ()
    """Every override of its run (a sweep point's own, then the baseline's)."""
    section: tuple[str, ...] = ("metrics",)
    """Where ``metrics`` sit in the file (``("points", label)`` for a sweep point)."""

    @property
    def plant(self) -> str:
        """The plant its run is on: ``kinematic`` or ``mujoco``."""
        return plant_of(self.task)

    def error(self, metric: str, message: str) -> SpecError:
        """A ``SpecError`` at the line of ``metric`` in the baseline file."""
        return located_error(self.doc, (*self.section, metric), message)


def load_baselines(path: Path) -> list[Baseline]:
    """A baseline file's baselines: one for a task, one per point for a sweep. Everything
    is loaded and compiled here (``SpecError``, one line)."""
    doc = load_yaml(path)
    spec = validate(BaselineSpec, doc)
    if spec.sweep is None:
        return [load_baseline(path)]
    from forcectl.series.plan import check_points
    from forcectl.series.spec import plan_from_file

    sweep_path = (path.parent / spec.sweep).resolve()
    if not sweep_path.is_file():
        raise located_error(doc, ("sweep",), f"sweep file {sweep_path} not found")
    try:
        plan = plan_from_file(load_yaml(sweep_path), tuple(spec.overrides))
        plan = replace(plan, plant=spec.plant)
        points = {p.label: p for p in plan.points()}
        check_points(plan, list(points.values()))
    except ForcectlError as exc:
        raise located_error(doc, ("sweep",), f"the sweep does not load: {exc}") from None
    assert spec.points is not None
    out = []
    for label, metrics in spec.points.items():
        if label not in points:
            near = difflib.get_close_matches(label, list(points), n=1)
            hint = f"; did you mean {near[0]!r}?" if near else f"; its points: {', '.join(points)}"
            raise located_error(doc, ("points", label), f"the sweep has no point {label!r}{hint}")
        point = points[label]
        task = load_on_plant(plan.task, point.overrides, spec.plant)
        baseline = Baseline(
            f"{path.stem}/{label}",
            path,
            spec,
            doc,
            task,
            None,
            metrics,
            point.overrides,
            ("points", label),
        )
        _check_metrics(baseline, compile_task(task))
        out.append(baseline)
    return out


def load_baseline(path: Path) -> Baseline:
    """Read and validate a baseline file, then load, override and compile its task, so
    that every input is checked before anything runs (``SpecError``, one line)."""
    doc = load_yaml(path)
    spec = validate(BaselineSpec, doc)
    if spec.task is None:
        raise located_error(doc, ("sweep",), "a sweep baseline: read it with load_baselines")
    task_path = (path.parent / spec.task).resolve()
    if not task_path.is_file():
        raise located_error(doc, ("task",), f"task file {task_path} not found")
    try:
        task = load_on_plant(task_path, spec.overrides, spec.plant)
        compiled: CompiledTask = compile_task(task)
    except SpecError as exc:
        if spec.plant is not None and _compiles(task_path, spec.overrides):
            raise located_error(doc, ("plant",), f"on the {spec.plant} plant: {exc}") from None
        if spec.overrides and _loads(task_path):
            raise located_error(doc, ("overrides",), f"with these overrides: {exc}") from None
        raise located_error(doc, ("task",), f"the task does not load: {exc}") from None
    assert spec.metrics is not None
    truth = None
    if spec.identify_friction is not None:
        truth = (path.parent / spec.identify_friction.truth).resolve()
        if not truth.is_file():
            raise located_error(
                doc, ("identify_friction", "truth"), f"friction file {truth} not found"
            )
        try:
            load_friction(truth)
        except SpecError as exc:
            raise located_error(doc, ("identify_friction", "truth"), str(exc)) from None
    baseline = Baseline(path.stem, path, spec, doc, task, truth, spec.metrics, spec.overrides)
    _check_metrics(baseline, compiled)
    return baseline


def _check_metrics(baseline: Baseline, compiled: CompiledTask) -> None:
    """Metric paths that cannot be in the run's summary: timings, unknown phases,
    ``identification.*`` without ``identify_friction``."""
    phases = [p.name for p in compiled.phases]
    for metric in baseline.metrics:
        parts = metric.split(".")
        if any(f"{metric}.".startswith(f"{group}.") for group in TIMINGS):
            raise baseline.error(
                metric, "timings are never baselined as absolute numbers (the machines are noisy)"
            )
        if parts[0] == "phases" and (len(parts) < 3 or parts[1] not in phases):
            raise baseline.error(
                metric, f"expected phases.<phase>.<metric>, <phase> one of {', '.join(phases)}"
            )
        if parts[0] == IDENTIFICATION and baseline.spec.identify_friction is None:
            raise baseline.error(metric, "identification.* needs identify_friction: {truth: …}")


def _loads(task: Path) -> bool:
    """Whether the task file loads on its own (to tell its errors from its overrides')."""
    try:
        load_task(task)
    except SpecError:
        return False
    return True


def _compiles(task: Path, overrides: Sequence[str]) -> bool:
    """Whether the task compiles with ``overrides`` on its own plant (to tell a plant's
    refusal from the task's errors)."""
    try:
        compile_task(load_task(task, overrides))
    except SpecError:
        return False
    return True
