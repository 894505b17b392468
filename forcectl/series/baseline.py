"""Baseline files (``results/baselines/<name>.yaml``): a task, its overrides, and the
metrics of its run that must hold, each around a stored value or within bounds.

A metric is a dotted path into the run's ``summary.json`` (``phases.wipe.force.error_rms``);
a baseline with ``identify_friction`` also has ``identification.*``, the friction fitted to
the run's log against the true friction (``forcectl.series.check``). Timings
(``compute_time``) are never baselined: the machines are noisy.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

from pydantic import BeforeValidator, Field, model_validator

from forcectl.errors import SpecError
from forcectl.estimation.friction import load_friction
from forcectl.spec.base import Strict
from forcectl.spec.load import LoadedTask, load_task, located_error, validate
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

TIMINGS = ("compute_time",)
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
    task: str
    """The task file, relative to the baseline file."""
    overrides: tuple[str, ...] = ()
    """``dotted.key=value`` assignments, as ``--set`` takes them."""
    default: bool = True
    """In the default set (``forcectl check`` without arguments); ``false`` for a baseline
    too slow for every CI run, which runs when named."""
    identify_friction: IdentifyFrictionSpec | None = None
    metrics: dict[str, MetricSpec] = Field(min_length=1)
    """Dotted path into the run's summary.json -> its test."""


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

    def error(self, metric: str, message: str) -> SpecError:
        """A ``SpecError`` at the line of ``metric`` in the baseline file."""
        return located_error(self.doc, ("metrics", metric), message)


def load_baseline(path: Path) -> Baseline:
    """Read and validate a baseline file, then load, override and compile its task, so
    that every input is checked before anything runs (``SpecError``, one line)."""
    doc = load_yaml(path)
    spec = validate(BaselineSpec, doc)
    task_path = (path.parent / spec.task).resolve()
    if not task_path.is_file():
        raise located_error(doc, ("task",), f"task file {task_path} not found")
    try:
        task = load_task(task_path, spec.overrides)
        compiled: CompiledTask = compile_task(task)
    except SpecError as exc:
        if spec.overrides and _loads(task_path):
            raise located_error(doc, ("overrides",), f"with these overrides: {exc}") from None
        raise located_error(doc, ("task",), f"the task does not load: {exc}") from None
    phases = [p.name for p in compiled.phases]
    for metric in spec.metrics:
        parts = metric.split(".")
        if parts[0] in TIMINGS:
            raise located_error(
                doc,
                ("metrics", metric),
                "timings are never baselined as absolute numbers (the machines are noisy)",
            )
        if parts[0] == "phases" and (len(parts) < 3 or parts[1] not in phases):
            raise located_error(
                doc,
                ("metrics", metric),
                f"expected phases.<phase>.<metric>, <phase> one of {', '.join(phases)}",
            )
        if parts[0] == IDENTIFICATION and spec.identify_friction is None:
            raise located_error(
                doc, ("metrics", metric), "identification.* needs identify_friction: {truth: …}"
            )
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
    return Baseline(path.stem, path, spec, doc, task, truth)


def _loads(task: Path) -> bool:
    """Whether the task file loads on its own (to tell its errors from its overrides')."""
    try:
        load_task(task)
    except SpecError:
        return False
    return True
