"""A sweep's plan: the task, fixed overrides, the axes and the points they span.

Axes come from ``--grid KEY=v1,v2,…`` or a sweep file; a point is one value per axis,
turned into ``--set`` overrides. Every key is checked against the task before anything
runs (an unknown key names the nearest valid one), and every point is loaded, overridden
and compiled (``check_points``): a bad point fails the sweep up front, naming the point
and the field.
"""

from __future__ import annotations

import hashlib
import itertools
import math
import re
import unicodedata
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from forcectl.errors import ForcectlError, SpecError
from forcectl.series.plant import load_on_plant
from forcectl.spec.keys import check_key, nearest
from forcectl.spec.load import LoadedTask, load_task
from forcectl.stack import CompiledTask, compile_task


@dataclass(frozen=True)
class Axis:
    key: str
    """A ``--set`` key."""
    values: tuple[Any, ...]
    labels: tuple[str, ...] | None = None
    """One per value (a sweep file's), else made from the values."""
    where: str = ""
    """Where the axis was declared, for errors (``--grid KEY``, ``file:line: axes[0]``)."""
    value_where: tuple[str, ...] = ()
    """The same, per value."""
    sets: tuple[dict[str, Any], ...] | None = None
    """A variant axis: per value (its label), the ``{dotted.key: value}`` overrides it
    sets together (``key`` then names the axis only); None: ``key=value``."""


@dataclass(frozen=True)
class Point:
    label: str
    params: dict[str, Any]
    """``{axis key: value}``"""
    overrides: tuple[str, ...]
    """The fixed overrides, then one per axis."""
    where: tuple[str, ...] = ()
    """Where each of its values was declared."""

    @property
    def folder(self) -> str:
        """Its run folder under ``runs/``: the label as a file name (``safe_name``), its
        parts apart by ``_`` (``flat,δ1 0.03 s`` -> ``flat_delta1_0.03_s``); tables and
        reports name the point by its label."""
        return safe_name(self.label, "_")


@dataclass(frozen=True)
class SweepPlan:
    name: str
    task: Path
    fixed: tuple[str, ...]
    """``--set`` overrides common to every point."""
    axes: tuple[Axis, ...]
    mode: str = "product"
    metrics: tuple[str, ...] = ()
    """Patterns (``fnmatch``) over the flattened summary keys, for the report."""
    figures: tuple[str, ...] = ()
    sweep_file: Path | None = None
    fixed_where: tuple[str, ...] = field(default=())
    metrics_where: str = "metrics"
    plant: str | None = None
    """``--plant``: every point on this plant (``series.plant``); None: the task's own."""

    def points(self) -> list[Point]:
        """Every point: the product of the axes (the first varies slowest), or with
        ``mode`` zip the i-th value of every axis together."""
        if not self.axes:
            raise ForcectlError("nothing to sweep: give --grid KEY=v1,v2,… or a sweep file")
        for axis in self.axes:
            if not axis.values:
                raise ForcectlError(f"{axis.where}: no values (an empty grid)")
        if self.mode == "zip":
            lengths = {len(a.values) for a in self.axes}
            if len(lengths) > 1:
                sizes = ", ".join(f"{a.key}: {len(a.values)}" for a in self.axes)
                raise ForcectlError(f"zip: the axes have different lengths ({sizes})")
            combos = [(i,) * len(self.axes) for i in range(len(self.axes[0].values))]
        else:
            combos = list(itertools.product(*(range(len(a.values)) for a in self.axes)))
        short = short_keys([a.key for a in self.axes])
        points = []
        for combo in combos:
            parts, params, overrides, where = [], {}, list(self.fixed), []
            for axis, name, j in zip(self.axes, short, combo, strict=True):
                value = axis.values[j]
                text = yaml_text(value)
                parts.append(axis.labels[j] if axis.labels else f"{name}={safe_name(text)}")
                params[axis.key] = value
                declared = axis.value_where[j] if axis.value_where else axis.where
                if axis.sets is None:
                    overrides.append(f"{axis.key}={text}")
                    where.append(declared)
                else:  # one place per override: a set's are declared together
                    overrides += [f"{k}={yaml_text(v)}" for k, v in axis.sets[j].items()]
                    where += [declared] * len(axis.sets[j])
            points.append(Point(",".join(parts), params, tuple(overrides), tuple(where)))
        seen: dict[str, int] = {}
        folders: dict[str, int] = {}
        for k, point in enumerate(points):
            if point.label in seen:
                raise ForcectlError(
                    f"duplicate label {point.label!r} (points {seen[point.label] + 1} and "
                    f"{k + 1}): give each point distinct values or labels"
                )
            if point.folder in folders:
                first = points[folders[point.folder]].label
                raise ForcectlError(
                    f"labels {first!r} and {point.label!r} (points {folders[point.folder] + 1} "
                    f"and {k + 1}) make the same run folder, {point.folder!r}: give labels "
                    "that differ in their letters or digits"
                )
            seen[point.label] = k
            folders[point.folder] = k
        return points


# --- values and names ------------------------------------------------------------------


def yaml_text(value: Any) -> str:
    """``value`` as one line of YAML flow text that reads back (``yaml.safe_load``) as
    ``value``: the right-hand side of a ``--set``. Floats keep every digit and a dot in
    the mantissa (PyYAML reads ``1e-05`` as a string)."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return ".nan"
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        text = repr(value)
        mantissa, e, exponent = text.partition("e")
        if e and "." not in mantissa:
            text = f"{mantissa}.0e{exponent}"
        return text
    if isinstance(value, str):
        return _quoted(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(yaml_text(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_quoted(str(k))}: {yaml_text(v)}" for k, v in value.items()) + "}"
    raise ForcectlError(f"cannot write {value!r} as YAML")


_KEPT = re.compile("[\x20-\x7e\xa0-\u2027\u202a-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")
"""What a double-quoted YAML scalar may hold as it is: printable, and no line break."""


def _quoted(text: str) -> str:
    """Plain when it reads back as the same string, else double-quoted with escapes."""
    if re.fullmatch(r"[A-Za-z_][A-Za-z0-9_.-]*", text) and yaml.safe_load(text) == text:
        return text
    out = []
    for ch in text:
        code = ord(ch)
        if ch in '"\\':
            out.append("\\" + ch)
        elif _KEPT.fullmatch(ch):
            out.append(ch)
        elif code < 0x100:
            out.append(f"\\x{code:02x}")
        else:
            out.append(f"\\u{code:04x}" if code < 0x10000 else f"\\U{code:08x}")
    return '"' + "".join(out) + '"'


def safe_name(text: str, separator: str = "-") -> str:
    """``text`` as a file name a shell takes unquoted: its letters in ASCII
    (``ascii_letters``), then runs of other characters than ``A-Za-z0-9._=+-`` one
    ``separator`` (none at the ends: ``{k: 2}`` -> ``k-2``; ``-1`` stays)."""
    parts = re.split(r"[^A-Za-z0-9._=+-]+", ascii_letters(text))
    name = separator.join(part for part in parts if part)
    return name if name not in ("", ".", "..") else "value"


def ascii_letters(text: str) -> str:
    """``text`` with its letters in ASCII where they have a spelling: accents dropped
    (``ṡ`` -> ``s``), Greek letters spelled out (``δ1`` -> ``delta1``, ``µs`` -> ``mus``);
    every other character as it is."""
    out = []
    for char in unicodedata.normalize("NFKD", text):
        if unicodedata.combining(char):
            continue
        name = unicodedata.name(char, "")
        if not char.isascii() and name.startswith("GREEK ") and " LETTER " in name:
            word = name.rsplit(" ", 1)[-1].lower()
            out.append(word if " SMALL " in name else word.capitalize())
        else:
            out.append(char)
    return "".join(out)


def short_keys(keys: Sequence[str]) -> list[str]:
    """Each key's shortest dotted tail that no other key ends with
    (``phases.wipe.force.delta1`` -> ``delta1``)."""
    out = []
    for key in keys:
        parts = key.split(".")
        for n in range(1, len(parts) + 1):
            tail = ".".join(parts[-n:])
            clash = any(o != key and (o == tail or o.endswith("." + tail)) for o in keys)
            if not clash:
                break
        out.append(tail)
    return out


def parse_grid(text: str) -> tuple[str, tuple[Any, ...]]:
    """``KEY=v1,v2,…`` -> (KEY, values); the values are read as one YAML flow sequence,
    so a value may be a mapping (``{amplitude: 0.005, k: 2}``) or a list."""
    key, eq, raw = text.partition("=")
    key = key.strip()
    if not eq or not key:
        raise ForcectlError(f"--grid {text!r}: expected KEY=v1,v2,…")
    if not raw.strip():
        raise ForcectlError(f"--grid {key}: no values (an empty grid)")
    try:
        values = yaml.safe_load(f"[{raw}]")
    except yaml.YAMLError as exc:
        what = getattr(exc, "problem", None) or "not YAML"
        raise ForcectlError(f"--grid {key}: the values are not a YAML list ({what})") from None
    return key, tuple(values)


def digest(path: Path) -> str:
    """sha256 of a file's bytes (a resumed sweep checks its inputs did not change)."""
    return hashlib.sha256(path.read_bytes()).hexdigest()


# --- points ----------------------------------------------------------------------------


def load_base(plan: SweepPlan) -> LoadedTask:
    """The task with the fixed overrides, once every key (fixed and swept) has been
    checked against the task as its file has it."""
    bare = load_task(plan.task)
    for assignment, where in itertools.zip_longest(plan.fixed, plan.fixed_where):
        _check(bare, assignment.partition("=")[0], where or f"--set {assignment}")
    for axis in plan.axes:
        if axis.sets is None:
            _check(bare, axis.key, axis.where)
            continue
        for j, overrides in enumerate(axis.sets):
            for key in overrides:
                _check(bare, key, axis.value_where[j] if axis.value_where else axis.where)
    phases = [p.name for p in bare.spec.phases]
    for pattern in plan.metrics:  # the phase a metric names, where it names one
        parts = pattern.split(".")
        named = len(parts) > 1 and parts[0] == "phases" and not re.search(r"[*?\[]", parts[1])
        if named and parts[1] not in phases:
            raise ForcectlError(
                f"{plan.metrics_where}: metric {pattern!r}: the task has no phase "
                f"{parts[1]!r}{nearest(parts[1], phases)}"
            )
    try:
        return load_task(plan.task, plan.fixed)
    except SpecError as exc:
        where = " ".join(plan.fixed_where) or "the fixed overrides"
        raise ForcectlError(f"{where}: {exc}") from None


def _check(base: LoadedTask, key: str, where: str) -> None:
    try:
        check_key(base.spec, key)
    except ForcectlError as exc:
        raise ForcectlError(f"{where}: {exc}") from None


def check_points(plan: SweepPlan, points: Sequence[Point]) -> list[CompiledTask]:
    """Load, override and compile every point: the first that fails raises one line that
    names it, where its bad value was declared, and the task's field."""
    compiled = []
    for point in points:
        try:
            compiled.append(compile_task(load_on_plant(plan.task, point.overrides, plan.plant)))
        except ForcectlError as exc:
            raise ForcectlError(f"{_culprit(plan, point)}: point {point.label!r}: {exc}") from None
    return compiled


def _culprit(plan: SweepPlan, point: Point) -> str:
    """Where the value that breaks ``point`` was declared: the first that fails alone."""
    if len(set(point.where)) == 1:
        return point.where[0]
    fixed = len(plan.fixed)
    for override, where in zip(point.overrides[fixed:], point.where, strict=True):
        try:
            compile_task(load_on_plant(plan.task, (*plan.fixed, override), plan.plant))
        except ForcectlError:
            return where
    return " and ".join(dict.fromkeys(point.where)) + " together"


# --- the plan in sweep.json (for --resume) ---------------------------------------------


def plan_to_json(plan: SweepPlan) -> dict[str, Any]:
    return {
        "name": plan.name,
        "task": str(plan.task.resolve()),
        "sweep_file": str(plan.sweep_file.resolve()) if plan.sweep_file else None,
        "fixed": list(plan.fixed),
        "mode": plan.mode,
        "axes": [
            {
                "key": a.key,
                "values": list(a.values),
                "labels": list(a.labels or []) or None,
                "sets": list(a.sets) if a.sets is not None else None,
            }
            for a in plan.axes
        ],
        "metrics": list(plan.metrics),
        "figures": list(plan.figures),
        "plant": plan.plant,
    }


def plan_from_json(data: Any, where: str) -> SweepPlan:
    """The plan stored by ``plan_to_json``; ``where`` names the file, for errors."""
    try:
        axes = tuple(
            Axis(
                a["key"],
                tuple(a["values"]),
                tuple(a["labels"]) if a["labels"] else None,
                f"{where}: plan.axes[{i}]",
                sets=tuple(a["sets"]) if a.get("sets") is not None else None,
            )
            for i, a in enumerate(data["axes"])
        )
        return SweepPlan(
            data["name"],
            Path(data["task"]),
            tuple(data["fixed"]),
            axes,
            data["mode"],
            tuple(data["metrics"]),
            tuple(data["figures"]),
            Path(data["sweep_file"]) if data["sweep_file"] else None,
            tuple(f"{where}: plan.fixed[{i}]" for i in range(len(data["fixed"]))),
            plant=data.get("plant"),  # absent from a sweep.json written before --plant
        )
    except (KeyError, TypeError, ValueError):
        raise ForcectlError(
            f"{where}: not a sweep's plan (was it written by forcectl sweep?)"
        ) from None
