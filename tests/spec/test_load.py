"""load_task, --set overrides, the schema command, and the force-loop checks (4.27-4.28)."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from forcectl import api
from forcectl.cli import app
from forcectl.errors import SpecError
from forcectl.spec.load import apply_override, format_loc, load_task
from tests.locations import ROBOTS, TASKS, line_of

WIPE = TASKS / "wipe_circle.yaml"
SHIPPED = sorted(TASKS.glob("*.yaml"))
FORCE = "phases.wipe.force"
"""The force-reference constraint of wipe_circle.yaml."""
BOUNDS = "phases.wipe.force_bounds"
"""The force-bounds constraint of wipe_circle.yaml."""
FORCE_LINE = line_of(WIPE, "[force: {reference: 3")
BOUNDS_LINE = line_of(WIPE, "[force_bounds: {lower: 1")
CYCLE_LINE = line_of(WIPE, "cycle_time:")

runner = CliRunner()


# --- load_task --------------------------------------------------------------------------


def test_the_shipped_tasks_are_these():
    assert [p.name for p in SHIPPED] == [
        "force_bounds_circle.yaml",
        "identify_friction.yaml",
        "petri_dish.yaml",
        "wipe_circle.yaml",
        "wipe_circle_panda.yaml",
        "wipe_circle_sensorless.yaml",
        "wipe_circle_ur5.yaml",
        "wipe_cooperative.yaml",
        "wipe_moving_surface.yaml",
    ]


@pytest.mark.parametrize("path", SHIPPED, ids=[p.name for p in SHIPPED])
def test_validate_accepts_every_shipped_task(path: Path):
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 0, result.stderr
    assert f"{path}: ok (" in result.stdout
    assert result.stderr == ""


def test_load_task_reads_task_and_robot():
    task = load_task(WIPE)
    assert task.path == WIPE
    assert task.robot_path == (ROBOTS / "baxter.yaml").resolve()
    assert task.robot.name == "baxter"
    assert [p.name for p in task.spec.phases] == ["home", "approach", "wipe", "retract"]
    assert task.spec.cycle_time == 0.004
    assert task.spec.scene.surface.stiffness == 1000
    force = task.spec.phases[2].stack[3][0]
    assert (force.type, force.reference, force.delta1) == ("force", 3, 0.03)
    assert force.delta2 is None and force.stiffness is None
    assert task.overrides == ()


def test_load_task_accepts_str_paths():
    assert load_task(str(WIPE)).path == WIPE


def test_errors_point_at_the_field_line():
    task = load_task(WIPE)
    lines = WIPE.read_text().splitlines()
    line = next(i for i, text in enumerate(lines, 1) if "[force: {reference: 3" in text)
    err = task.error(("phases", 2, "stack", 3, 0, "force", "delta1"), "boom")
    assert str(err) == f"{WIPE}:{line}: phases[2].stack[3][0].force.delta1: boom"
    # a field the file does not have: the line of the deepest key it does have
    err = task.error(("phases", 2, "stack", 3, 0, "force", "stiffness"), "boom")
    assert str(err).startswith(f"{WIPE}:{line}: ")
    assert str(task.robot_error(("urdf", "path"), "x")).startswith(f"{task.robot_path}:6: ")


def test_format_loc():
    assert format_loc(()) == "(top level)"
    assert format_loc(("phases", 2, "stack", 3, 0, "force")) == "phases[2].stack[3][0].force"
    assert format_loc(("scene", "surface", "stiffness")) == "scene.surface.stiffness"


# --- apply_override ---------------------------------------------------------------------


def _data() -> dict[str, Any]:
    return {
        "cycle_time": 0.004,
        "scene": {"surface": {"held_by": "right", "stiffness": 1000}},
        "phases": [
            {"name": "home", "joint_move": {"left": [0.0, 0.1]}},
            {
                "name": "wipe",
                "stack": [
                    ["joint_limits"],
                    [{"force_bounds": {"lower": 1, "upper": 5}}, {"clik": {"rows": ["y"]}}],
                    [{"path_limits": None}],
                    [{"force": {"reference": 3, "delta1": 0.03}}],
                ],
            },
        ],
    }


def override(assignment: str, data: dict[str, Any] | None = None) -> dict[str, Any]:
    data = copy.deepcopy(_data()) if data is None else data
    apply_override(data, assignment)
    return data


def test_override_a_top_level_key():
    assert override("cycle_time=0.002")["cycle_time"] == 0.002


def test_override_a_nested_key():
    assert override("scene.surface.stiffness=500")["scene"]["surface"]["stiffness"] == 500


def test_override_creates_missing_mappings():
    data = override("scene.waviness.amplitude=0.01")
    assert data["scene"]["waviness"] == {"amplitude": 0.01}


def test_override_by_index():
    data = override("phases.1.stack.3.0.force.reference=2")
    assert data["phases"][1]["stack"][3][0]["force"]["reference"] == 2
    data = override("phases.0.joint_move.left.1=0.5")
    assert data["phases"][0]["joint_move"]["left"] == [0.0, 0.5]


def test_override_by_negative_index():
    assert override("phases.-1.timeout=5")["phases"][1]["timeout"] == 5


def test_override_by_phase_name():
    data = override("phases.wipe.timeout=30")
    assert data["phases"][1]["timeout"] == 30
    assert "timeout" not in data["phases"][0]


def test_override_by_constraint_type_in_a_level():
    data = override("phases.wipe.stack.3.force.reference=2")
    assert data["phases"][1]["stack"][3] == [{"force": {"reference": 2, "delta1": 0.03}}]
    data = override("phases.wipe.stack.1.clik.rows=[y, z]")
    assert data["phases"][1]["stack"][1][1] == {"clik": {"rows": ["y", "z"]}}
    assert data["phases"][1]["stack"][1][0] == {"force_bounds": {"lower": 1, "upper": 5}}


def test_override_gives_a_bare_or_null_constraint_its_parameters():
    data = override("phases.wipe.stack.0.joint_limits.foo=1")
    assert data["phases"][1]["stack"][0] == [{"joint_limits": {"foo": 1}}]
    data = override("phases.wipe.stack.2.path_limits.sd_max=0.2")
    assert data["phases"][1]["stack"][2] == [{"path_limits": {"sd_max": 0.2}}]


@pytest.mark.parametrize(
    ("raw", "value"),
    [
        ("3", 3),
        ("2.5", 2.5),
        ("-0.03", -0.03),
        ("true", True),
        ("null", None),
        ("[1, 2]", [1, 2]),
        ("{a: 1}", {"a": 1}),
        ("soft", "soft"),
        ("'3'", "3"),
        ('"1000 N/m"', "1000 N/m"),
        ("a=b", "a=b"),
        ("", ""),
        ("[unclosed", "[unclosed"),
    ],
)
def test_override_values_are_yaml(raw: str, value: Any):
    assert override(f"scene.surface.stiffness={raw}")["scene"]["surface"]["stiffness"] == value


@pytest.mark.parametrize(
    ("assignment", "message"),
    [
        ("cycle_time", "expected dotted.key=value"),
        ("=3", "empty key"),
        ("...=3", "empty key"),
        ("phases.nosuch.timeout=1", "no item 'nosuch' in phases (it has home, wipe)"),
        ("phases.7.timeout=1", "no item '7' in phases (it has home, wipe)"),
        ("cycle_time.x=1", "cycle_time is a value (0.004), not a mapping or a list"),
    ],
)
def test_override_errors(assignment: str, message: str):
    with pytest.raises(SpecError) as info:
        override(assignment)
    assert message in str(info.value)
    assert f"--set {assignment!r}" in str(info.value)


def test_load_task_applies_overrides_and_remembers_them():
    sets = [f"{FORCE}.reference=2", "phases.wipe.timeout=30", "cycle_time=0.005"]
    task = load_task(WIPE, sets)
    assert task.spec.phases[2].stack[3][0].reference == 2
    assert task.spec.phases[2].timeout == 30
    assert task.spec.cycle_time == 0.005
    assert task.overrides == tuple(sets)
    assert load_task(WIPE).spec.phases[2].stack[3][0].reference == 3  # the file is untouched


def test_an_override_that_breaks_the_task_points_at_the_file():
    with pytest.raises(SpecError) as info:
        load_task(WIPE, [f"{FORCE}.delta1=-1"])
    assert str(info.value).startswith(f"{WIPE}:{FORCE_LINE}: phases[2].stack[3][0].force.delta1: ")


def test_an_unknown_set_key_is_the_command_lines_error_with_the_nearest_key():
    """Not the file's: no file line; the nearest valid name at the level that failed, or
    the names there when none is near."""
    with pytest.raises(SpecError) as info:
        load_task(WIPE, [f"{FORCE}.refrence=2"])
    assert str(info.value) == (
        f"--set '{FORCE}.refrence=2': no key 'refrence' in {FORCE} (did you mean 'reference'?)"
    )
    with pytest.raises(SpecError, match=r"no item 'wip' in phases \(did you mean 'wipe'\?\)"):
        load_task(WIPE, ["phases.wip.timeout=5"])
    with pytest.raises(SpecError) as info:
        load_task(WIPE, ["phases.polish.timeout=5"])
    assert "home, approach, wipe, retract" in str(info.value)


def test_validate_with_set_on_the_command_line():
    ok = runner.invoke(app, ["validate", str(WIPE), "--set", f"{FORCE}.reference=2"])
    assert ok.exit_code == 0, ok.stderr
    bad = runner.invoke(app, ["validate", str(WIPE), "--set", "cycle_time=fast"])
    assert bad.exit_code == 2
    assert bad.stderr.startswith(f"error: {WIPE}:{CYCLE_LINE}: cycle_time: ")


# --- schema -----------------------------------------------------------------------------


def test_schema_prints_the_task_json_schema():
    result = runner.invoke(app, ["schema"])
    assert result.exit_code == 0, result.stderr
    schema = json.loads(result.stdout)
    assert schema["type"] == "object"
    assert {"phases", "scene", "robot", "task_arm", "cycle_time"} <= set(schema["properties"])
    assert {"robot", "task_arm", "scene", "phases"} <= set(schema["required"])
    assert schema["additionalProperties"] is False


# --- force-loop stability (4.27-4.28) ---------------------------------------------------


def poles(G: float, R: float) -> np.ndarray:
    """Roots of z² + z(2R − 2GR + 1)/(2GR) + (1 − 2R)/(2GR), eq. (4.27), computed here."""
    return np.roots([1.0, (2 * R - 2 * G * R + 1) / (2 * G * R), (1 - 2 * R) / (2 * G * R)])


def radius(G: float, R: float) -> float:
    return float(np.max(np.abs(poles(G, R))))


def check(overrides: list[str]) -> SpecError | None:
    """None if wipe_circle.yaml with ``overrides`` compiles, else the error."""
    try:
        api.load(WIPE, overrides)
    except SpecError as exc:
        return exc
    return None


def test_the_shipped_force_loop_is_stable():
    # δ1 = 0.03 s, Ts = 4 ms: G = 7.5, and K = K_amb: R = 1
    assert radius(7.5, 1.0) < 1
    assert check([]) is None


def test_g_equal_one_is_the_stability_limit():
    # (4.28): with R = 1, one pole sits on the unit circle at G = 1
    assert radius(1.0, 1.0) == pytest.approx(1.0)
    assert radius(1.0 + 1e-3, 1.0) < 1 < radius(1.0 - 1e-3, 1.0)


@pytest.mark.parametrize("where", [FORCE, BOUNDS])
def test_delta1_slightly_above_ts_is_accepted(where: str):
    assert radius(0.0041 / 0.004, 1.0) < 1
    assert check([f"{where}.delta1=0.0041"]) is None


@pytest.mark.parametrize(("where", "line"), [(FORCE, FORCE_LINE), (BOUNDS, BOUNDS_LINE)])
def test_delta1_equal_to_ts_is_rejected(where: str, line: int):
    err = check([f"{where}.delta1=0.004"])
    assert err is not None
    message = str(err)
    kind = where.rsplit(".", 1)[1]
    assert message.startswith(f"{WIPE}:{line}: phases[2].stack[")
    assert f"{kind}.delta1: " in message
    assert "4.28" in message and "stability" in message
    assert "cycle time" in message


def test_delta1_equal_to_ts_on_the_command_line():
    result = runner.invoke(app, ["validate", str(WIPE), "--set", f"{FORCE}.delta1=0.004"])
    assert result.exit_code == 2
    assert len(result.stderr.splitlines()) == 1
    assert "4.28" in result.stderr


def test_delta1_equal_to_a_longer_cycle_time_is_rejected():
    """Ts comes from the task's cycle_time: δ1 = Ts = 0.03 s is G = 1 too."""
    err = check(["cycle_time=0.03"])
    assert err is not None and "4.28" in str(err) and "delta1" in str(err)
    assert check(["cycle_time=0.029"]) is None


def test_delta1_below_ts_with_delta2_below_it_is_rejected_as_unstable():
    err = check([f"{FORCE}.delta1=0.002", f"{FORCE}.delta2=0.002"])
    assert err is not None
    assert "force.delta1" in str(err) and "4.28" in str(err) and "stability" in str(err)


@pytest.mark.parametrize("delta1", [0.0039, 0.002])
def test_delta1_below_ts_is_rejected_with_the_stability_reason(delta1: float):
    assert radius(delta1 / 0.004, 1.0) > 1
    err = check([f"{FORCE}.delta1={delta1}"])
    assert err is not None
    assert "force.delta1:" in str(err)
    assert "4.28" in str(err) and "stability" in str(err)


def test_delta2_above_delta1_is_rejected():
    err = check([f"{FORCE}.delta2=0.05"])
    assert err is not None and "force.delta2" in str(err)


# (δ1 [s], K [N/m] of the constraint, K_amb [N/m] of the surface); Ts = 4 ms throughout
STIFFNESS_CASES = [
    (0.03, 10, 1000),  # R = 0.01
    (0.03, 50, 1000),  # R = 0.05
    (0.03, 70, 1000),  # R = 0.07
    (0.03, 1000, 20000),  # R = 0.05, through K_amb
    (0.03, 5000, 1000),  # R = 5
    (0.006, 150, 1000),  # G = 1.5, R = 0.15
    (0.006, 300, 1000),  # G = 1.5, R = 0.3
]


def _overrides(delta1: float, K: float, K_amb: float) -> list[str]:
    return [
        f"{FORCE}.delta1={delta1}",
        f"{FORCE}.stiffness={K}",
        f"scene.surface.stiffness={K_amb}",
        # keep the bounds constraint's loop stable whatever K_amb is
        f"{BOUNDS}.stiffness={K_amb}",
    ]


def test_the_stiffness_cases_include_stable_and_unstable_loops():
    verdicts = [radius(d1 / 0.004, K / K_amb) < 1 for d1, K, K_amb in STIFFNESS_CASES]
    assert True in verdicts and False in verdicts
    # none is so close to the boundary that rounding could flip it
    assert all(abs(radius(d1 / 0.004, K / K_amb) - 1) > 0.02 for d1, K, K_amb in STIFFNESS_CASES)


@pytest.mark.parametrize(("delta1", "K", "K_amb"), STIFFNESS_CASES)
def test_stiffness_ratio_stability_follows_4_27(delta1: float, K: float, K_amb: float):
    G, R = delta1 / 0.004, K / K_amb
    err = check(_overrides(delta1, K, K_amb))
    if radius(G, R) < 1:
        assert err is None, str(err)
    else:
        assert err is not None, f"G = {G}, R = {R}: poles {np.abs(poles(G, R))} accepted"
        message = str(err)
        assert message.startswith(f"{WIPE}:{FORCE_LINE}: phases[2].stack[3][0].force.delta1: ")
        assert "K/K_amb" in message and "(4.27)" in message


def test_unstable_small_stiffness_ratio_on_the_command_line():
    # R = 0.01 at G = 7.5: |poles| ≈ 4.27, 1.53
    assert radius(7.5, 0.01) > 1
    result = runner.invoke(app, ["validate", str(WIPE), "--set", f"{FORCE}.stiffness=10"])
    assert result.exit_code == 2
    assert result.stderr.startswith(
        f"error: {WIPE}:{FORCE_LINE}: phases[2].stack[3][0].force.delta1: "
    )
    assert len(result.stderr.splitlines()) == 1


def test_a_stack_item_by_index_reaches_its_parameters():
    """``stack.3.0.delta1``, ``stack.3.0.force.delta1`` and ``stack.3.force.delta1`` are the
    same field (the file writes the item ``{force: {…}}``)."""
    for key in (
        "phases.2.stack.3.0.delta1",
        "phases.wipe.stack.3.0.force.delta1",
        f"{FORCE}.delta1",
    ):
        assert load_task(WIPE, [f"{key}=0.3"]).spec.phases[2].stack[3][0].delta1 == 0.3


@pytest.mark.parametrize(
    ("old", "new", "suggested"),
    [
        ("stiffness: 1000}   # K_amb", "stifness: 1000}   # K_amb", "stiffness"),  # scene
        # inside a stack item: that constraint's fields
        (
            "[force: {reference: 3, delta1: 0.03}]",
            "[force: {reference: 3, delta11: 0.03}]",
            "delta1",
        ),
        ("solver: hqp", "solvr: hqp", "solver"),
        ("[force: {reference: 3, delta1: 0.03}]", "[force: {reference: 3, kp: 0.03}]", None),
    ],
)
def test_an_unknown_key_names_the_nearest_field_there(
    tmp_path: Path, old: str, new: str, suggested: str | None
) -> None:
    """A typo of a field gets "did you mean" with the field of that very model (force
    has no kp, though clik has: no suggestion from another constraint)."""
    text = WIPE.read_text()
    assert old in text
    path = tmp_path / "typo.yaml"
    path.write_text(text.replace(old, new).replace("../robots/", f"{ROBOTS}/"))
    with pytest.raises(SpecError) as info:
        load_task(path)
    message = str(info.value)
    assert "unknown key" in message
    if suggested:
        assert message.endswith(f"(did you mean {suggested!r}?)")
    else:
        assert "did you mean" not in message


def test_an_empty_stack_item_names_the_constraint_types() -> None:
    with pytest.raises(SpecError) as info:
        load_task(WIPE, ["phases.wipe.stack.0=[{}]"])
    message = str(info.value)
    assert "stack[0][0]: a stack item names its constraint type; expected one of" in message
    assert "force_bounds" in message and "discriminator" not in message
