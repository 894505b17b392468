"""Dynamic path-speed limit (8.1–8.8): the row, the force filter, the error rate, the compiler."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from forcectl.api import load
from forcectl.constraints.dynamic_velocity_limit import DynamicVelocityLimit
from forcectl.errors import SpecError
from tests.constraints.ctxhelp import TS, random_context
from tests.locations import TASKS

# the thesis' values (8.9–8.13): ṡ_max 0.1 rad/s, s̈_max 0.5 rad/s², δs 0.2 s, α 2.5, λ 0.01
SD_MAX, SDD_MAX, DELTA_S, ALPHA, LAM = 0.1, 0.5, 0.2, 2.5, 0.01
F_REF = 3.0


def limit(lam: float = LAM) -> DynamicVelocityLimit:
    return DynamicVelocityLimit(F_REF, SD_MAX, DELTA_S, ALPHA, lam)


def test_the_row_is_8_5_to_8_7_on_the_path_acceleration() -> None:
    """First cycle: the filter starts at the measurement and the rate is zero, so
    b = ṡ_max − ṡ − α ṡ_max/f_ref |f_ref − f| and A selects s̈ with weight δs (8.6)."""
    ctx = random_context(np.random.default_rng(4), n=5)
    assert ctx.path is not None
    rows = limit().rows(ctx)
    np.testing.assert_array_equal(rows.A, [[0, 0, 0, 0, 0, DELTA_S]])
    assert rows.lower[0] == -np.inf
    expected = SD_MAX - ctx.path.sd - ALPHA * SD_MAX / F_REF * abs(F_REF - ctx.force)
    assert rows.upper[0] == pytest.approx(expected, rel=1e-12)


def test_no_force_error_leaves_the_plain_speed_limit() -> None:
    """|e| = 0 twice in a row: the rate is zero and the bound is the Grönwall form of
    ṡ <= ṡ_max alone, δs s̈ <= ṡ_max − ṡ."""
    ctx = random_context(np.random.default_rng(5), force=F_REF)
    assert ctx.path is not None
    c = limit()
    c.rows(ctx)
    rows = c.rows(ctx)
    assert rows.upper[0] == pytest.approx(SD_MAX - ctx.path.sd, rel=1e-12)


def test_filter_and_error_rate_over_cycles() -> None:
    """(8.8) written out by hand over three measurements, and d|e|/dt by backward difference."""
    ctx = random_context(np.random.default_rng(6))
    assert ctx.path is not None
    c = limit(lam=0.5)
    forces = [1.0, 2.0, 5.0]
    f_filt = None
    prev = None
    for f in forces:
        f_filt = f if f_filt is None else 0.5 * f_filt + 0.5 * f
        e = abs(F_REF - f_filt)
        rate = 0.0 if prev is None else (e - prev) / TS
        prev = e
        rows = c.rows(replace(ctx, force=f))
        b = SD_MAX - ctx.path.sd - ALPHA * SD_MAX / F_REF * (e + DELTA_S * rate)
        assert rows.upper[0] == pytest.approx(b, rel=1e-12)
    assert c.f_filtered == pytest.approx(0.5 * (0.5 * 1.0 + 0.5 * 2.0) + 0.5 * 5.0)


def test_reset_forgets_the_filter() -> None:
    ctx = random_context(np.random.default_rng(7))
    c = limit()
    first = c.rows(replace(ctx, force=0.0)).upper[0]
    c.rows(replace(ctx, force=6.0))
    c.reset()
    assert c.rows(replace(ctx, force=0.0)).upper[0] == first


@pytest.mark.parametrize(
    ("arg", "value"), [("alpha", 0.0), ("sd_max", -1.0), ("delta_s", 0.0), ("filter", 1.5)]
)
def test_bad_arguments_are_named(arg: str, value: float) -> None:
    kwargs = dict(f_ref=F_REF, sd_max=SD_MAX, delta_s=DELTA_S, alpha=ALPHA, filter=LAM)
    kwargs[arg] = value
    with pytest.raises(ValueError, match=f"DynamicVelocityLimit: {arg}"):
        DynamicVelocityLimit(**kwargs)


WIPE_DVL = "phases.wipe.stack.4=[{dynamic_velocity_limit: {}}, {path_tracking: {}}]"


def test_compiled_with_the_phases_reference_and_path_limits() -> None:
    """The defaults come from the phase: f_ref of 'force' above, δs = ṡ_max/s̈_max (8.4)."""
    task = load(TASKS / "wipe_circle.yaml", [WIPE_DVL])
    wipe = next(p for p in task.phases if p.name == "wipe")
    (c,) = [c for c in wipe.constraints if isinstance(c, DynamicVelocityLimit)]
    limits = task.task.spec.phases[wipe.index].stack[2][0]
    assert c.f_ref == wipe.force_target.reference == 3.0
    assert c.sd_max == limits.sd_max
    assert c.delta_s == pytest.approx(limits.sd_max / limits.sdd_max)


def test_without_a_force_reference_above_it_is_a_located_error() -> None:
    with pytest.raises(SpecError, match=r"stack\[0\]\[1\].*needs a force reference") as err:
        load(
            TASKS / "wipe_circle.yaml",
            ["phases.wipe.stack.0=[joint_limits, dynamic_velocity_limit]"],
        )
    assert "wipe_circle.yaml:" in str(err.value)
