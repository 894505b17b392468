"""A sweep's plan: values written back as ``--set`` text, grids, points, labels, and the
keys checked against the task with the nearest valid name suggested."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from forcectl.errors import ForcectlError
from forcectl.series.plan import (
    Axis,
    Point,
    SweepPlan,
    parse_grid,
    plan_from_json,
    plan_to_json,
    short_keys,
    yaml_text,
)
from forcectl.spec.keys import check_key
from forcectl.spec.load import load_task
from tests.locations import TASKS

WIPE = TASKS / "wipe_circle.yaml"

scalars = (
    st.none()
    | st.booleans()
    | st.integers(-(10**6), 10**6)
    | st.floats(allow_nan=False)
    | st.text(max_size=12)
)
values = st.recursive(
    scalars,
    lambda inner: (
        st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=6), inner, max_size=3)
    ),
    max_leaves=8,
)


@given(values)
def test_yaml_text_reads_back_as_the_value(value: object) -> None:
    assert yaml.safe_load(yaml_text(value)) == value


@pytest.mark.parametrize(
    ("value", "text"),
    [(1e-05, "1.0e-05"), (1e20, "1.0e+20"), (0.03, "0.03"), (None, "null"), ("surface", "surface")],
)
def test_yaml_text_of_values_pyyaml_would_misread(value: object, text: str) -> None:
    """PyYAML reads ``1e-05`` as a string: the mantissa gets a dot."""
    assert yaml_text(value) == text


def test_yaml_text_of_non_finite_floats() -> None:
    assert math.isnan(yaml.safe_load(yaml_text(float("nan"))))
    assert yaml.safe_load(yaml_text(float("-inf"))) == float("-inf")


def test_a_grid_is_one_yaml_flow_sequence() -> None:
    key, got = parse_grid("scene.waviness={amplitude: 0.005, k: 2}, null")
    assert key == "scene.waviness"
    assert got == ({"amplitude": 0.005, "k": 2}, None)
    assert parse_grid("a.b=0.03,0.3") == ("a.b", (0.03, 0.3))


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("a.b=", "no values (an empty grid)"),
        ("a.b", "expected KEY=v1,v2"),
        ("a.b=[1,", "not a YAML list"),
    ],
)
def test_bad_grids(text: str, message: str) -> None:
    with pytest.raises(ForcectlError, match=message.replace("(", r"\(").replace(")", r"\)")):
        parse_grid(text)


def test_short_keys_are_the_shortest_distinct_tails() -> None:
    keys = [
        "phases.wipe.force.delta1",
        "phases.wipe.force_bounds.delta1",
        "scene.surface.stiffness",
    ]
    assert short_keys(keys) == ["force.delta1", "force_bounds.delta1", "stiffness"]


def plan(*axes: Axis, mode: str = "product") -> SweepPlan:
    return SweepPlan("t", WIPE, ("x=1",), axes, mode)


def test_product_points_vary_the_first_axis_slowest() -> None:
    points = plan(
        Axis("a.p", (1, 2), where="--grid a.p"), Axis("b.q", ("u", "v"), where="--grid b.q")
    ).points()
    assert [p.label for p in points] == ["p=1,q=u", "p=1,q=v", "p=2,q=u", "p=2,q=v"]
    assert points[1].overrides == ("x=1", "a.p=1", "b.q=v")
    assert points[1].params == {"a.p": 1, "b.q": "v"}


def test_zip_pairs_the_values_and_needs_equal_lengths() -> None:
    points = plan(Axis("a.p", (1, 2)), Axis("b.q", (3, 4)), mode="zip").points()
    assert [p.label for p in points] == ["p=1,q=3", "p=2,q=4"]
    with pytest.raises(
        ForcectlError, match=r"zip: the axes have different lengths \(a.p: 2, b.q: 3\)"
    ):
        plan(Axis("a.p", (1, 2)), Axis("b.q", (3, 4, 5)), mode="zip").points()


def test_labels_name_the_points_and_must_differ() -> None:
    assert [p.label for p in plan(Axis("a.p", (1, 2), ("soft", "stiff"))).points()] == [
        "soft",
        "stiff",
    ]
    with pytest.raises(ForcectlError, match=r"duplicate label 'p=1' \(points 1 and 2\)"):
        plan(Axis("a.p", (1, 1))).points()


def test_values_become_safe_folder_names() -> None:
    (point,) = plan(Axis("scene.waviness", ({"amplitude": 0.005, "k": 2},))).points()
    assert point.label == "waviness=amplitude-0.005-k-2"
    assert "/" not in plan(Axis("a.p", ("x/y",))).points()[0].label


@pytest.mark.parametrize(
    ("label", "folder"),
    [
        ("flat,δ1 0.03 s", "flat_delta1_0.03_s"),  # the reproduction's: two labelled axes
        ("p=1,q=u", "p=1_q=u"),  # two --grid axes
        ("delta1=0.03", "delta1=0.03"),  # one --grid axis: as before
        ("ṡ_max 0.1 rad/s, K_amb 500 N/m", "s_max_0.1_rad_s_K_amb_500_N_m"),
        ("µs Δt", "mus_Deltat"),
    ],
)
def test_a_points_folder_is_its_label_in_ascii_without_spaces(label: str, folder: str) -> None:
    assert Point(label, {}, ()).folder == folder


def test_labelled_axes_keep_their_labels_and_run_in_ascii_folders() -> None:
    points = plan(
        Axis("a.p", (0, 1), ("flat", "wavy")), Axis("b.q", (0.03, 0.3), ("δ1 0.03 s", "δ1 0.3 s"))
    ).points()
    assert [p.label for p in points][:2] == ["flat,δ1 0.03 s", "flat,δ1 0.3 s"]
    assert [p.folder for p in points] == [
        "flat_delta1_0.03_s",
        "flat_delta1_0.3_s",
        "wavy_delta1_0.03_s",
        "wavy_delta1_0.3_s",
    ]


def test_labels_that_make_one_folder_are_refused() -> None:
    with pytest.raises(
        ForcectlError,
        match=r"labels 'a b' and 'a,b' \(points 1 and 2\) make the same run folder, 'a_b'",
    ):
        plan(Axis("a.p", (1, 2), ("a b", "a,b"))).points()


def test_empty_axes() -> None:
    with pytest.raises(ForcectlError, match="nothing to sweep"):
        plan().points()
    with pytest.raises(ForcectlError, match=r"--grid a\.p: no values"):
        plan(Axis("a.p", (), where="--grid a.p")).points()


@pytest.fixture(scope="module")
def wipe_spec():  # type: ignore[no-untyped-def]
    return load_task(WIPE).spec


@pytest.mark.parametrize(
    "key",
    [
        "phases.wipe.force.delta1",
        "phases.wipe.timeout",  # absent from the file: a default
        "phases.wipe.force.delta2",
        "scene.waviness",
        "scene.waviness.amplitude",  # waviness is null in the file
        "phases.2.path.circle.turns",
        "scene.surface.stiffness",
        "phases.home.joint_move.left",
    ],
)
def test_keys_a_task_may_hold(wipe_spec, key: str) -> None:  # type: ignore[no-untyped-def]
    check_key(wipe_spec, key)


@pytest.mark.parametrize(
    ("key", "message"),
    [
        (
            "phases.wipe.force.delta_1",
            "no key 'delta_1' in phases.wipe.force (did you mean 'delta1'?)",
        ),
        ("phases.wpe.timeout", "no item 'wpe' in phases (did you mean 'wipe'?)"),
        (
            "phases.wipe.stack.3.forc.delta1",
            "no item 'forc' in phases.wipe.stack.3 (did you mean 'force'?)",
        ),
        ("scene.wavyness", "no key 'wavyness' in scene (did you mean 'waviness'?)"),
        (
            "scene.waviness.amplitud",
            "no key 'amplitud' in scene.waviness (did you mean 'amplitude'?)",
        ),
        ("phases.wipe.stack.9", "no item '9' in phases.wipe.stack"),
        ("cycle_time.x", "cycle_time is a value (0.004), not a mapping or a list"),
    ],
)
def test_unknown_keys_suggest_the_nearest(wipe_spec, key: str, message: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ForcectlError) as info:
        check_key(wipe_spec, key)
    assert str(info.value) == message


def test_the_plan_round_trips_through_sweep_json(tmp_path: Path) -> None:
    original = SweepPlan(
        "n",
        WIPE.resolve(),
        ("a=1",),
        (Axis("k.x", (0.1, {"a": 1}), ("p", "q")),),
        "zip",
        ("m",),
        ("force_s",),
    )
    back = plan_from_json(plan_to_json(original), "sweep.json")
    assert [p.overrides for p in back.points()] == [p.overrides for p in original.points()]
    assert [p.label for p in back.points()] == ["p", "q"]
    assert (back.mode, back.metrics, back.figures) == ("zip", ("m",), ("force_s",))
    with pytest.raises(ForcectlError, match=r"sweep\.json: not a sweep.s plan"):
        plan_from_json({"name": "x"}, "sweep.json")
