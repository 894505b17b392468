"""Path abscissa limits 0 ≤ ṡ[k+1] ≤ ṡ_max, |s̈| ≤ s̈_max (4.59–4.60, 4.67–4.70)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from forcectl.constraints.base import ContextError, CycleContext
from forcectl.constraints.path_limits import PathLimits
from tests.constraints.ctxhelp import TS, random_context


def with_sd(ctx: CycleContext, sd: float) -> CycleContext:
    assert ctx.path is not None
    return replace(ctx, path=replace(ctx.path, sd=sd))


def test_row_selects_the_path_acceleration() -> None:
    ctx = random_context(np.random.default_rng(1), n=5)
    rows = PathLimits(0.1, 0.5).rows(ctx)
    np.testing.assert_array_equal(rows.A, [[0, 0, 0, 0, 0, 1.0]])


@pytest.mark.parametrize("sd", [0.0, 0.0005, 0.03, 0.0995, 0.1])
def test_bounds_are_4_67_4_68_combined_by_4_70(sd: float) -> None:
    sd_max, sdd_max = 0.1, 0.5
    rows = PathLimits(sd_max, sdd_max).rows(with_sd(random_context(np.random.default_rng(2)), sd))
    lb3, ub3 = -sd / TS, (sd_max - sd) / TS  # (4.67)
    lb4, ub4 = -sdd_max, sdd_max  # (4.68)
    assert rows.lower[0] == pytest.approx(max(lb3, lb4), rel=1e-12, abs=1e-12)
    assert rows.upper[0] == pytest.approx(min(ub3, ub4), rel=1e-12, abs=1e-12)
    for sdd in (rows.lower[0], rows.upper[0]):  # (4.59)–(4.60) hold at both ends
        assert -1e-12 <= sd + TS * sdd <= sd_max + 1e-12
        assert abs(sdd) <= sdd_max + 1e-12


def test_above_the_limit_brakes_fully() -> None:
    rows = PathLimits(0.1, 0.5).rows(with_sd(random_context(np.random.default_rng(3)), 0.2))
    assert rows.lower[0] == rows.upper[0] == -0.5


def test_moving_backwards_accelerates_forwards() -> None:
    """ṡ < −Ts s̈_max (possible when a higher level overrides this one): the admissible s̈
    nearest to [−ṡ/Ts, (ṡ_max − ṡ)/Ts] is +s̈_max, as JointLimits does for joints."""
    rows = PathLimits(0.1, 0.5).rows(with_sd(random_context(np.random.default_rng(4)), -0.05))
    assert rows.lower[0] == rows.upper[0] == 0.5


def test_needs_a_path() -> None:
    with pytest.raises(ContextError, match="path_limits"):
        PathLimits(0.1, 0.5).rows(random_context(np.random.default_rng(5), n_paths=0))


@pytest.mark.parametrize(("sd", "sdd"), [(0.0, 0.5), (0.1, 0.0), (-1.0, 0.5)])
def test_arguments_must_be_positive(sd: float, sdd: float) -> None:
    with pytest.raises(ValueError) as err:
        PathLimits(sd, sdd)
    message = str(err.value)
    assert "PathLimits" in message and str(sd) in message and str(sdd) in message
