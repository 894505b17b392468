"""The grammar of ``--set`` keys: one parser into typed steps, and what a key may address.

A key is dotted. Mappings are addressed by key and lists by index (``-1`` the last), and a
phase's stack by what its levels and items are::

    phases.<phase>.…                      a phase by name or index
    phases.<phase>.<type>.…               the one item of constraint type <type> in the
                                          phase's stack, whatever level it is on
    phases.<phase>.stack.<level>.…        a level by index, or by its name
    phases.<phase>.stack.<level>.<item>.… an item of the level by constraint type, or by
                                          index (then optionally its type: ``3.0.force``)

after which an item's fields are its parameters. ``parse_key`` turns a key into its steps;
``check_key`` walks them over a validated task and ``load.apply_override`` over the raw
data of a file. Both find phases, levels and items with the functions here (``find_named``,
``find_level``, ``find_item``, ``find_type``), so they agree and fail with the same message.
"""

from __future__ import annotations

import difflib
import re
import typing
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel

from forcectl.constraints import CONSTRAINTS, ConstraintSpec
from forcectl.errors import ForcectlError

# --- steps -----------------------------------------------------------------------------


@dataclass(frozen=True)
class Step:
    at: str
    """The key before this step (``the top level`` for the first), for messages."""


@dataclass(frozen=True)
class Key(Step):
    """A mapping's key or a model's field."""

    name: str


@dataclass(frozen=True)
class Index(Step):
    """A list item by position."""

    index: int


@dataclass(frozen=True)
class Phase(Step):
    """A phase by name or index."""

    ref: int | str


@dataclass(frozen=True)
class Level(Step):
    """A stack level by index or by name."""

    ref: int | str


@dataclass(frozen=True)
class Item(Step):
    """A level's item by index or by constraint type."""

    ref: int | str
    type: str | None = None
    """After an index, the item's type (``stack.3.0.force``): checked, then skipped."""


@dataclass(frozen=True)
class TypedItem(Step):
    """The one item of a constraint type in the phase's stack (``phases.wipe.force``)."""

    type: str


def parse_key(key: str) -> tuple[Step, ...]:
    """``key``'s steps; a ``ForcectlError`` for an empty key."""
    parts = [p for p in key.strip().split(".") if p]
    if not parts:
        raise ForcectlError("empty key")
    steps: list[Step] = []
    state = "top"
    i = 0
    while i < len(parts):
        part, at = parts[i], ".".join(parts[:i]) or "the top level"
        index = _index(part)
        ref: int | str = part if index is None else index
        if state == "top" and part == "phases":
            steps.append(Key(at, part))
            state = "phase"
        elif state == "phase":
            steps.append(Phase(at, ref))
            state = "in phase"
        elif state == "in phase" and part == "stack":
            steps.append(Key(at, part))
            state = "stack"
        elif state == "in phase" and part in CONSTRAINTS:
            steps.append(TypedItem(at, part))
            state = "any"
        elif state == "stack":
            steps.append(Level(at, ref))
            state = "level"
        elif state == "level":
            again = parts[i + 1] if isinstance(ref, int) and i + 1 < len(parts) else None
            if again in CONSTRAINTS:
                i += 1
            steps.append(Item(at, ref, again if again in CONSTRAINTS else None))
            state = "any"
        else:
            steps.append(Index(at, ref) if isinstance(ref, int) else Key(at, part))
            state = "any"
        i += 1
    return tuple(steps)


def _index(part: str) -> int | None:
    return int(part) if re.fullmatch(r"-?[0-9]+", part) else None


# --- finding phases, levels and items ----------------------------------------------------


@dataclass(frozen=True)
class LevelOutline:
    """What a key may find in a stack level: its name and its items' constraint types
    (None where the data holds no constraint)."""

    name: str | None
    types: tuple[str | None, ...]


def find_named(names: Sequence[str | None], ref: int | str, at: str) -> int:
    """The index of the one item ``ref`` (an index, or a name among ``names``) in ``at``."""
    if isinstance(ref, int):
        if -len(names) <= ref < len(names):
            return ref % len(names)
    else:
        found = [i for i, name in enumerate(names) if name == ref]
        if len(found) == 1:
            return found[0]
        if found:
            raise ambiguous(f"{at}.{ref}", [f"{at}.{i}" for i in found])
    known = [n for n in dict.fromkeys(names) if n is not None]
    hint = nearest(str(ref), [str(i) for i in range(len(names))] + known)
    if not hint and known:
        hint = f" (it has {', '.join(known)})"
    elif not hint and names and isinstance(ref, str):
        hint = f" (it has no names: address its items by index, 0 to {len(names) - 1})"
    raise ForcectlError(f"no item {str(ref)!r} in {at}{hint}")


def find_level(levels: Sequence[LevelOutline], ref: int | str, at: str) -> int:
    """The level ``ref`` (an index or a level name) of the stack at ``at``."""
    return find_named([level.name for level in levels], ref, at)


def find_item(level: LevelOutline, ref: int | str, at: str, check: str | None = None) -> int:
    """The item ``ref`` (an index or a constraint type) of the level at ``at``; ``check``:
    the type the item at an index must have."""
    k = find_named(level.types, ref, at)
    if check is not None and level.types[k] != check:
        raise ForcectlError(f"{at}.{ref} is {level.types[k]!r}, not {check!r}")
    return k


def find_type(levels: Sequence[LevelOutline], type_: str, at: str) -> tuple[int, int]:
    """(level, item) of the one ``type_`` item in the stack of the phase at ``at``."""
    found = [(j, k) for j, level in enumerate(levels) for k, t in enumerate(level.types)]
    found = [(j, k) for j, k in found if levels[j].types[k] == type_]
    if len(found) == 1:
        return found[0]
    if found:
        raise ambiguous(f"{at}.{type_}", [address(levels, at, j, k) for j, k in found])
    types = [t for t in dict.fromkeys(t for level in levels for t in level.types) if t]
    hint = nearest(type_, types) or (f" (it has {', '.join(types)})" if types else "")
    raise ForcectlError(f"no {type_!r} item in the stack of {at}{hint}")


def address(levels: Sequence[LevelOutline], at: str, j: int, k: int) -> str:
    """The key of item ``k`` of level ``j`` of the phase at ``at``: the level by name if
    it has one, the item by type if the level has one of that type."""
    level = levels[j]
    item = level.types[k] if level.types.count(level.types[k]) == 1 else None
    return f"{at}.stack.{level.name or j}.{item or k}"


def ambiguous(key: str, candidates: Sequence[str]) -> ForcectlError:
    either = ", ".join(candidates[:-1]) + f" or {candidates[-1]}"
    return ForcectlError(f"{key} is ambiguous: it may be {either}")


def no_key(name: str, at: str, choices: Any) -> ForcectlError:
    return ForcectlError(f"no key {name!r} in {at}{nearest(name, choices)}")


def not_a_container(at: str, value: Any) -> ForcectlError:
    return ForcectlError(f"{at} is a value ({value!r}), not a mapping or a list")


def nearest(word: str, choices: Any) -> str:
    close = difflib.get_close_matches(word, [str(c) for c in choices], n=1, cutoff=0.5)
    return f" (did you mean {close[0]!r}?)" if close else ""


# --- the check over a validated task -----------------------------------------------------


def check_key(spec: BaseModel, key: str) -> None:
    """A ``ForcectlError`` when ``key`` addresses nothing that a task may hold.

    Walks the validated task as ``--set`` walks its data. A field the file leaves out (or
    null) is known from its model; where no model says (a free mapping, a value a union
    leaves open), validating the points decides. The message suggests the nearest valid
    name at the step that failed.
    """
    node: Any = spec
    model: type[BaseModel] | None = type(spec)
    phase: Any = None
    for step in parse_key(key):
        if isinstance(step, Phase | Level | Item | Index) and node is None:
            if isinstance(step, Level):
                raise ForcectlError(f"{step.at} is not in the file: set it as a whole")
            return
        if isinstance(step, Key):
            node, model = _field(node, model, step, phase)
        elif isinstance(step, Index) and not isinstance(node, list | tuple):
            node, model = _field(node, model, Key(step.at, str(step.index)), phase)
        elif isinstance(step, Index):
            node = node[find_named([None] * len(node), step.index, step.at)]
            model = type(node) if isinstance(node, BaseModel) else None
        elif isinstance(step, Phase):
            phase = node[find_named([p.name for p in node], step.ref, step.at)]
            node, model = phase, type(phase)
        elif isinstance(step, Level):
            j = find_level(outline(phase), step.ref, step.at)
            node, model = node[j], None
        elif isinstance(step, Item):
            level = LevelOutline(None, tuple(c.type for c in node))
            node = node[find_item(level, step.ref, step.at, step.type)]
            model = type(node)
        elif isinstance(step, TypedItem):
            if phase.stack is None:
                raise ForcectlError(f"no {step.type!r} item in {step.at}: it has no stack")
            j, k = find_type(outline(phase), step.type, step.at)
            node = phase.stack[j][k]
            model = type(node)


def outline(phase: Any) -> list[LevelOutline]:
    """The levels of a validated phase's stack, as keys find them."""
    levels = phase.stack or []
    return [
        LevelOutline(name, tuple(c.type for c in level))
        for name, level in zip(phase.level_names, levels, strict=True)
    ]


def _field(
    node: Any, model: type[BaseModel] | None, step: Key, phase: Any
) -> tuple[Any, type[BaseModel] | None]:
    """The field (or a free mapping's key) ``step.name`` of ``node``, and its model."""
    if isinstance(node, BaseModel) or (node is None and model is not None):
        cls = type(node) if isinstance(node, BaseModel) else model
        assert cls is not None
        fields = [f for f in cls.model_fields if not _is_tag(cls, f)]
        if step.name not in fields:
            if node is not None and node is phase:  # or the phase's constraint types
                fields += [t for level in outline(phase) for t in level.types if t]
            raise no_key(step.name, step.at, fields)
        value = getattr(node, step.name) if isinstance(node, BaseModel) else None
        return value, _model_in(cls.model_fields[step.name].annotation)
    if isinstance(node, dict):
        if step.name not in node:
            raise no_key(step.name, step.at, node)
        return node[step.name], None
    if node is None:
        return None, None
    raise _not_a_list(node, step.at, step.name)


def _not_a_list(node: Any, at: str, part: str) -> ForcectlError:
    if isinstance(node, list | tuple):
        return ForcectlError(f"no item {part!r} in {at}")
    return not_a_container(at, node)


def _is_tag(cls: type[BaseModel], name: str) -> bool:
    """A constraint spec's ``type``: its place in the union, not a parameter."""
    return name == "type" and issubclass(cls, ConstraintSpec)


def _model_in(annotation: Any) -> type[BaseModel] | None:
    """The one pydantic model a field's annotation admits (``X | None``), if one."""
    found: list[type[BaseModel]] = []

    def visit(tp: Any) -> None:
        if isinstance(tp, type) and issubclass(tp, BaseModel):
            found.append(tp)
        for arg in typing.get_args(tp):
            visit(arg)

    visit(annotation)
    return found[0] if len(found) == 1 else None
