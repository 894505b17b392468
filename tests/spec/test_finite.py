"""Every number a task, robot, sweep or baseline file gives is finite unless its field
says it takes NaN or infinity (none does today): ``.nan`` and ``.inf`` are a located
exit 2, not a run that crashes in the planner or stalls with zero force."""

from __future__ import annotations

import typing
from collections.abc import Iterator

import pytest

import forcectl.check.baseline
import forcectl.series.spec
import forcectl.spec.robot
import forcectl.spec.task  # noqa: F401  (imports register every constraint and disturbance)
from forcectl.errors import SpecError
from forcectl.spec.base import Strict
from forcectl.spec.load import load_task
from tests.locations import TASKS

ALLOWED: set[tuple[str, str]] = set()
"""(model, field) pairs that take NaN or inf on purpose: a new one is added here, knowingly."""


def models() -> Iterator[type[Strict]]:
    stack, seen = [Strict], set()
    while stack:
        for sub in stack.pop().__subclasses__():
            if sub not in seen:
                seen.add(sub)
                stack.append(sub)
                yield sub


def allows_non_finite(annotation: object) -> bool:
    """Whether a field's type, at any depth (Annotated, unions, tuples), says
    ``allow_inf_nan=True``."""
    if typing.get_origin(annotation) is typing.Annotated:
        _, *meta = typing.get_args(annotation)
        if any(getattr(m, "allow_inf_nan", None) is True for m in meta):
            return True
    return any(allows_non_finite(arg) for arg in typing.get_args(annotation))


def test_every_spec_model_refuses_non_finite_numbers() -> None:
    found = list(models())
    assert len(found) > 30  # the task's, the constraints', the sweep's, the baseline's
    for model in found:
        assert model.model_config.get("allow_inf_nan") is False, model.__name__
        for name, field in model.model_fields.items():
            said = any(getattr(m, "allow_inf_nan", None) is True for m in field.metadata)
            if said or allows_non_finite(field.annotation):
                assert (model.__name__, name) in ALLOWED, f"{model.__name__}.{name}"


@pytest.mark.parametrize(
    ("assignment", "where"),
    [
        ("phases.retract.path.segment.by=[-0.05, .nan, 0]", "phases[3].path.segment.by[1]"),
        ("phases.retract.path.segment.by=[-0.05, .inf, 0]", "phases[3].path.segment.by[1]"),
        ("phases.approach.path.segment.to=[.nan, 0, 0]", "phases[1].path.segment.to[0]"),
        ("scene.waviness={amplitude: .nan, k: 2}", "scene.waviness.amplitude"),
        ("phases.wipe.force.reference=-.inf", "phases[2].stack[3][0].force.reference"),
    ],
)
def test_a_non_finite_number_is_a_located_error(assignment: str, where: str) -> None:
    with pytest.raises(SpecError) as info:
        load_task(TASKS / "wipe_circle.yaml", [assignment])
    assert f": {where}: Input should be a finite number" in str(info.value)
