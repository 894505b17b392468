"""``forcectl schema``: the JSON Schema of task files as users write them.

Checked with an independent validator (``jsonschema``) against every shipped task, sweep
and good test file, and against the bad corpus files that are schema errors: those the
task model rejects by a field's type, range, name or choice (not by a check across fields,
which JSON Schema cannot say). The committed schema files are what the command prints, and
every task file carries the modeline that YAML language servers read.
"""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
import yaml
from pydantic import ValidationError

from forcectl.api import sweep_schema, task_schema
from forcectl.constraints import constraint_specs
from forcectl.spec.task import TaskSpec
from tests.locations import CORPUS, TASKS

ROOT = TASKS.parent
SCHEMAS = ROOT / "schemas"
GOOD = [*sorted(TASKS.glob("*.yaml")), *sorted(CORPUS.glob("valid*.yaml"))]
BAD = sorted(CORPUS.glob("bad_*.yaml"))
CROSS_FIELD = {"value_error", "assertion_error", "finite_number"}
"""pydantic error types JSON Schema does not express: model validators' checks, and
finiteness (JSON has no infinity; YAML's ``.inf`` is refused by the loader)."""


@pytest.fixture(scope="module")
def validator() -> jsonschema.Draft202012Validator:
    schema = task_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


@pytest.mark.parametrize("path", GOOD, ids=lambda p: p.name)
def test_good_files_validate(path: Path, validator) -> None:
    errors = [f"{list(e.path)}: {e.message}" for e in validator.iter_errors(_load(path))]
    assert not errors, errors


def _load(path: Path):
    return yaml.safe_load(path.read_text())


def _schema_error(path: Path) -> bool | None:
    """Whether the model rejects the file for a schema reason (None: not YAML, or valid)."""
    try:
        data = _load(path)
    except yaml.YAMLError:
        return None
    if not isinstance(data, dict):
        return True
    try:
        TaskSpec.model_validate(data)
    except ValidationError as exc:
        return all(e["type"] not in CROSS_FIELD for e in exc.errors())
    return None  # the model takes it: a defect the compiler finds (robot, limits, …)


@pytest.mark.parametrize("path", BAD, ids=lambda p: p.name)
def test_bad_files_that_are_schema_errors_fail_the_schema(path: Path, validator) -> None:
    kind = _schema_error(path)
    if kind is None:
        pytest.skip("not a schema error (YAML syntax, or a defect only the compiler sees)")
    if kind:
        assert list(validator.iter_errors(_load(path))), f"{path.name} passes the schema"


def test_some_bad_files_are_schema_errors() -> None:
    """The corpus keeps the schema test honest: many of its defects are schema errors."""
    assert sum(bool(_schema_error(p)) for p in BAD) >= 15


@pytest.mark.parametrize(
    ("name", "schema"),
    [("task.schema.json", task_schema), ("sweep.schema.json", sweep_schema)],
)
def test_the_committed_schemas_are_what_the_command_prints(name: str, schema) -> None:
    committed = json.loads((SCHEMAS / name).read_text())
    assert committed == json.loads(json.dumps(schema())), (
        f"schemas/{name} is stale: forcectl schema{' --sweep' if 'sweep' in name else ''} "
        f"> schemas/{name}"
    )


@pytest.mark.parametrize("path", sorted(TASKS.glob("*.yaml")), ids=lambda p: p.name)
def test_task_files_carry_the_language_server_modeline(path: Path) -> None:
    first = path.read_text().splitlines()[0]
    assert first == "# yaml-language-server: $schema=../schemas/task.schema.json"
    assert (path.parent / "../schemas/task.schema.json").resolve().is_file()


def _properties(node, where=""):
    if isinstance(node, dict):
        for key, value in node.get("properties", {}).items():
            yield f"{where}.{key}", value
        for key, value in node.items():
            yield from _properties(value, f"{where}/{key}")
    elif isinstance(node, list):
        for value in node:
            yield from _properties(value, where)


def test_every_field_has_a_description() -> None:
    missing = [
        where
        for where, prop in _properties(task_schema())
        if "description" not in prop and set(prop) != {"$ref"}
    ]
    assert not missing, missing


@pytest.mark.parametrize("spec", constraint_specs(), ids=lambda s: s.__name__)
def test_each_constraint_in_its_file_forms(spec, validator) -> None:
    """A bare name where no parameter is required, ``{name: {…}}`` always, and an unknown
    parameter refused, as the loader does."""
    name = spec.model_fields["type"].default
    required = [k for k, f in spec.model_fields.items() if f.is_required() and k != "type"]
    sample = {
        "force": {"reference": 3},
        "force_bounds": {"lower": 1, "upper": 5},
        "present": {"tilt_deg": 10, "period": 10},
    }
    params = sample.get(name, {})
    assert set(required) <= set(params)
    base = _load(TASKS / "wipe_circle.yaml")

    def with_item(item) -> list[str]:
        doc = json.loads(json.dumps(base))
        doc["phases"][2]["stack"].append([item])
        return [e.message for e in validator.iter_errors(doc)]

    assert not with_item({name: params})
    assert with_item({name: {**params, "no_such_parameter": 1}})
    assert bool(with_item(name)) == bool(required)


@pytest.mark.parametrize(
    ("level", "valid"),
    [
        ({"name": "contact", "items": [{"force": {"reference": 3}}, "clik"]}, True),
        ({"name": "_low-2", "items": ["min_joint_velocity"]}, True),
        ({"name": "3", "items": ["clik"]}, False),  # a number is a level's position
        ({"name": "a.b", "items": ["clik"]}, False),  # a dot splits a --set key
        ({"name": "contact"}, False),
        ({"items": ["clik"]}, False),
        ({"name": "contact", "items": ["clik"], "weight": 2}, False),
        ({"name": "contact", "items": [{"force": {"reference": 3, "no_such": 1}}]}, False),
    ],
)
def test_a_named_level_in_the_schema_as_in_the_model(level, valid: bool, validator) -> None:
    """The schema's named level takes what the model takes, and refuses what it refuses."""
    doc = _load(TASKS / "wipe_circle.yaml")
    doc["phases"][2]["stack"].append(level)
    assert (not list(validator.iter_errors(doc))) == valid
    try:
        TaskSpec.model_validate(doc)
    except ValidationError:
        assert not valid
    else:
        assert valid
