"""MkDocs hook: the task-file reference page, generated from forcectl's JSON Schema.

At every build ``reference.md`` is written from ``forcectl.api.task_schema()`` (what
``forcectl schema`` prints), so the page cannot drift from the pydantic models: every
top-level field, every object of ``$defs`` and every constraint type of a stack, with
its type, default, unit and description as the models declare them. The page exists
only in the build (``File.generated``), never in ``docs/``. ``reference_markdown`` is
the generator; ``tests/docs/test_reference.py`` checks its output against the schema.
"""

from __future__ import annotations

import json
import re
from typing import Any

PAGE = "reference.md"

_UNIT = re.compile(r"\[([^\]]+)\]")
_RST_LITERAL = re.compile(r"``(.+?)``")


def _text(description: str | None) -> str:
    """A schema description as one Markdown line (RST ``literals`` to `code`)."""
    if not description:
        return ""
    one_line = " ".join(description.split())
    return _RST_LITERAL.sub(r"`\1`", one_line)


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def _anchor(def_name: str) -> str:
    return "def-" + def_name.lower()


def _ref_name(ref: str) -> str:
    return ref.rsplit("/", 1)[-1]


def _type(prop: dict[str, Any], constraints: dict[str, str]) -> str:
    """A field's type, in words, with links to the objects it refers to."""
    if "$ref" in prop:
        name = _ref_name(prop["$ref"])
        if name in constraints:
            return f"[`{constraints[name]}`](#{_anchor(name)})"
        return f"[{name}](#{_anchor(name)})"
    if "const" in prop:
        return f"`{json.dumps(prop['const'])}`"
    if "enum" in prop:
        return "one of " + ", ".join(f"`{v}`" for v in prop["enum"])
    for key in ("anyOf", "oneOf"):
        if key in prop:
            parts = [_type(p, constraints) for p in prop[key]]
            return " or ".join(p for p in parts if p)
    kind = prop.get("type")
    if kind == "array":
        items = prop.get("items")
        if isinstance(items, dict) and items:
            return f"list of ({_type(items, constraints)})"
        return "list"
    if kind == "object":
        extra = prop.get("additionalProperties")
        if isinstance(extra, dict):
            return f"mapping of name to ({_type(extra, constraints)})"
        return "mapping"
    if kind == "null":
        return "`null`"
    return str(kind) if kind else "any"


def _bounds(prop: dict[str, Any]) -> str:
    words = []
    for key, sign in (
        ("minimum", "≥"),
        ("exclusiveMinimum", ">"),
        ("maximum", "≤"),
        ("exclusiveMaximum", "<"),
    ):
        if key in prop:
            words.append(f"{sign} {prop[key]}")
    if "minItems" in prop:
        words.append(f"at least {prop['minItems']} long")
    if "pattern" in prop:
        words.append(f"matches `{prop['pattern']}`")
    for alt in prop.get("anyOf", []):
        if isinstance(alt, dict) and alt.get("type") != "null":
            inner = _bounds(alt)
            if inner:
                words.append(inner)
    return ", ".join(words)


def _default(prop: dict[str, Any], required: bool) -> str:
    if required:
        return "required"
    if "default" in prop:
        return f"`{json.dumps(prop['default'], ensure_ascii=False)}`"
    return "–"


def _unit(description: str) -> str:
    """The unit a description states in brackets, e.g. ``[N/m]`` (the models' convention)."""
    found = _UNIT.search(description or "")
    return found.group(1) if found else ""


def _fields_table(
    properties: dict[str, Any], required: list[str], constraints: dict[str, str]
) -> list[str]:
    if not properties:
        return ["No parameters.", ""]
    lines = [
        "| field | type | default | unit | description |",
        "|---|---|---|---|---|",
    ]
    for name, prop in properties.items():
        description = prop.get("description", "")
        bounds = _bounds(prop)
        text = _text(description) + (f" ({bounds})" if bounds else "")
        lines.append(
            "| "
            + " | ".join(
                _cell(c)
                for c in (
                    f"`{name}`",
                    _type(prop, constraints),
                    _default(prop, name in required),
                    _unit(description),
                    text,
                )
            )
            + " |"
        )
    lines.append("")
    return lines


def constraint_defs(schema: dict[str, Any]) -> dict[str, str]:
    """The ``$defs`` that are stack items, by definition name -> constraint type: each is
    ``"name"`` (where no parameter is required) or ``{name: {parameters}}``, an ``anyOf``
    whose alternatives are that ``const`` or an object with the one key ``name``."""
    found = {}
    for def_name, body in schema.get("$defs", {}).items():
        name = body.get("title")
        alternatives = body.get("anyOf", [])
        if alternatives and all(
            a.get("const") == name or list(a.get("properties", {})) == [name] for a in alternatives
        ):
            found[def_name] = name
    return found


def constraint_parameters(body: dict[str, Any], type_name: str) -> tuple[dict[str, Any], list]:
    """A constraint definition's parameters (the mapping under its type's key)."""
    for alternative in body.get("anyOf", []):
        inner = alternative.get("properties", {}).get(type_name)
        if inner is None:
            continue
        for option in inner.get("anyOf", [inner]):
            if option.get("type") == "object":
                return option.get("properties", {}), option.get("required", [])
    return {}, []


def _refs(node: Any) -> set[str]:
    """The definitions a schema node refers to, at any depth."""
    if isinstance(node, dict):
        found = {_ref_name(node["$ref"])} if "$ref" in node else set()
        for value in node.values():
            found |= _refs(value)
        return found
    if isinstance(node, list):
        return set().union(*(_refs(value) for value in node)) if node else set()
    return set()


def where_used(schema: dict[str, Any]) -> dict[str, list[str]]:
    """Definition name -> the fields that hold it, as "`field` of Parent" (for a reader
    who knows the YAML key, not the model's name)."""
    constraints = constraint_defs(schema)
    holders: dict[str, list[str]] = {}
    owners = [("the task file", schema)] + [
        (constraints.get(name, name), body) for name, body in schema.get("$defs", {}).items()
    ]
    for owner, body in owners:
        for field, prop in body.get("properties", {}).items():
            for name in sorted(_refs(prop)):
                if name not in constraints:
                    holders.setdefault(name, []).append(f"`{field}` of {owner}")
    return holders


def reference_markdown(schema: dict[str, Any]) -> str:
    """The reference page's Markdown for a task schema (``forcectl schema``)."""
    defs = schema.get("$defs", {})
    constraints = constraint_defs(schema)
    out = [
        "# Task file reference",
        "",
        "Generated at build time from the task files' JSON Schema (`forcectl schema`, "
        "`schemas/task.schema.json`), itself made from forcectl's models: every field, its "
        "type, default, unit and description as the code declares them. Units are SI; "
        "numbers in parentheses are the thesis' equations. How to put these together: "
        "[Writing a task](tasks.md).",
        "",
        f"## {schema.get('title', 'Task file')}",
        "",
        _text(schema.get("description")),
        "",
    ]
    out += _fields_table(schema.get("properties", {}), schema.get("required", []), constraints)
    out += [
        "## Constraints",
        "",
        "The items of a phase's `stack` levels: a type's name alone (`- [joint_limits]`, "
        "every parameter its default) or a mapping of the name to its parameters "
        "(`force: {reference: 3, delta1: 0.03}`).",
        "",
        "| constraint | what |",
        "|---|---|",
    ]
    for def_name, type_name in sorted(constraints.items(), key=lambda kv: kv[1]):
        body = defs[def_name]
        out.append(
            f"| [`{type_name}`](#{_anchor(def_name)}) | {_cell(_text(body.get('description')))} |"
        )
    out.append("")
    for def_name, type_name in sorted(constraints.items(), key=lambda kv: kv[1]):
        body = defs[def_name]
        properties, required = constraint_parameters(body, type_name)
        heading = f"### `{type_name}` {{#{_anchor(def_name)}}}"
        out += [heading, "", _text(body.get("description")), ""]
        out += _fields_table(properties, required, constraints)
    out += ["## Objects", "", "The mappings the fields above refer to.", ""]
    holders = where_used(schema)
    for def_name in sorted(d for d in defs if d not in constraints):
        body = defs[def_name]
        out += [f"### {def_name} {{#{_anchor(def_name)}}}", ""]
        if def_name in holders:
            out += ["Under " + ", ".join(holders[def_name]) + ".", ""]
        if body.get("description"):
            out += [_text(body["description"]), ""]
        out += _fields_table(body.get("properties", {}), body.get("required", []), constraints)
    return "\n".join(out).rstrip("\n") + "\n"


def on_files(files: Any, config: Any) -> Any:
    """Add the generated reference page to the build (MkDocs hook)."""
    from mkdocs.structure.files import File

    from forcectl.api import task_schema

    files.append(File.generated(config, PAGE, content=reference_markdown(task_schema())))
    return files
