"""YAML loading that remembers where every value came from (file, line)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from forcectl.errors import SpecError

Location = tuple[str | int, ...]


class LocatedDocument:
    """Plain Python data from a YAML file plus the line of every mapping key and item."""

    def __init__(self, path: Path, data: Any, lines: dict[Location, int]) -> None:
        self.path = path
        self.data = data
        self.lines = lines

    def line_of(self, loc: Location) -> int:
        """Line (1-based) of the deepest known prefix of ``loc``."""
        for cut in range(len(loc), -1, -1):
            line = self.lines.get(tuple(loc[:cut]))
            if line is not None:
                return line
        return 1


def _construct(node: yaml.Node, loc: Location, lines: dict[Location, int]) -> Any:
    lines.setdefault(loc, node.start_mark.line + 1)
    if isinstance(node, yaml.MappingNode):
        _SCALAR_LOADER.flatten_mapping(node)  # merge keys (<<: *anchor), as safe_load does
        out: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            key = _construct(key_node, (*loc, "<key>"), {})
            if isinstance(key, list):
                key = tuple(key)
            line = key_node.start_mark.line + 1
            try:
                duplicate = key in out
            except TypeError:
                raise _KeyProblem(line, loc, "a mapping key must be a plain value") from None
            if duplicate:
                raise _KeyProblem(line, (*loc, key), f"duplicate key {key!r}")
            lines[(*loc, key)] = key_node.start_mark.line + 1
            out[key] = _construct(value_node, (*loc, key), lines)
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_construct(item, (*loc, i), lines) for i, item in enumerate(node.value)]
    return _scalar(node)


_SCALAR_LOADER = yaml.SafeLoader("")


class _KeyProblem(Exception):
    def __init__(self, line: int, loc: Location, message: str) -> None:
        super().__init__(message)
        self.line = line
        self.where = format_loc(loc)


def format_loc(loc: Location) -> str:
    """``phases[1].stack[0]``: a location as the error messages print it."""
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "(top level)"


def _scalar(node: yaml.Node) -> Any:
    return _SCALAR_LOADER.construct_object(node, deep=True)


def load_yaml(path: Path) -> LocatedDocument:
    """Parse ``path``; any read or syntax problem becomes a one-line ``SpecError``."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SpecError(f"{path}: file not found") from None
    except OSError as exc:
        raise SpecError(f"{path}: cannot read ({exc.strerror or exc})") from None
    except UnicodeDecodeError:
        raise SpecError(f"{path}: not a UTF-8 text file") from None
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as exc:
        # an unclosed bracket or quote is noticed where parsing gives up; the context mark
        # is where it opened, which is the line to look at
        opened = exc.context_mark is not None and any(
            word in (exc.context or "") for word in ("flow", "quoted")
        )
        mark = exc.context_mark if opened else exc.problem_mark
        line = mark.line + 1 if mark is not None else 1
        what = exc.problem or "cannot be parsed"
        if exc.context:
            what = f"{exc.context}: {what}"
        raise SpecError(f"{path}:{line}: malformed YAML: {what}") from None
    except yaml.reader.ReaderError as exc:
        line = text[: exc.position].count("\n") + 1
        raise SpecError(
            f"{path}:{line}: malformed YAML: character {exc.character!r} is not allowed"
        ) from None
    except yaml.YAMLError as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise SpecError(f"{path}: malformed YAML: {first}") from None
    if node is None:
        raise SpecError(f"{path}:1: the file is empty")
    lines: dict[Location, int] = {}
    try:
        data = _construct(node, (), lines)
    except _KeyProblem as exc:
        raise SpecError(f"{path}:{exc.line}: {exc.where}: {exc}") from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else 1
        what = (exc.problem or exc.context or "cannot be read").splitlines()[0]
        raise SpecError(f"{path}:{line}: malformed YAML: {what}") from None
    except yaml.YAMLError as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise SpecError(f"{path}: malformed YAML: {first}") from None
    return LocatedDocument(path, data, lines)
