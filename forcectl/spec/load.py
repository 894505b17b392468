"""Load task and robot files into validated specs, with ``file:line: field: what`` errors."""

from __future__ import annotations

import copy
import typing
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError

from forcectl.constraints import CONSTRAINTS
from forcectl.errors import ForcectlError, SpecError
from forcectl.spec.keys import (
    Index,
    Item,
    Key,
    Level,
    LevelOutline,
    Phase,
    Step,
    TypedItem,
    check_key,
    find_item,
    find_level,
    find_named,
    find_type,
    nearest,
    not_a_container,
    parse_key,
)
from forcectl.spec.robot import RobotSpec
from forcectl.spec.task import TaskSpec, file_level, item_type
from forcectl.spec.yamlload import LocatedDocument, Location, format_loc, load_yaml

M = TypeVar("M", bound=BaseModel)


@dataclass(frozen=True)
class LoadedTask:
    """A validated task with its robot and where every field came from."""

    path: Path
    spec: TaskSpec
    doc: LocatedDocument
    robot: RobotSpec
    robot_path: Path
    robot_doc: LocatedDocument
    overrides: tuple[str, ...] = ()

    def error(self, loc: Location, message: str) -> SpecError:
        """A ``SpecError`` pointing at ``loc`` of the task (``stack, j, k``: item k of
        level j, whether the file names the level or not)."""
        return located_error(self.doc, _in_file(loc, self.doc.data), message)

    def line_of(self, loc: Location) -> int:
        """The task file's line of ``loc`` (as ``error`` finds it)."""
        return self.doc.line_of(_in_file(loc, self.doc.data))

    def robot_error(self, loc: Location, message: str) -> SpecError:
        return located_error(self.robot_doc, loc, message)


def located_error(doc: LocatedDocument, loc: Location, message: str) -> SpecError:
    return SpecError(f"{doc.path}:{doc.line_of(loc)}: {format_loc(loc)}: {message}")


def _in_file(loc: Location, data: Any) -> Location:
    """``loc`` with the ``items`` key of the named levels it passes through."""
    out: list[str | int] = []
    node = data
    for part in loc:
        if _named_level_items(node, part):
            out.append("items")
            node = node["items"]
        out.append(part)
        fits = (isinstance(node, dict) and part in node) or (
            isinstance(node, list) and isinstance(part, int) and -len(node) <= part < len(node)
        )
        node = node[part] if fits else None
    return tuple(out)


def _named_level_items(node: Any, part: str | int) -> bool:
    """At a named level ``{name, items}``, an index is one of its items."""
    return isinstance(part, int) and isinstance(node, dict) and file_level(node)[0] is not None


def _yaml_loc(loc: tuple[str | int, ...], data: Any) -> Location:
    """Drop pydantic's union tags (``literal[...]``, class names) that are not YAML keys."""
    out: list[str | int] = []
    node = data
    for part in loc:
        if _named_level_items(node, part) and isinstance(node["items"], list):
            out.append("items")
            node = node["items"]
        is_key = isinstance(node, dict) and part in node
        is_index = isinstance(node, list) and isinstance(part, int) and part < len(node)
        if is_key or is_index:
            out.append(part)
            node = node[part]
        elif isinstance(node, dict) and len(node) == 1 and part in CONSTRAINTS:
            # a stack item {force: {...}}: pydantic's discriminator tag is the YAML key
            key = next(iter(node))
            out.append(key)
            node = node[key]
        # else: a tag pydantic added (union member name); skip it
    return tuple(out)


def _describe(error: Any) -> str:
    kind = error["type"]
    msg = str(error["msg"])
    if kind == "extra_forbidden":
        return "unknown key"
    if kind == "union_tag_not_found":  # an item with no constraint named: {} or {x: 1}
        return "a stack item names its constraint type; expected one of " + ", ".join(CONSTRAINTS)
    if kind == "union_tag_invalid":
        return f"unknown constraint type {error['input'].get('type')!r}; expected one of " + (
            ", ".join(CONSTRAINTS)
        )
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    if (
        "input" in error
        and kind not in ("missing",)
        and not isinstance(error["input"], dict | list)
    ):
        msg += f" (got {error['input']!r})"
    return msg


def _models_in(annotation: Any) -> list[type[BaseModel]]:
    """The spec models an annotation may hold (through Optional, unions, lists, mappings,
    Annotated)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for arg in typing.get_args(annotation) for m in _models_in(arg)]


def _fields_at(model: type[BaseModel], loc: Sequence[Any]) -> list[str]:
    """The field names a mapping at ``loc`` (pydantic's location, union tags and list
    indices included) may hold: those of every model that may stand there."""
    here: list[type[BaseModel]] = [model]
    for step in loc:
        if not isinstance(step, str):
            continue  # a list index: the same models
        inner = [m for c in here if step in c.model_fields for m in _models_in(
            c.model_fields[step].annotation)]  # fmt: skip
        tagged = [c for c in here if "type" in c.model_fields and
                  c.model_fields["type"].default == step]  # fmt: skip
        here = inner or tagged or here  # a tag pydantic added: that union member
    return sorted({name for m in here for name in m.model_fields})


def validate(model: type[M], doc: LocatedDocument, data: Any = None) -> M:
    data = doc.data if data is None else data
    if not isinstance(data, dict):
        raise SpecError(f"{doc.path}:1: expected a mapping of fields at the top level")
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors()
        # a non-finite number first: of a union's branches, the one that got into the
        # value (to: [.nan, 0, 0] is a point with a NaN in it, not a bad keyword)
        first = next((e for e in errors if e["type"] == "finite_number"), errors[0])
        raw_loc = tuple(first["loc"])
        items = raw_loc
        # stack items are normalised to {"type": name, ...}: map back to the YAML key
        loc = _yaml_loc(items, data)
        what = _describe(first)
        if first["type"] == "extra_forbidden":  # the nearest field it may have meant
            known = [f for f in _fields_at(model, raw_loc[:-1]) if f != raw_loc[-1]]
            what += nearest(str(raw_loc[-1]), known)
        more = f" (+{len(errors) - 1} more)" if len(errors) > 1 else ""
        raise located_error(doc, loc, what + more) from None


def apply_override(data: dict[str, Any], assignment: str) -> None:
    """Apply ``dotted.key=value`` (value parsed as YAML) to raw task data in place.

    The key's steps are ``keys.parse_key``'s: ``phases.wipe.force.reference=2`` (the
    phase's one ``force`` item), ``phases.wipe.stack.contact.force.reference=2`` (a named
    level), ``phases.2.stack.3.0.reference=2``. An item addressed by type takes the value
    as its parameters (``phases.wipe.force={reference: 2}``); by index, as the item.
    Missing mappings on the way are created.
    """
    if "=" not in assignment:
        raise SpecError(f"--set {assignment!r}: expected dotted.key=value")
    key, raw = assignment.split("=", 1)
    try:
        value = yaml.safe_load(raw) if raw.strip() else raw
    except yaml.YAMLError:
        value = raw
    try:
        _assign(data, parse_key(key), value)
    except ForcectlError as exc:
        raise SpecError(f"--set {assignment!r}: {exc}") from None


def _assign(data: dict[str, Any], steps: Sequence[Step], value: Any) -> None:
    """Walk ``steps`` over the raw data and set the last one's slot to ``value``."""
    node: Any = data
    phase: Any = None
    for n, step in enumerate(steps):
        last = n == len(steps) - 1
        if isinstance(step, Key | Index) and isinstance(node, dict):
            name = step.name if isinstance(step, Key) else str(step.index)
            if last:
                node[name] = value
                return
            if node.get(name) is None:
                node[name] = {}
            node = node[name]
        elif isinstance(step, Key | Index) and isinstance(node, list):
            if isinstance(step, Key):
                raise ForcectlError(f"no item {step.name!r} in {step.at}")
            i = find_named([None] * len(node), step.index, step.at)
            if last:
                node[i] = value
                return
            node = node[i]
        elif isinstance(step, Key | Index):
            raise not_a_container(step.at, node)
        elif isinstance(step, Phase):
            if not isinstance(node, list):
                raise ForcectlError(f"{step.at} is not a list of phases")
            names = [p.get("name") if isinstance(p, dict) else None for p in node]
            i = find_named(names, step.ref, step.at)
            if last:
                node[i] = value
                return
            node = phase = node[i]
        elif isinstance(step, Level):
            if not isinstance(node, list):
                what = "not in the file: set it as a whole" if node == {} else "not a list"
                raise ForcectlError(f"{step.at} is {what}")
            j = find_level(_outline(node), step.ref, step.at)
            level_name, items = file_level(node[j])
            if last:  # a named level given a list keeps its name
                keep = level_name is not None and isinstance(value, list)
                node[j] = {"name": level_name, "items": value} if keep else value
                return
            node = items
        elif isinstance(step, Item):
            if not isinstance(node, list):
                raise ForcectlError(f"{step.at} is not a list")
            level = LevelOutline(None, tuple(item_type(i) for i in node))
            k = find_item(level, step.ref, step.at, step.type)
            if last and isinstance(step.ref, int) and step.type is None:  # the whole item
                node[k] = value
                return
            node = _parameters(node, k, last, value, f"{step.at}.{step.ref}")
        elif isinstance(step, TypedItem):
            stack = phase.get("stack") if isinstance(phase, dict) else None
            if not isinstance(stack, list):
                raise ForcectlError(f"no {step.type!r} item in {step.at}: it has no stack")
            j, k = find_type(_outline(stack), step.type, step.at)
            items = file_level(stack[j])[1]
            node = _parameters(items, k, last, value, f"{step.at}.{step.type}")


def _outline(stack: list[Any]) -> list[LevelOutline]:
    """The levels of a file's stack, as keys find them."""
    levels = [file_level(level) for level in stack]
    return [
        LevelOutline(name, tuple(item_type(i) for i in items) if isinstance(items, list) else ())
        for name, items in levels
    ]


def _parameters(items: list[Any], k: int, last: bool, value: Any, at: str) -> Any:
    """Item ``k``'s parameters, as a mapping in place (a bare name or a null mapping is
    given one); or, ``last``, set to ``value``."""
    tag = item_type(items[k])
    if tag is None:
        raise ForcectlError(f"{at} is not a constraint ({items[k]!r})")
    if last:
        items[k] = {tag: value}
        return None
    if not isinstance(items[k], dict) or items[k][tag] is None:
        items[k] = {tag: {}}
    return items[k][tag]


def load_robot(path: Path) -> tuple[RobotSpec, LocatedDocument]:
    doc = load_yaml(path)
    return validate(RobotSpec, doc), doc


def _check_keys(doc: LocatedDocument, overrides: Sequence[str]) -> None:
    """Every ``--set`` key addresses something a task may hold (``spec.keys``), checked on
    the file as written: an unknown key is the command line's error, not the file's, and
    names the nearest valid key (or the phases). A file that does not validate by itself
    is left to ``validate`` to report."""
    try:
        base = TaskSpec.model_validate(copy.deepcopy(doc.data))
    except ValidationError:
        return
    for assignment in overrides:
        key = assignment.partition("=")[0].strip()
        try:
            check_key(base, key)
        except ForcectlError as exc:
            raise SpecError(f"--set {assignment!r}: {exc}") from None


def load_task(path: str | Path, overrides: Sequence[str] = ()) -> LoadedTask:
    """Read, override and validate a task file and the robot file it names."""
    path = Path(path)
    doc = load_yaml(path)
    data = doc.data
    if overrides:
        _check_keys(doc, overrides)
    for assignment in overrides:
        if not isinstance(data, dict):
            break
        apply_override(data, assignment)
    spec = validate(TaskSpec, doc, data)
    robot_path = (path.parent / spec.robot).resolve()
    if not robot_path.is_file():
        raise located_error(doc, ("robot",), f"robot file {robot_path} not found")
    robot, robot_doc = load_robot(robot_path)
    return LoadedTask(path, spec, doc, robot, robot_path, robot_doc, tuple(overrides))
