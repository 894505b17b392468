"""Baseline files and their tests, without running anything: the schema and its located
errors, the tolerance and bound semantics, and ``--update``'s text edit (values replaced
or inserted, everything else of the file kept byte for byte)."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from forcectl.check.baseline import MetricSpec, load_baseline, load_baselines
from forcectl.check.baseline_update import format_value, rewrite_values
from forcectl.check.workflow import evaluate, lookup, select_baselines
from forcectl.errors import ForcectlError, SpecError
from tests.locations import TASKS

TASK = TASKS / "wipe_circle.yaml"


def write(tmp_path: Path, body: str, name: str = "b.yaml") -> Path:
    path = tmp_path / name
    path.write_text(f"task: {TASK}\n" + body)
    return path


@pytest.mark.parametrize(
    ("body", "line", "tokens"),
    [
        ("metrics:\n  phases.wipe.force.peak: {value: 3}\n", 3, ("needs a tolerance",)),
        ("metrics:\n  contact_peak: {abs: -1, value: 3}\n", 3, ("greater than or equal",)),
        ("metrics:\n  contact_peak: {}\n", 3, ("a tolerance", "a bound")),
        ("metrics:\n  contact_peak: {min: 4, max: 3}\n", 3, ("above max",)),
        ("metrics:\n  contact_peak: {max: true}\n", 3, ("valid number",)),
        ("metrics:\n  contact_peak: {max: 3, toleranse: 1}\n", 3, ("unknown key",)),
        ("metrics: {}\n", 2, ("at least 1",)),
        ("overrides: [phases.wipe.nope.x=1]\nmetrics:\n  contact_peak: {max: 5}\n", 2, ()),
        ("metrics:\n  compute_time_us.cycle.median: {max: 4000}\n", 3, ("never baselined",)),
        ("metrics:\n  checks.cycle_budget.worst: {max: 4000}\n", 3, ("never baselined",)),
        ("metrics:\n  phases.wiping.force.peak: {max: 5}\n", 3, ("home, approach, wipe",)),
        ("metrics:\n  identification.max_rel_error: {max: 0.05}\n", 3, ("identify_friction",)),
        ("identify_friction: {truth: nope.yaml}\nmetrics:\n  contact_peak: {max: 5}\n", 2, ()),
    ],
)
def test_bad_baselines_are_one_located_line(
    tmp_path: Path, body: str, line: int, tokens: tuple[str, ...]
) -> None:
    path = write(tmp_path, body)
    with pytest.raises(SpecError) as info:
        load_baseline(path)
    message = str(info.value)
    assert message.startswith(f"{path}:{line}: "), message
    assert "\n" not in message
    for token in tokens:
        assert token in message


def test_a_missing_task_is_named_at_its_line(tmp_path: Path) -> None:
    path = tmp_path / "b.yaml"
    path.write_text("# a comment\ntask: ../nowhere.yaml\nmetrics:\n  contact_peak: {max: 5}\n")
    with pytest.raises(SpecError, match=r"b\.yaml:2: task: task file .*nowhere\.yaml not found"):
        load_baseline(path)


def test_yaml_1_2_exponents_are_numbers(tmp_path: Path) -> None:
    """``1e-6`` is a string to PyYAML (YAML 1.1); a baseline reads it as the number."""
    baseline = load_baseline(write(tmp_path, "metrics:\n  contact_peak: {value: 3, abs: 1e-6}\n"))
    assert baseline.spec.metrics["contact_peak"].abs == 1e-6


def spec(**kw: float) -> MetricSpec:
    return MetricSpec.model_validate(kw)


@pytest.mark.parametrize(
    ("kw", "now", "ok"),
    [
        ({"value": 3.0, "abs": 0.01}, 3.01, True),
        ({"value": 3.0, "abs": 0.01}, 2.98, False),
        ({"value": 2.0, "rel": 0.05}, 2.1, True),  # 5 % of 2 = 0.1
        ({"value": 2.0, "rel": 0.05}, 2.11, False),
        ({"value": 2.0, "rel": 0.05, "abs": 0.01}, 2.11, True),  # 0.01 + 0.1
        ({"max": 0.0004}, 0.0004, True),  # bounds are inclusive
        ({"max": 0.0004}, 0.00041, False),
        ({"min": 0.0}, -1e-12, False),
        ({"value": 1.0, "abs": 0.5, "max": 1.2}, 1.3, False),  # both tests apply
    ],
)
def test_tolerances_and_bounds(kw: dict[str, float], now: float, ok: bool) -> None:
    passed, message = evaluate(spec(**kw), now)
    assert passed is ok
    assert (message == "") is ok


def test_a_failure_says_the_numbers() -> None:
    _, message = evaluate(spec(value=0.1, abs=0.01), 0.125)
    assert message == "now 0.125, stored 0.1: off by 0.025 > 0.01 allowed"


def test_lookup_suggests_the_nearest_metric() -> None:
    metrics = {"phases": {"wipe": {"force": {"error_rms": 0.1, "peak": 3.0}}}}
    assert lookup(metrics, "phases.wipe.force.peak") == 3.0
    with pytest.raises(ForcectlError, match=r"did you mean phases\.wipe\.force\.error_rms\?"):
        lookup(metrics, "phases.wipe.force.eror_rms")
    with pytest.raises(ForcectlError, match="a group of metrics, not one: error_rms, peak"):
        lookup(metrics, "phases.wipe.force")


@pytest.mark.parametrize(
    ("value", "allowed"), [(1.1956e-08, 1e-9), (0.1130612345, 0.0011), (3.0000001, 1e-6), (7, 0)]
)
def test_stored_values_read_back_as_numbers_close_enough(value: float, allowed: float) -> None:
    """PyYAML reads ``1e-08`` as a string: the text always has a mantissa with a dot; the
    rounding is below 1 % of the tolerance."""
    text = format_value(value, allowed)
    back = yaml.safe_load(f"v: {text}")["v"]
    assert isinstance(back, int | float) and not isinstance(back, bool)
    assert abs(back - value) <= 0.01 * allowed


BASELINE = """\
# header comment
task: {task}
metrics:
  # the steady error: comment above
  phases.wipe.force.steady_mean_abs_error: {{value: 1.0e-08, abs: 1.0e-06}}  # trailing
  phases.wipe.force.error_rms:
    value: 0.113   # why 1 %
    rel: 0.01
  contact_peak: {{abs: 1.0e-06}}
  phases.wipe.path_error_max_mm:
    abs: 1.0e-07   # no value yet
  limits.sd_min: {{min: 0}}
"""


def test_update_replaces_and_inserts_values_and_keeps_the_rest(tmp_path: Path) -> None:
    path = tmp_path / "b.yaml"
    path.write_text(BASELINE.format(task=TASK))
    rewrite_values(
        path,
        {
            "phases.wipe.force.steady_mean_abs_error": "2.0e-08",
            "phases.wipe.force.error_rms": "0.1131",
            "contact_peak": "3.0",
            "phases.wipe.path_error_max_mm": "2.9e-07",
        },
    )
    expected = (
        BASELINE.format(task=TASK)
        .replace("{value: 1.0e-08,", "{value: 2.0e-08,")
        .replace("value: 0.113   #", "value: 0.1131   #")
        .replace("contact_peak: {abs", "contact_peak: {value: 3.0, abs")
        .replace("    abs: 1.0e-07", "    value: 2.9e-07\n    abs: 1.0e-07")
    )
    assert path.read_text() == expected
    metrics = load_baseline(path).spec.metrics
    assert metrics["phases.wipe.path_error_max_mm"].value == 2.9e-07
    assert metrics["contact_peak"].value == 3.0


def test_default_false_is_skipped_unless_named(tmp_path: Path) -> None:
    """A folder gives its default set; a baseline marked ``default: false`` runs only when
    named (a long one kept out of every CI run)."""
    body = "metrics:\n  contact_peak: {max: 5}\n"
    quick = write(tmp_path, body, "quick.yaml")
    slow = write(tmp_path, "default: false\n" + body, "slow.yaml")
    chosen, skipped = select_baselines([tmp_path])
    assert [b.path for b in chosen] == [quick]
    assert [b.path for b in skipped] == [slow]
    chosen, skipped = select_baselines([slow])
    assert [b.path for b in chosen] == [slow] and not skipped
    quick.unlink()
    with pytest.raises(ForcectlError, match="every one found is 'default: false'"):
        select_baselines([tmp_path])


SWEEPS = TASKS.parent / "sweeps"


def sweep_baseline(tmp_path: Path, points: str, extra: str = "") -> Path:
    path = tmp_path / "s.yaml"
    path.write_text(f"sweep: {SWEEPS / 'delta1.yaml'}\n{extra}points:\n{points}")
    return path


def test_a_sweep_baseline_is_one_baseline_per_named_point(tmp_path: Path) -> None:
    """Each point runs the sweep's task with the sweep's fixed overrides, the point's axis
    value and the baseline's own overrides, in that order."""
    path = sweep_baseline(
        tmp_path,
        "  delta1-0.03:\n    contact_peak: {max: 5}\n  delta1-0.3:\n    contact_peak: {max: 6}\n",
        "overrides: [phases.wipe.path.circle.turns=0.05]\n",
    )
    a, b = load_baselines(path)
    assert (a.name, b.name) == ("s/delta1-0.03", "s/delta1-0.3")
    assert a.task.path.resolve() == TASK.resolve()
    assert a.overrides == (
        "phases.wipe.path.circle.turns=0.1",  # the sweep file's set:
        "scene.waviness={amplitude: 0.005, k: 2}",
        "phases.wipe.path.circle.turns=0.05",  # the baseline's overrides
        "phases.wipe.force.delta1=0.03",  # the point's axis value
    )
    assert b.metrics["contact_peak"].max == 6
    assert a.task.spec.phases[2].path.circle.turns == 0.05
    assert b.task.spec.phases[2].stack[3][0].delta1 == 0.3


@pytest.mark.parametrize(
    ("points", "extra", "line", "tokens"),
    [
        ("  delta1-0.3x:\n    contact_peak: {max: 5}\n", "", 3, ("no point", "delta1-0.3")),
        ("  delta1-0.3:\n    phases.wiping.peak: {max: 5}\n", "", 4, ("<phase> one of",)),
        ("  delta1-0.3: {}\n", "", 3, ("no metrics",)),
        ("  delta1-0.3:\n    contact_peak: {max: 5}\n", f"task: {TASK}\n", 1, ("exactly one",)),
    ],
)
def test_bad_sweep_baselines_are_one_located_line(
    tmp_path: Path, points: str, extra: str, line: int, tokens: tuple[str, ...]
) -> None:
    path = sweep_baseline(tmp_path, points, extra)
    with pytest.raises(SpecError) as info:
        load_baselines(path)
    message = str(info.value)
    assert "\n" not in message and f"{path}:" in message, message
    for token in tokens:
        assert token in message


def test_update_of_a_sweep_point_edits_only_that_point(tmp_path: Path) -> None:
    text = (
        f"sweep: {SWEEPS / 'delta1.yaml'}\npoints:\n"
        "  delta1-0.03:\n    contact_peak: {value: 3.0, abs: 0.01}\n"
        "  delta1-0.3:\n    contact_peak: {value: 3.0, abs: 0.01}\n"
    )
    path = tmp_path / "s.yaml"
    path.write_text(text)
    rewrite_values(path, {"contact_peak": "3.5"}, ("points", "delta1-0.3"))
    assert path.read_text() == text.replace(
        "  delta1-0.3:\n    contact_peak: {value: 3.0",
        "  delta1-0.3:\n    contact_peak: {value: 3.5",
    )
