"""Compiled constraints' parameters: one named struct per kernel, read every cycle."""

from __future__ import annotations

import ast
import gc
import math
from pathlib import Path

import numpy as np
import pytest

import forcectl
from forcectl import _kernels
from forcectl.constraints.compiled import CompiledRows, load_inputs
from forcectl.constraints.force import ForceBounds, ForceReference
from forcectl.constraints.path_following import ClosedLoopIK, NormalPosition
from forcectl.constraints.path_limits import PathLimits
from forcectl.constraints.tracking import JointReference, PathTracking
from tests.constraints.ctxhelp import random_context
from tests.constraints.test_force import thesis_row

STUB = Path(forcectl.__file__).parent / "_kernels.pyi"
PARAMS = ["TrackingParams", "ForceParams", "PathLimitsParams", "ClikParams"]


def stub_fields(name: str) -> list[str]:
    """The annotated fields of class ``name`` in ``forcectl/_kernels.pyi``, in order."""
    tree = ast.parse(STUB.read_text())
    (cls,) = [n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == name]
    return [
        n.target.id
        for n in cls.body
        if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name)
    ]


def bound_fields(cls: type) -> list[str]:
    """The read-write attributes the binding defines (``def_rw``), in order."""
    return [n for n, v in vars(cls).items() if isinstance(v, property) and v.fset is not None]


@pytest.mark.parametrize("name", PARAMS)
def test_the_stub_names_the_bindings_fields(name: str) -> None:
    """The struct's fields as the binding defines them are the stub's, by name."""
    fields = bound_fields(getattr(_kernels, name))
    assert fields and fields == stub_fields(name)


@pytest.mark.parametrize("name", PARAMS)
def test_an_unset_field_is_nan_and_an_unknown_one_an_error(name: str) -> None:
    params = getattr(_kernels, name)()
    assert all(math.isnan(getattr(params, f)) for f in bound_fields(type(params)))
    with pytest.raises(AttributeError):
        params.reference = 1.0  # not a field of any struct


MAKERS = {  # made in each test: a struct alive at the interpreter's exit is a nanobind leak
    "force": lambda: ForceReference(3.0, 0.03, 0.004, 1000.0),
    "force_bounds": lambda: ForceBounds(1.0, 5.0, 0.03, 0.004, 1000.0),
    "clik": lambda: ClosedLoopIK(["y", "z", "rx"], 40.0, 30.0),
    "normal_position": lambda: NormalPosition(20.0, 10.0, 0.002),
    "path_limits": lambda: PathLimits(0.1, 0.5),
    "path_tracking": lambda: PathTracking(0.01, 1.0),
    "joint_reference": lambda: JointReference(0.04, 2.0),
}


@pytest.mark.parametrize("name", MAKERS)
def test_a_constraint_fills_every_field_of_its_struct(name: str) -> None:
    constraint = MAKERS[name]()
    assert isinstance(constraint, CompiledRows) and constraint.name == name
    params = constraint.params
    values = {f: getattr(params, f) for f in bound_fields(type(params))}
    assert not any(math.isnan(v) for v in values.values()), values


def _changed_rows(constraint: CompiledRows, change: dict[str, float]) -> None:
    """An entry added before ``change`` writes the rows of the changed constraint: those
    of a program built after it (``rows``), and different from the rows before."""
    ctx = random_context(np.random.default_rng(11))
    n = constraint.row_count(ctx)
    program = _kernels.RowProgram()
    constraint.add_to(program, 0, ctx)
    load_inputs(program, ctx)
    before = [np.zeros((n, ctx.n_u)), np.empty(n), np.empty(n)]
    program.run(*before)
    for name, value in change.items():
        setattr(constraint, name, value)
    after = [np.zeros((n, ctx.n_u)), np.empty(n), np.empty(n)]
    program.run(*after)
    fresh = constraint.rows(ctx)
    for got, want in zip(after, (fresh.A, fresh.lower, fresh.upper), strict=True):
        np.testing.assert_array_equal(got, want)
    assert any(not np.array_equal(b, a) for b, a in zip(before, after, strict=True))


@pytest.mark.parametrize(
    ("make", "change"),
    [
        (lambda: ForceReference(3.0, 0.03, 0.004, 1000.0), {"reference": 4.0}),
        (lambda: ForceReference(3.0, 0.03, 0.004, 1000.0), {"delta1": 0.05, "stiffness": 900}),
        (lambda: ForceBounds(1.0, 5.0, 0.03, 0.004, 1000.0), {"upper": 6.0, "lower": 2.0}),
        (lambda: ClosedLoopIK(["x", "y", "rz"]), {"kp": 20.0, "kd": 10.0}),
        (lambda: NormalPosition(depth=0.0), {"depth": 0.003}),
        (lambda: PathLimits(0.1, 0.5), {"sd_max": 0.02, "sdd_max": 0.1}),
        (lambda: PathTracking(0.01, 1.0), {"wp": 0.3, "wv": 2.0}),
        (lambda: JointReference(0.01, 1.0), {"wp": 0.3}),
    ],
    ids=["reference", "loop", "bounds", "gains", "depth", "path-limits", "path", "joints"],
)
def test_a_parameter_set_after_the_entry_reaches_the_next_rows(make, change) -> None:  # type: ignore[no-untyped-def]
    _changed_rows(make(), change)


def test_a_changed_reference_gives_the_thesis_row() -> None:
    """Against (4.18)–(4.19) typed in from the thesis, with the new f_ref."""
    ctx = random_context(np.random.default_rng(12))
    force = ForceReference(3.0, 0.03, 0.004, 1000.0)
    program = _kernels.RowProgram()
    force.add_to(program, 0, ctx)
    load_inputs(program, ctx)
    force.reference = 4.5
    A, lo, hi = np.zeros((1, ctx.n_u)), np.empty(1), np.empty(1)
    program.run(A, lo, hi)
    A_thesis, b = thesis_row(ctx, 4.5, 0.03, 0.004, 1000.0)
    np.testing.assert_allclose(A[0, : ctx.n_joints], A_thesis, rtol=1e-13)
    assert lo[0] == hi[0] == pytest.approx(b, rel=1e-12, abs=1e-12)
    assert (force.params.lower, force.params.upper) == (4.5, 4.5)


@pytest.mark.parametrize(
    ("make", "name", "value", "message"),
    [
        (lambda: ForceReference(3.0, 0.03, 0.004, 1e3), "reference", math.nan, "reference must"),
        (lambda: ForceReference(3.0, 0.03, 0.004, 1e3), "delta1", 0.0, "ForceReference: delta1 "),
        (lambda: ForceBounds(1.0, 5.0, 0.03, 0.004, 1e3), "lower", 6.0, "lower = 6.0 N is greater"),
        (lambda: ForceBounds(1.0, 5.0, 0.03, 0.004, 1e3), "upper", math.inf, "upper must be fin"),
        (
            lambda: ClosedLoopIK(["x"]),
            "kd",
            -1.0,
            "ClosedLoopIK: kd must be finite and positive, got -1.0",
        ),
        (
            lambda: PathLimits(0.1, 0.5),
            "sd_max",
            math.nan,
            "PathLimits: sd_max must be finite and positive",
        ),
        (lambda: PathLimits(0.1, 0.5), "sd_max", math.inf, "sd_max must be finite and positive"),
        (
            lambda: PathTracking(0.01, 1.0),
            "wv",
            0.0,
            "PathTracking: wv must be finite and positive, got 0",
        ),
    ],
)
def test_a_bad_value_is_refused_and_the_old_one_kept(make, name, value, message) -> None:  # type: ignore[no-untyped-def]
    constraint = make()
    old = getattr(constraint, name)
    with pytest.raises(ValueError, match=message):
        setattr(constraint, name, value)
    assert getattr(constraint, name) == old


def test_the_cliks_rows_are_fixed() -> None:
    """They set the size of its block: not changed in place, not replaced."""
    clik = ClosedLoopIK(["y", "z"])
    with pytest.raises(AttributeError):
        clik.index = np.array([0, 1, 2])  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        clik.index[0] = 0


def test_the_program_keeps_its_entries_params_alive() -> None:
    """An entry reads its struct every run: dropping the Python name of it is safe."""
    ctx = random_context(np.random.default_rng(13))
    program = _kernels.RowProgram()
    limits = _kernels.PathLimitsParams()
    limits.sd_max, limits.sdd_max = 0.1, 0.5
    program.add_path_limits(0, limits)
    del limits
    gc.collect()
    load_inputs(program, ctx)
    A, lo, hi = np.zeros((1, ctx.n_u)), np.empty(1), np.empty(1)
    program.run(A, lo, hi)
    expected = PathLimits(0.1, 0.5).rows(ctx)
    assert (lo[0], hi[0]) == (expected.lower[0], expected.upper[0])
