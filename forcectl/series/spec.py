"""Sweep files: the task, fixed overrides, the axes, the metrics and figures of the report.

```yaml
task: ../tasks/wipe_circle.yaml           # relative to this file
name: delta1                              # default: this file's name
set: {phases.wipe.path.circle.turns: 0.1, scene.waviness: {amplitude: 0.005, k: 2}}
mode: product                             # or zip: the i-th values together
axes:
  - key: phases.wipe.force.delta1
    values: [0.03, 0.3]
    labels: [fast, slow]                  # optional, one per value
metrics: [phases.wipe.force.steady_mean_abs_error]    # dotted paths into summary.json
figures: [force_time, force_s]
```

Errors name the file, the line and the field, as task files' do.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Literal

from pydantic import Field, model_validator

from forcectl.series.figures import OVERLAYS
from forcectl.series.plan import Axis, SweepPlan, safe_name, yaml_text
from forcectl.spec.base import Strict
from forcectl.spec.load import located_error, validate
from forcectl.spec.yamlload import LocatedDocument, format_loc

if TYPE_CHECKING:
    FigureName = str
else:
    FigureName = Literal[tuple(OVERLAYS)]

DEFAULT_METRICS = (
    "phases.*.force.steady_mean_abs_error",
    "phases.*.force.error_rms",
    "contact_peak",
)
"""What the report tabulates and plots when the sweep names no metrics."""
DEFAULT_FIGURES = ("force_time", "force_s")


class AxisSpec(Strict):
    key: str = Field(min_length=1)
    """A ``--set`` key (``phases.wipe.force.delta1``); with ``sets``, the axis' name."""
    values: list[Any] | None = Field(None, min_length=1)
    """The key's values."""
    sets: list[dict[str, Any]] | None = Field(None, min_length=1)
    """Instead of ``values``, a variant axis: each value a set of overrides,
    ``{dotted.key: value}``, made together (fixed against estimated gains); needs
    ``labels``."""
    labels: list[str] | None = None
    """One per value: the points' names in the tables, and of their run folders (default:
    ``key=value``; the axes' parts apart by ``,``, in a folder's name by ``_``)."""

    @model_validator(mode="after")
    def _labels(self) -> AxisSpec:
        if (self.values is None) == (self.sets is None):
            raise ValueError("an axis has either values or sets")
        if self.sets is not None:
            if self.labels is None:
                raise ValueError("an axis of sets needs labels, one per set")
            if any(not s for s in self.sets):
                raise ValueError("a set needs at least one override")
        if self.labels is None:
            return self
        count = len(self.values if self.values is not None else self.sets or [])
        if len(self.labels) != count:
            raise ValueError(f"{len(self.labels)} labels for {count} values")
        for label in self.labels:
            if safe_name(label) != label:
                raise ValueError(f"label {label!r}: use letters, digits and . _ = + - only")
        duplicates = sorted({x for x in self.labels if self.labels.count(x) > 1})
        if duplicates:
            raise ValueError(f"duplicate labels: {', '.join(duplicates)}")
        return self


class SweepSpec(Strict):
    """A series of runs of one task over a grid of parameters."""

    task: str
    """The task file, relative to this file."""
    name: str | None = None
    """In the output folder's name, ``sweep-<name>-<UTC time>`` (default: the file's)."""
    set: dict[str, Any] = Field(default_factory=dict)
    """Fixed overrides, ``{dotted.key: value}`` as ``--set`` takes them."""
    mode: Literal["product", "zip"] = "product"
    """``product``: every combination; ``zip``: the axes' i-th values together."""
    axes: list[AxisSpec] = Field(min_length=1)
    metrics: list[str] = Field(default_factory=lambda: list(DEFAULT_METRICS))
    """Dotted paths into summary.json (``*`` matches any part) to tabulate and plot
    against each swept parameter."""
    figures: list[FigureName] = Field(default_factory=lambda: list(DEFAULT_FIGURES))
    """Overlays of every run: ``force_time``, ``force_s`` (Fig. 5.8–5.17),
    ``path_error``."""


def is_sweep_file(doc: LocatedDocument) -> bool:
    """A sweep file names a ``task``; a task file has ``phases``."""
    return isinstance(doc.data, dict) and "task" in doc.data and "phases" not in doc.data


def plan_from_file(
    doc: LocatedDocument, overrides: tuple[str, ...] = (), name: str | None = None
) -> SweepPlan:
    """The plan a sweep file declares; ``overrides`` (``--set``) come after its own."""
    spec = validate(SweepSpec, doc)
    task = doc.path.parent / spec.task
    if not task.is_file():
        raise located_error(doc, ("task",), f"task file {task} not found")

    def where(*loc: str | int) -> str:
        return f"{doc.path}:{doc.line_of(loc)}: {format_loc(loc)}"

    fixed = tuple(f"{k}={yaml_text(v)}" for k, v in spec.set.items()) + overrides
    fixed_where = tuple(where("set", k) for k in spec.set) + tuple(f"--set {o}" for o in overrides)
    axes = tuple(
        Axis(
            a.key,
            tuple(a.values) if a.values is not None else tuple(a.labels or ()),  # a set: its label
            tuple(a.labels) if a.labels else None,
            where("axes", i, "key"),
            tuple(
                where("axes", i, "values" if a.sets is None else "sets", j)
                for j in range(len(a.values or a.sets or ()))
            ),
            sets=tuple(a.sets) if a.sets is not None else None,
        )
        for i, a in enumerate(spec.axes)
    )
    return SweepPlan(
        safe_name(name or spec.name or doc.path.stem),
        task,
        fixed,
        axes,
        spec.mode,
        tuple(spec.metrics),
        tuple(spec.figures),
        doc.path,
        fixed_where,
        where("metrics"),
    )
