"""The compiler: task spec -> phases of stacks, what the constraints declare, located errors."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.api import load
from forcectl.constraints import CONSTRAINTS, Needs
from forcectl.errors import SpecError
from forcectl.spec.task import TaskSpec
from tests.constraints.ctxhelp import random_context
from tests.constraints.test_force import thesis_row
from tests.locations import TASKS, line_of

WIPE = TASKS / "wipe_circle.yaml"


def phase(task, name):  # type: ignore[no-untyped-def]
    return next(p for p in task.phases if p.name == name)


def test_levels_follow_the_file_in_priority_order() -> None:
    wipe = phase(load(WIPE), "wipe")
    assert wipe.stack.names == [
        "joint_limits",
        "force_bounds(1..5 N)+clik(y,z,rx,ry,rz)",
        "path_limits",
        "force(3 N)",
        "path_tracking",
        "min_joint_velocity",
    ]


def test_a_named_level_keeps_its_name_in_the_stack(tmp_path) -> None:  # type: ignore[no-untyped-def]
    text = WIPE.read_text().replace(
        "      - [force: {reference: 3, delta1: 0.03}]\n",
        "      - {name: contact, items: [force: {reference: 3, delta1: 0.03}]}\n",
    )
    assert "name: contact" in text
    named = tmp_path / "wipe_named.yaml"
    named.write_text(text.replace("../robots/", f"{TASKS.parent / 'robots'}/"))
    wipe = phase(load(named), "wipe")
    assert wipe.stack.names[3] == "contact"
    assert wipe.stack.names[1] == "force_bounds(1..5 N)+clik(y,z,rx,ry,rz)"  # unnamed


def test_what_the_constraints_declare_reaches_the_phase() -> None:
    """Force bounds (level 1) and reference (level 3) merge into one target; the planner's
    limits come from path_limits; the path error is measured on the CLIK's y and z only."""
    task = load(WIPE)
    wipe = phase(task, "wipe")
    assert (wipe.force_target.reference, wipe.force_target.lower, wipe.force_target.upper) == (
        3.0,
        1.0,
        5.0,
    )
    assert wipe.speed_limits == (0.1, 0.5)
    assert wipe.tracked_rows == (1, 2)
    approach = phase(task, "approach")
    assert approach.tracked_rows == (0, 1, 2)
    assert approach.force_target.reference is None and approach.force_target.lower is None


def test_a_joint_move_gets_the_default_stack_and_its_target() -> None:
    task = load(WIPE)
    home = phase(task, "home")
    assert home.stack.names == ["joint_limits", "joint_reference", "min_joint_velocity"]
    assert home.speed_limits is None
    assert len(home.active) == 14 and home.joint_target is not None
    assert home.joint_target[0] == pytest.approx(0.012)  # left s0, the file's first value


def test_defaults_of_the_force_loop_come_from_the_scene() -> None:
    """δ2 defaults to Ts (4.26) and K to the scene's K_amb (R = 1)."""
    task = load(WIPE, ["scene.surface.stiffness=2500"])
    (force,) = [c for c in phase(task, "wipe").constraints if c.name == "force"]
    assert force.delta2 == task.Ts
    assert force.stiffness == 2500


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("phases.home.stack=[[joint_limits], [force: {reference: 1}]]", "needs a path"),
        ("phases.wipe.stack.5=[joint_reference]", "'joint_reference' needs a joint move"),
        (
            "phases.wipe.force.delta1=0.004",
            r"stack\[3\]\[0\]\.force\.delta1: delta1 = 0.004 s must be greater",
        ),
        ("phases.wipe.force.delta2=0.05", r"force\.delta2: delta2 = 0.05 s exceeds"),
        ("phases.wipe.stack.1=[]", "a level needs at least one constraint"),
    ],
)
def test_errors_name_the_stack_item(override: str, message: str) -> None:
    with pytest.raises(SpecError, match=message) as err:
        load(WIPE, [override])
    assert str(err.value).startswith(f"{WIPE}:")


def test_the_stack_item_union_is_the_registry() -> None:
    """Every registered constraint can be written in a task file and nothing else can: the
    union in the JSON Schema is derived from the registry, with each type's tag its name."""
    schema = TaskSpec.model_json_schema()
    mapping = schema["$defs"]["PhaseSpec"]["properties"]["stack"]["anyOf"][0]["items"]["items"]
    tags = set(mapping["discriminator"]["mapping"])
    assert tags == set(CONSTRAINTS)
    for name, cls in CONSTRAINTS.items():
        assert cls.Spec.model_fields["type"].default == name
        assert cls.needs <= set(Needs)


def test_a_force_reference_outside_higher_bounds_is_warned_about() -> None:
    """Strict priority: bounds 1..5 N at level 1 win over a 6 N reference at level 3."""
    assert load(WIPE).warnings == []
    (warning,) = load(WIPE, ["phases.wipe.force.reference=6"]).warnings
    line = line_of(WIPE, "[force: {reference: 3")
    assert warning.startswith(f"{WIPE}:{line}: phase 'wipe'")
    assert "outside the bounds 1..5 N" in warning


def test_a_cycles_block_is_each_constraints_rows_and_outlives_the_next_cycle() -> None:
    """``Stack.problem`` writes every constraint in place into one block: level by level
    the rows equal each constraint's ``rows`` alone (its own zeroed arrays), and a problem
    keeps its values when the next cycle writes the block again."""
    wipe = phase(load(WIPE), "wipe")
    rng = np.random.default_rng(5)
    first_ctx, second_ctx = random_context(rng), random_context(rng)
    first = wipe.stack.problem(first_ctx)
    kept = [array.copy() for array in first.stacked()[:3]]
    second = wipe.stack.problem(second_ctx)
    for array, before in zip(first.stacked()[:3], kept, strict=True):
        np.testing.assert_array_equal(array, before)
    assert not np.array_equal(first.stacked()[0], second.stacked()[0])
    for problem, ctx in ((first, first_ctx), (second, second_ctx)):
        assert len(problem.levels) == len(wipe.stack.levels)
        for level, compiled in zip(problem.levels, wipe.stack.levels, strict=True):
            alone = [c.rows(ctx) for c in compiled.constraints]
            np.testing.assert_array_equal(level.A, np.vstack([r.A for r in alone]))
            np.testing.assert_array_equal(level.lower, np.concatenate([r.lower for r in alone]))
            np.testing.assert_array_equal(level.upper, np.concatenate([r.upper for r in alone]))
            assert level.name == compiled.name


def test_a_parameter_changed_inside_a_phase_reaches_its_rows() -> None:
    """The compiled constraints read their parameters every cycle (``constraints.compiled``):
    after a change, with the block's layout already made, every level's rows are again
    each constraint's rows alone, and the force row is (4.18)–(4.19) with the new f_ref."""
    wipe = phase(load(WIPE), "wipe")
    ctx = random_context(np.random.default_rng(8))
    before = wipe.stack.problem(ctx)
    by_name = {c.name: c for c in wipe.constraints}
    by_name["force"].reference = 4.0  # type: ignore[attr-defined]
    by_name["clik"].kp = 20.0  # type: ignore[attr-defined]
    by_name["path_limits"].sd_max = 0.02  # type: ignore[attr-defined]
    by_name["path_tracking"].wv = 2.0  # type: ignore[attr-defined]
    after = wipe.stack.problem(ctx)
    for level, compiled, old in zip(after.levels, wipe.stack.levels, before.levels, strict=True):
        alone = [c.rows(ctx) for c in compiled.constraints]
        np.testing.assert_array_equal(level.A, np.vstack([r.A for r in alone]))
        np.testing.assert_array_equal(level.lower, np.concatenate([r.lower for r in alone]))
        np.testing.assert_array_equal(level.upper, np.concatenate([r.upper for r in alone]))
        changed = {c.name for c in compiled.constraints} & {"force", "clik", "path_limits"}
        if changed or level.name == "path_tracking":
            rows, old_rows = (np.c_[lv.A, lv.lower, lv.upper] for lv in (level, old))
            assert not np.array_equal(rows, old_rows), level.name
    force = by_name["force"]
    (row,) = [
        lv
        for lv, compiled in zip(after.levels, wipe.stack.levels, strict=True)
        if force in compiled.constraints
    ]
    A, b = thesis_row(ctx, 4.0, force.delta1, force.delta2, force.stiffness)  # type: ignore[attr-defined]
    np.testing.assert_allclose(row.A[0, : ctx.n_joints], A, rtol=1e-13)
    assert row.lower[0] == row.upper[0] == pytest.approx(b, rel=1e-12, abs=1e-12)
