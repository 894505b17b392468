"""Is a ``--set`` key one a task may hold? Walked over the validated task, with the nearest
valid name suggested at the level that failed."""

from __future__ import annotations

import difflib
import typing
from collections.abc import Sequence
from typing import Any

from pydantic import BaseModel

from forcectl.errors import ForcectlError


def check_key(spec: BaseModel, key: str) -> None:
    """A ``ForcectlError`` when ``key`` addresses nothing that a task may hold.

    Walks the validated task as ``--set`` walks its data: fields by name, list items by
    index, phases by name and stack items by constraint type. A field the file leaves out
    (or null) is known from its model; where no model says (a free mapping, a value a
    union leaves open), validating the points decides. The message suggests the nearest
    valid name at the level that failed.
    """
    parts = [p for p in key.split(".") if p]
    if not parts:
        raise ForcectlError("empty key")
    node: Any = spec
    model: type[BaseModel] | None = type(spec)
    for i, part in enumerate(parts):
        here = ".".join(parts[:i]) or "the top level"
        if isinstance(node, list | tuple):
            item = _item(node, part)
            if item is None:
                names = _item_names(node)
                hint = nearest(part, [str(k) for k in range(len(node))] + names)
                if not hint and names:
                    hint = f" (it has {', '.join(names)})"
                raise ForcectlError(f"no item {part!r} in {here}{hint}")
            node, model = item, type(item) if isinstance(item, BaseModel) else None
        elif isinstance(node, BaseModel) or (node is None and model is not None):
            cls = type(node) if isinstance(node, BaseModel) else model
            assert cls is not None
            if part not in cls.model_fields and part == getattr(node, "type", None):
                continue  # ``stack.3.0.force.reference``: the item's type, after its index
            if part not in cls.model_fields:
                raise ForcectlError(f"no key {part!r} in {here}{nearest(part, cls.model_fields)}")
            node = getattr(node, part) if isinstance(node, BaseModel) else None
            model = _model_in(cls.model_fields[part].annotation)
        elif isinstance(node, dict):
            if part not in node:
                raise ForcectlError(f"no key {part!r} in {here}{nearest(part, node)}")
            node, model = node[part], None
        elif node is None:
            return
        else:
            raise ForcectlError(f"{here} is a value ({node!r}), not a mapping or a list")


def _item(items: Sequence[Any], part: str) -> Any:
    if part.lstrip("-").isdigit():
        index = int(part)
        return items[index] if -len(items) <= index < len(items) else None
    for item in items:
        if part in (getattr(item, "name", None), getattr(item, "type", None)):
            return item
    return None


def _item_names(items: Sequence[Any]) -> list[str]:
    names = [getattr(i, "name", None) or getattr(i, "type", None) for i in items]
    return [n for n in names if isinstance(n, str)]


def nearest(word: str, choices: Any) -> str:
    close = difflib.get_close_matches(word, [str(c) for c in choices], n=1, cutoff=0.5)
    return f" (did you mean {close[0]!r}?)" if close else ""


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
