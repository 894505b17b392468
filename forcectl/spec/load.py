"""Load task and robot files into validated specs, with ``file:line: field: what`` errors."""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError

from forcectl.constraints import CONSTRAINTS
from forcectl.errors import ForcectlError, SpecError
from forcectl.spec.keys import check_key
from forcectl.spec.robot import RobotSpec
from forcectl.spec.task import TaskSpec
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
        """A ``SpecError`` pointing at ``loc`` of the task file."""
        return located_error(self.doc, loc, message)

    def robot_error(self, loc: Location, message: str) -> SpecError:
        return located_error(self.robot_doc, loc, message)


def located_error(doc: LocatedDocument, loc: Location, message: str) -> SpecError:
    return SpecError(f"{doc.path}:{doc.line_of(loc)}: {format_loc(loc)}: {message}")


def _yaml_loc(loc: tuple[str | int, ...], data: Any) -> Location:
    """Drop pydantic's union tags (``literal[...]``, class names) that are not YAML keys."""
    out: list[str | int] = []
    node = data
    for part in loc:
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


def validate(model: type[M], doc: LocatedDocument, data: Any = None) -> M:
    data = doc.data if data is None else data
    if not isinstance(data, dict):
        raise SpecError(f"{doc.path}:1: expected a mapping of fields at the top level")
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors()
        first = errors[0]
        raw_loc = tuple(first["loc"])
        items = raw_loc
        # stack items are normalised to {"type": name, ...}: map back to the YAML key
        loc = _yaml_loc(items, data)
        more = f" (+{len(errors) - 1} more)" if len(errors) > 1 else ""
        raise located_error(doc, loc, _describe(first) + more) from None


def apply_override(data: dict[str, Any], assignment: str) -> None:
    """Apply ``dotted.key=value`` (value parsed as YAML) to raw task data in place.

    List items are addressed by index, or by ``name`` for phases, or by constraint type
    inside a stack level: ``phases.wipe.stack.3.force.reference=2`` (or ``…stack.3.0.
    reference=2``: a stack item's fields are its parameters either way).
    """
    if "=" not in assignment:
        raise SpecError(f"--set {assignment!r}: expected dotted.key=value")
    key, raw = assignment.split("=", 1)
    try:
        value = yaml.safe_load(raw) if raw.strip() else raw
    except yaml.YAMLError:
        value = raw
    parts = [p for p in key.strip().split(".") if p]
    if not parts:
        raise SpecError(f"--set {assignment!r}: empty key")
    node: Any = data
    skip = -1
    for i, part in enumerate(parts):
        if i == skip:
            continue
        last = i == len(parts) - 1
        where = ".".join(parts[: i + 1])
        if isinstance(node, list):
            index = _list_index(node, part)
            if index is None:
                raise SpecError(f"--set {assignment!r}: no item {part!r} at {where}")
            if last:
                node[index] = value
                return
            item = node[index]
            if isinstance(item, str) and item in CONSTRAINTS:  # a bare name: give it params
                node[index] = item = {item: {}}
            if isinstance(item, dict) and len(item) == 1:
                ((tag, params),) = item.items()
                if tag in CONSTRAINTS:  # a stack item, by type or by index: its parameters
                    if params is None:
                        item[tag] = params = {}
                    item = params
                    if i + 1 < len(parts) - 1 and parts[i + 1] == tag:
                        skip = i + 1  # ``stack.3.0.force.reference``: the type, again
            node = item
        elif isinstance(node, dict):
            if last:
                node[part] = value
                return
            if part not in node or node[part] is None:
                node[part] = {}
            node = node[part]
        else:
            raise SpecError(f"--set {assignment!r}: {'.'.join(parts[:i])} is not a mapping")


def _list_index(items: list[Any], part: str) -> int | None:
    if part.lstrip("-").isdigit():
        index = int(part)
        return index if -len(items) <= index < len(items) else None
    for i, item in enumerate(items):
        if isinstance(item, dict) and item.get("name") == part:
            return i
        if item == part or (isinstance(item, dict) and len(item) == 1 and part in item):
            return i
    return None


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
