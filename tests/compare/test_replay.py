"""Open-loop replay: lexicographic agreement with the reference, computed by hand."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.compare.replay import NOT_COMPARED, REFERENCE, replay, summarise
from forcectl.compare.solvers import replay_stage
from forcectl.solvers import HierarchicalProblem, Level, get_solver


def _trade_off() -> HierarchicalProblem:
    """Level 1 wants x = 1, level 2 wants x = 0, on one variable.

    Strict priority: x = 1, residuals (0, 0, 1). A weighted QP with weights (ratio, 1) on
    levels 1 and 2 minimises ratio·(x − 1)² + x²: x = ratio / (ratio + 1), so level 1 is
    left with 1 / (ratio + 1) — the first level where it leaves the hierarchy.
    """
    free = Level(np.ones((1, 1)), [-10.0], [10.0], "bounds")
    one = Level(np.ones((1, 1)), [1.0], [1.0], "x=1")
    zero = Level(np.ones((1, 1)), [0.0], [0.0], "x=0")
    return HierarchicalProblem([free, one, zero])


def test_the_reference_agrees_with_itself_and_weighted_deviates_at_level_one():
    stacks = replay([("p", _trade_off())] * 3, [REFERENCE, "weighted"])
    assert len(stacks) == 1 and stacks[0].problems == 3
    ref = stacks[0].backends[REFERENCE]
    assert ref.first_deviation == [-1, -1, -1]
    weighted = stacks[0].backends["weighted"]
    assert weighted.first_deviation == [1, 1, 1]
    assert weighted.worse == [True, True, True]  # its level-1 residual is the larger
    ratio = get_solver("weighted").ratio  # the weighted backend's default
    expected = 1.0 / (ratio + 1.0)
    for excess in weighted.excess:
        assert excess[0] == pytest.approx(0.0, abs=1e-9)
        assert excess[1] == pytest.approx(expected, rel=1e-3)
        assert np.isnan(excess[2])  # below the first deviation: not comparable
    assert max(weighted.u_diff) == pytest.approx(expected, rel=1e-3)
    summary = summarise(stacks)
    assert summary["backends"][REFERENCE]["agree"] == 3
    assert summary["backends"]["weighted"]["agree"] == 0
    assert summary["backends"]["weighted"]["worse"] == 3
    assert summary["backends"]["weighted"]["better"] == 0
    level = summary["phases"][0]["backends"]["weighted"]["levels"][1]
    assert level["level"] == "x=1" and level["first_deviation"] == 3
    assert level["first_worse"] == 3 and level["first_better"] == 0


def test_a_backend_better_than_the_reference_is_counted_as_better(monkeypatch):
    """Fault injection: a reference that answers x = 0.5 (not optimal for level 1) makes
    the strict DAQP answer x = 1 *better* at level 1 — the sign the comparison must keep."""
    import forcectl.compare.replay as replay_module

    real = replay_module.get_solver

    class HalfWay:
        name = REFERENCE

        def solve(self, problem, warm_start=None):
            sol = real(REFERENCE).solve(problem)
            x = np.full(problem.n_variables, 0.5)
            return type(sol)(x, sol.status, problem.residuals(x), sol.solve_time)

    monkeypatch.setattr(
        replay_module, "get_solver", lambda name: HalfWay() if name == REFERENCE else real(name)
    )
    stacks = replay([("p", _trade_off())], [REFERENCE, "hqp-daqp"])
    daqp = stacks[0].backends["hqp-daqp"]
    assert daqp.first_deviation == [1] and daqp.worse == [False]
    assert summarise(stacks)["backends"]["hqp-daqp"]["better"] == 1


def test_phases_are_kept_apart_and_times_recorded():
    p = _trade_off()
    q = HierarchicalProblem([Level(np.eye(2), [1.0, 2.0], [1.0, 2.0], "eq")])
    stacks = replay([("a", p), ("b", q), ("a", p)], [REFERENCE, "hqp-daqp"])
    assert [(s.phase, s.problems) for s in stacks] == [("a", 2), ("b", 1)]
    assert stacks[1].level_names == ["eq"]
    for s in stacks:
        for r in s.backends.values():
            assert all(t > 0 for t in r.times)
            assert NOT_COMPARED not in r.first_deviation
    assert summarise(stacks)["problems"] == 3


def test_the_replay_reports_each_backends_solve_time_so_far() -> None:
    """The progress gets, after every problem, each backend's summed solve time: the
    sum of the times it recorded (what the progress line names the slowest by)."""
    seen: list[tuple[int, int, dict[str, float]]] = []
    stacks = replay(
        [("p", _trade_off())] * 3,
        [REFERENCE, "weighted"],
        lambda done, total, spent: seen.append((done, total, dict(spent))),
    )
    assert [(d, t) for d, t, _ in seen] == [(1, 3), (2, 3), (3, 3)]
    for name, r in stacks[0].backends.items():
        assert seen[-1][2][name] == pytest.approx(sum(r.times), rel=1e-12)
    assert replay_stage(seen[-1][2]).startswith("replay (")
    assert replay_stage({"a": 0.0}) == "replay"
