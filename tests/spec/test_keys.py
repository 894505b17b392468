"""``--set`` keys: the grammar, stack items addressed by type, named levels, positions.

wipe_circle.yaml's phase ``wipe`` (index 2) has six levels: joint_limits; force_bounds and
clik; path_limits; force; path_tracking; min_joint_velocity.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest
import yaml

from forcectl import api
from forcectl.constraints import CONSTRAINTS, constraint_specs
from forcectl.errors import ForcectlError, SpecError
from forcectl.spec.keys import Index, Item, Key, Level, Phase, TypedItem, check_key, parse_key
from forcectl.spec.load import apply_override, load_task
from forcectl.spec.task import PhaseSpec, TaskSpec
from tests.locations import ROBOTS, TASKS, line_of

WIPE = TASKS / "wipe_circle.yaml"
FORCE_LEVEL = "      - [force: {reference: 3, delta1: 0.03}]\n"
TRACKING_LEVEL = "      - [path_tracking: {qp: 0.01, qv: 1}]\n"
WIPE_TAIL = FORCE_LEVEL + TRACKING_LEVEL
"""The wipe's force and path-tracking levels (the approach has the same path tracking)."""


def variant(tmp_path: Path, *edits: tuple[str, str]) -> Path:
    """wipe_circle.yaml with text replaced (each ``old`` must be there), in ``tmp_path``."""
    text = WIPE.read_text().replace("../robots/baxter.yaml", str(ROBOTS / "baxter.yaml"))
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new, 1)
    path = tmp_path / "task.yaml"
    path.write_text(text)
    return path


def named(tmp_path: Path) -> Path:
    """The wipe's force level named ``contact``, its path-tracking level ``track``."""
    return variant(
        tmp_path,
        (
            WIPE_TAIL,
            "      - {name: contact, items: [force: {reference: 3, delta1: 0.03}]}\n"
            "      - name: track\n        items:\n          - path_tracking: {qp: 0.01, qv: 1}\n",
        ),
    )


def wipe(path: Path, *sets: str) -> PhaseSpec:
    return load_task(path, sets).spec.phases[2]


def set_error(path: Path, assignment: str) -> str:
    with pytest.raises(SpecError) as info:
        load_task(path, [assignment])
    return str(info.value)


# --- the grammar ------------------------------------------------------------------------


def test_a_key_parses_into_typed_steps() -> None:
    assert parse_key("phases.wipe.force.delta1") == (
        Key("the top level", "phases"),
        Phase("phases", "wipe"),
        TypedItem("phases.wipe", "force"),
        Key("phases.wipe.force", "delta1"),
    )
    assert parse_key("phases.2.stack.contact.force.delta1")[2:] == (
        Key("phases.2", "stack"),
        Level("phases.2.stack", "contact"),
        Item("phases.2.stack.contact", "force"),
        Key("phases.2.stack.contact.force", "delta1"),
    )
    # an index, then the item's type (checked), then its parameter
    assert parse_key("phases.-1.stack.3.0.force.rows.1")[3:] == (
        Level("phases.-1.stack", 3),
        Item("phases.-1.stack.3", 0, "force"),
        Key("phases.-1.stack.3.0.force", "rows"),
        Index("phases.-1.stack.3.0.force.rows", 1),
    )
    # only a phase's stack has levels and items; elsewhere a number is an index
    assert parse_key("sensing.two_sigma.3") == (
        Key("the top level", "sensing"),
        Key("sensing", "two_sigma"),
        Index("sensing.two_sigma", 3),
    )
    assert parse_key("scene.force") == (Key("the top level", "scene"), Key("scene", "force"))


def test_constraint_types_are_never_phase_fields_or_parameters() -> None:
    """The grammar tells ``phases.wipe.<type>`` from a phase's field, and ``stack.3.0.
    <type>`` from a parameter, by the name alone."""
    assert not set(PhaseSpec.model_fields) & set(CONSTRAINTS)
    for spec in constraint_specs():
        assert not set(spec.model_fields) & set(CONSTRAINTS), spec.__name__


@pytest.mark.parametrize("key", ["", "...", " "])
def test_an_empty_key(key: str) -> None:
    with pytest.raises(ForcectlError, match="empty key"):
        parse_key(key)


# --- an item by its type, on whatever level ----------------------------------------------


def test_a_type_under_a_phase_is_its_one_item_of_that_type() -> None:
    phase = wipe(WIPE, "phases.wipe.force.delta1=0.3", "phases.wipe.clik.rows=[y, z]")
    assert phase.stack is not None
    assert phase.stack[3][0].type == "force" and phase.stack[3][0].delta1 == 0.3
    assert phase.stack[1][1].type == "clik" and phase.stack[1][1].rows == ["y", "z"]
    assert phase.stack[1][0].delta1 == 0.03  # force_bounds' delta1, untouched


def test_a_type_given_a_value_takes_it_as_its_parameters() -> None:
    phase = wipe(WIPE, "phases.wipe.force={reference: 2}")
    assert phase.stack is not None
    force = phase.stack[3][0]
    assert (force.type, force.reference, force.delta1) == ("force", 2, 0.03)  # the default


@pytest.mark.parametrize(
    "key", ["phases.wipe.stack.3.force", "phases.wipe.stack.3.0.force", "phases.wipe.force"]
)
def test_an_item_given_a_value_by_its_place_and_type_stays_that_type(key: str) -> None:
    phase = wipe(WIPE, f"{key}={{reference: 2}}")
    assert phase.stack is not None
    force = phase.stack[3][0]
    assert (force.type, force.reference) == ("force", 2)


def test_a_type_on_two_levels_is_ambiguous_and_names_both(tmp_path: Path) -> None:
    path = variant(tmp_path, (WIPE_TAIL, FORCE_LEVEL + "      - [force: {reference: 2}]\n"))
    assert set_error(path, "phases.wipe.force.delta1=0.3") == (
        "--set 'phases.wipe.force.delta1=0.3': phases.wipe.force is ambiguous: "
        "it may be phases.wipe.stack.3.force or phases.wipe.stack.4.force"
    )
    # either one, by its level
    phase = wipe(path, "phases.wipe.stack.4.force.delta1=0.3")
    assert phase.stack is not None
    assert (phase.stack[3][0].delta1, phase.stack[4][0].delta1) == (0.03, 0.3)


def test_an_ambiguous_type_names_the_levels_by_name(tmp_path: Path) -> None:
    path = variant(
        tmp_path,
        (FORCE_LEVEL, "      - {name: contact, items: [force: {reference: 3}, force]}\n"),
    )
    message = set_error(path, "phases.wipe.force.delta1=0.3")
    assert message.endswith(
        "phases.wipe.force is ambiguous: it may be phases.wipe.stack.contact.0 or "
        "phases.wipe.stack.contact.1"
    )
    message = set_error(path, "phases.wipe.stack.contact.force.delta1=0.3")
    assert message.endswith(
        "phases.wipe.stack.contact.force is ambiguous: it may be "
        "phases.wipe.stack.contact.0 or phases.wipe.stack.contact.1"
    )


def test_a_type_the_stack_lacks_names_the_nearest() -> None:
    assert set_error(WIPE, "phases.wipe.torque_limits.fraction=1") == (
        "--set 'phases.wipe.torque_limits.fraction=1': no 'torque_limits' item in the stack "
        "of phases.wipe (did you mean 'path_limits'?)"
    )
    # none near: the types the stack has
    assert set_error(WIPE, "phases.wipe.normal_position.gain=1").endswith(
        "no 'normal_position' item in the stack of phases.wipe (it has joint_limits, "
        "force_bounds, clik, path_limits, force, path_tracking, min_joint_velocity)"
    )
    message = set_error(WIPE, "phases.approach.force.delta1=0.3")
    assert message == (
        "--set 'phases.approach.force.delta1=0.3': no 'force' item in the stack of "
        "phases.approach (it has joint_limits, clik, path_limits, path_tracking, "
        "min_joint_velocity)"
    )
    # a misspelt type is a phase key the phase lacks: the nearest key or type is named
    message = set_error(WIPE, "phases.wipe.forse.delta1=0.3")
    assert message.endswith("no key 'forse' in phases.wipe (did you mean 'force'?)")


def test_a_joint_move_has_no_stack_to_address() -> None:
    message = set_error(WIPE, "phases.home.joint_limits.gain=1")
    assert message.endswith("no 'joint_limits' item in phases.home: it has no stack")


def test_a_type_keeps_its_meaning_when_the_stack_is_reordered(tmp_path: Path) -> None:
    """The force level moved above path_limits: the named key follows it, the positional
    key now lands elsewhere."""
    path = variant(
        tmp_path,
        (FORCE_LEVEL, ""),
        ("      - [path_limits: {sd_max: 0.1", FORCE_LEVEL + "      - [path_limits: {sd_max: 0.1"),
    )
    phase = wipe(path)
    assert phase.stack is not None and phase.stack[2][0].type == "force"
    moved = wipe(path, "phases.wipe.force.delta1=0.3").stack
    shipped = wipe(WIPE, "phases.wipe.force.delta1=0.3").stack
    assert moved is not None and shipped is not None
    assert moved[2][0].delta1 == shipped[3][0].delta1 == 0.3
    assert moved[3][0].type == "path_limits"
    message = set_error(path, "phases.wipe.stack.3.force.delta1=0.3")
    assert "no item 'force' in phases.wipe.stack.3 (it has path_limits)" in message


# --- named levels -----------------------------------------------------------------------


def test_a_named_level_validates_to_the_same_stack(tmp_path: Path) -> None:
    """Naming levels changes nothing but their names: the validated stack, and so the
    compiled task and its run, are those of the unnamed file."""
    phase = wipe(named(tmp_path))
    assert phase.level_names == (None, None, None, "contact", "track", None)
    assert phase.stack == wipe(WIPE).stack
    assert wipe(WIPE).level_names == (None,) * 6
    assert load_task(WIPE).spec.phases[0].level_names == ()  # a joint move: no stack


def test_a_named_level_is_addressed_by_its_name(tmp_path: Path) -> None:
    path = named(tmp_path)
    for key in (
        "phases.wipe.stack.contact.force.delta1",
        "phases.wipe.stack.contact.0.delta1",
        "phases.wipe.stack.3.force.delta1",  # positions still work
        "phases.wipe.force.delta1",
    ):
        phase = wipe(path, f"{key}=0.3")
        assert phase.stack is not None and phase.stack[3][0].delta1 == 0.3, key
        assert phase.level_names[3] == "contact"
    phase = wipe(path, "phases.wipe.stack.track.path_tracking.qp=0.5")
    assert phase.stack is not None and phase.stack[4][0].qp == 0.5


def test_a_named_level_keeps_its_meaning_when_the_stack_is_reordered(tmp_path: Path) -> None:
    named_level = "      - {name: contact, items: [force: {reference: 3, delta1: 0.03}]}\n"
    limits = "      - [path_limits: {sd_max: 0.1"
    path = variant(tmp_path, (FORCE_LEVEL, ""), (limits, named_level + limits))
    phase = wipe(path, "phases.wipe.stack.contact.force.delta1=0.3")
    assert phase.level_names[2] == "contact"
    assert phase.stack is not None and phase.stack[2][0].delta1 == 0.3


def test_a_named_level_replaced_by_a_list_keeps_its_name(tmp_path: Path) -> None:
    phase = wipe(named(tmp_path), "phases.wipe.stack.contact=[force: {reference: 2}]")
    assert phase.level_names[3] == "contact"
    assert phase.stack is not None and phase.stack[3][0].reference == 2


def test_an_unknown_level_name_names_the_levels(tmp_path: Path) -> None:
    message = set_error(named(tmp_path), "phases.wipe.stack.contct.force.delta1=0.3")
    assert message.endswith("no item 'contct' in phases.wipe.stack (did you mean 'contact'?)")
    message = set_error(named(tmp_path), "phases.wipe.stack.polish.force.delta1=0.3")
    assert message.endswith("no item 'polish' in phases.wipe.stack (it has contact, track)")
    message = set_error(WIPE, "phases.wipe.stack.contact.force.delta1=0.3")
    assert message.endswith(
        "no item 'contact' in phases.wipe.stack (it has no names: address its items by "
        "index, 0 to 5)"
    )


def test_level_names_are_unique_in_a_phase(tmp_path: Path) -> None:
    path = variant(
        tmp_path,
        (
            WIPE_TAIL,
            "      - {name: contact, items: [force: {reference: 3}]}\n"
            "      - {name: contact, items: [path_tracking]}\n",
        ),
    )
    with pytest.raises(SpecError) as info:
        load_task(path)
    line = line_of(path, "{name: contact, items: [path_tracking]}")
    assert str(info.value) == (
        f"{path}:{line}: phases[2].stack[4].name: level name 'contact' is given twice "
        "(levels 3 and 4); a phase's level names are unique"
    )


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("'3'", "a level name starts with a letter or '_'"),
        ("'-1'", "a level name starts with a letter or '_'"),
        ("a.b", "a level name starts with a letter or '_'"),
        ("con tact", "a level name starts with a letter or '_'"),
        ("''", "a level name starts with a letter or '_'"),
        ("3", "Input should be a valid string (got 3)"),
    ],
)
def test_a_level_name_is_never_a_number_nor_holds_a_dot(
    tmp_path: Path, name: str, message: str
) -> None:
    path = variant(tmp_path, (FORCE_LEVEL, f"      - {{name: {name}, items: [force]}}\n"))
    with pytest.raises(SpecError) as info:
        load_task(path)
    line = line_of(path, "items: [force]}")
    assert str(info.value).startswith(f"{path}:{line}: phases[2].stack[3].name: {message}")


def test_errors_inside_a_named_level_point_at_its_item(tmp_path: Path) -> None:
    path = variant(
        tmp_path,
        (FORCE_LEVEL, "      - name: contact\n        items:\n          - force: {delta1: x}\n"),
    )
    line = line_of(path, "- force: {delta1: x}")
    with pytest.raises(SpecError) as info:
        load_task(path)
    assert str(info.value).startswith(
        f"{path}:{line}: phases[2].stack[3].items[0].force.delta1: Input should be a valid "
    )
    # the compiler's checks (here the force loop's stability, 4.28) point there too
    path = variant(
        tmp_path,
        (FORCE_LEVEL, "      - name: contact\n        items:\n          - force: {reference: 3}\n"),
    )
    line = line_of(path, "- force: {reference: 3}")
    item = ("phases", 2, "stack", 3, 0, "force")
    assert load_task(path).line_of(item) == line
    assert load_task(WIPE).line_of(item) == line_of(WIPE, FORCE_LEVEL.strip())
    with pytest.raises(SpecError) as info:
        api.load(path, ["phases.wipe.force.delta1=0.004"])
    assert str(info.value).startswith(f"{path}:{line}: phases[2].stack[3].items[0].force.delta1: ")
    assert "4.28" in str(info.value)


def test_a_named_level_without_items_or_with_other_keys(tmp_path: Path) -> None:
    path = variant(tmp_path, (FORCE_LEVEL, "      - {name: contact, itms: [force]}\n"))
    with pytest.raises(SpecError, match=r"phases\[2\]\.stack\[3\]: Field required"):
        load_task(path)
    # a mapping that is no named level is still asked to be a level's list
    path = variant(tmp_path, (FORCE_LEVEL, "      - force: {reference: 3}\n"))
    with pytest.raises(SpecError, match=r"phases\[2\]\.stack\[3\]: Input should be a valid list"):
        load_task(path)


def test_the_resolved_configuration_keeps_level_names(tmp_path: Path) -> None:
    phase = wipe(named(tmp_path))
    dumped = phase.model_dump(mode="json")
    assert dumped["stack"][3] == {
        "name": "contact",
        "items": [
            {"type": "force", "reference": 3, "delta1": 0.03, "delta2": None, "stiffness": None}
        ],
    }
    assert isinstance(dumped["stack"][2], list)
    back = PhaseSpec.model_validate(dumped)
    assert back == phase and back.level_names == phase.level_names
    # an unnamed stack dumps as lists, as before
    assert all(isinstance(level, list) for level in wipe(WIPE).model_dump()["stack"])


# --- positions --------------------------------------------------------------------------


@pytest.mark.parametrize(
    "key",
    [
        "phases.2.stack.3.0.delta1",
        "phases.wipe.stack.3.0.force.delta1",
        "phases.wipe.stack.3.force.delta1",
        "phases.-2.stack.-3.-1.delta1",
    ],
)
def test_positional_keys_still_work(key: str) -> None:
    phase = wipe(WIPE, f"{key}=0.3")
    assert phase.stack is not None and phase.stack[3][0].delta1 == 0.3


def test_an_index_then_the_wrong_type_is_an_error() -> None:
    message = set_error(WIPE, "phases.wipe.stack.3.0.clik.rows=[y]")
    assert message.endswith("phases.wipe.stack.3.0 is 'force', not 'clik'")


# --- the one grammar, on validated and on raw data ----------------------------------------


RAW: dict[str, Any] = yaml.safe_load(
    """
robot: robot.yaml
task_arm: left
scene: {surface: {pose: {position: [0.5, 0, 0]}}}
phases:
  - name: wipe
    path: {circle: {radius: 0.05}}
    stack:
      - [joint_limits]
      - {name: contact, items: [force: {reference: 3}, clik]}
      - [force_bounds: {lower: 1, upper: 5}, path_tracking]
"""
)


@pytest.mark.parametrize(
    ("key", "message"),
    [
        ("phases.wipe.stack.contact.hold.x", "no item 'hold' in phases.wipe.stack.contact"),
        ("phases.wipe.stack.9", "no item '9' in phases.wipe.stack"),
        ("phases.wipe.hold.x", "no 'hold' item in the stack of phases.wipe"),
        ("phases.wipe.stack.1.0.clik", "phases.wipe.stack.1.0 is 'force', not 'clik'"),
    ],
)
def test_the_raw_data_and_the_validated_task_fail_alike(key: str, message: str) -> None:
    """``apply_override`` (on a file's data) and ``check_key`` (on the validated task)
    walk the same steps and say the same."""
    data = copy.deepcopy(RAW)
    with pytest.raises(SpecError) as raw:
        apply_override(data, f"{key}=1")
    assert message in str(raw.value)
    with pytest.raises(ForcectlError) as checked:
        check_key(TaskSpec.model_validate(copy.deepcopy(RAW)), key)
    assert message in str(checked.value)


def test_raw_overrides_by_name_by_type_and_by_position() -> None:
    data = copy.deepcopy(RAW)
    apply_override(data, "phases.wipe.stack.contact.force.reference=2")
    apply_override(data, "phases.wipe.force_bounds.lower=1")
    apply_override(data, "phases.0.stack.2.1.qp=0.5")
    apply_override(data, "phases.wipe.clik.rows=[y]")
    assert data["phases"][0]["stack"] == [
        ["joint_limits"],
        {"name": "contact", "items": [{"force": {"reference": 2}}, {"clik": {"rows": ["y"]}}]},
        [{"force_bounds": {"lower": 1, "upper": 5}}, {"path_tracking": {"qp": 0.5}}],
    ]
