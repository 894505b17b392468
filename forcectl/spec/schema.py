"""The JSON Schema of task files as users write them (``forcectl schema``).

The pydantic models describe the validated form (``{type: force, reference: 3}``); a file
writes a stack item as a bare name (``joint_limits``) or a one-key mapping (``force:
{reference: 3}``), and ``sensing: ideal`` for ``sensing: {mode: ideal}``. This module
derives the file form from the models, so the two cannot drift apart; descriptions come
from the fields' docstrings (units in brackets).
"""

from __future__ import annotations

import copy
from typing import Any

from forcectl.constraints import constraint_specs
from forcectl.spec.task import TaskSpec

SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"


def task_file_schema() -> dict[str, Any]:
    """The schema of task files: what editors and ``jsonschema`` validate against."""
    schema = copy.deepcopy(TaskSpec.model_json_schema())
    defs = schema["$defs"]
    for spec in constraint_specs():
        name = spec.model_fields["type"].default
        defs[spec.__name__] = _file_item(name, defs[spec.__name__])
    _drop_discriminators(schema)
    sensing = schema["properties"]["sensing"]
    sensing.pop("default", None)
    schema["properties"]["sensing"] = {
        "description": "How the controller knows the contact force: `ideal` or `observer` "
        "for the defaults of that mode, or the mapping with its options.",
        "anyOf": [{"enum": ["ideal", "observer"]}, sensing],
    }
    schema["$schema"] = SCHEMA_DIALECT
    schema["title"] = "forcectl task file"
    schema["description"] = (
        "A task: robot, scene and phases, each phase a joint move or a path with its stack "
        "of levels of constraints (highest priority first)."
    )
    return schema


def _file_item(name: str, model: dict[str, Any]) -> dict[str, Any]:
    """A constraint spec as a stack item: ``name`` (if no parameter is required) or
    ``{name: {parameters}}`` (``{name: null}`` too)."""
    params = {k: v for k, v in model.get("properties", {}).items() if k != "type"}
    required = [r for r in model.get("required", []) if r != "type"]
    body: dict[str, Any] = {"type": "object", "properties": params, "additionalProperties": False}
    if required:
        body["required"] = required
    value = body if required else {"anyOf": [body, {"type": "null"}]}
    value["description"] = model.get("description", "")
    mapping = {
        "type": "object",
        "properties": {name: value},
        "required": [name],
        "additionalProperties": False,
    }
    forms: list[dict[str, Any]] = [mapping] if required else [{"const": name}, mapping]
    return {"title": name, "description": model.get("description", ""), "anyOf": forms}


def _drop_discriminators(node: Any) -> None:
    """pydantic tags the constraint union by ``type``; the file form has no such key, so
    its ``oneOf`` with a discriminator becomes a plain ``anyOf`` of the item forms."""
    if isinstance(node, dict):
        if "discriminator" in node and "oneOf" in node:
            node.pop("discriminator")
            node["anyOf"] = node.pop("oneOf")
        for value in node.values():
            _drop_discriminators(value)
    elif isinstance(node, list):
        for value in node:
            _drop_discriminators(value)
