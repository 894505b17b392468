"""The scaling study's generated stacks have the shape they are asked for."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.bench.stacks import generated_stack


@pytest.mark.parametrize(
    ("n", "levels", "rows"), [(15, 1, 30), (15, 7, 30), (29, 5, 58), (8, 10, 10)]
)
def test_shape_bounds_on_top_and_rows_shared_evenly(n: int, levels: int, rows: int):
    p = generated_stack(np.random.default_rng(0), n, levels, rows)
    assert p.n_variables == n
    assert len(p.levels) == levels + 1
    bounds = p.levels[0]
    assert (
        np.array_equal(bounds.A, np.eye(n))
        and (bounds.lower < 0).all()
        and (bounds.upper > 0).all()
    )
    sizes = [lv.n_rows for lv in p.levels[1:]]
    assert sum(sizes) == rows and max(sizes) - min(sizes) <= 1
    for level in p.levels[1:]:
        assert np.allclose(np.linalg.norm(level.A, axis=1), 1.0)
        assert np.isfinite(level.upper).all()  # every row bounded above; half equalities
        assert (np.isneginf(level.lower) | (level.lower == level.upper)).all()


def test_seeded_and_conflicting():
    a = generated_stack(np.random.default_rng(3), 15, 5, 30)
    b = generated_stack(np.random.default_rng(3), 15, 5, 30)
    assert all(np.array_equal(x.A, y.A) for x, y in zip(a.levels, b.levels, strict=True))
    # targets from points of norm ~3√n: x = 0 violates most task rows
    assert (a.residuals(np.zeros(15))[1:] > 0).all()


def test_bad_shape_is_refused_with_the_numbers():
    with pytest.raises(ValueError, match="0 levels"):
        generated_stack(np.random.default_rng(0), 15, 0, 30)
    with pytest.raises(ValueError, match="3 rows"):
        generated_stack(np.random.default_rng(0), 15, 5, 3)
