"""The back-and-forth segment (ch. 8): the path, and the planner's stops at its turns.

Expected values by hand: on pass i the tool is at start + d·u (i even) or start + d·(L − u)
(i odd), u = s − iL; G = ±d; the planner, stepped on an ideal double integrator, brings ṡ
to 0 at every turn (else G ṡ would jump where G reverses) and reports the path done only
at its end.
"""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.api import load
from forcectl.run.paths import BackAndForth, path_from_spec, stops
from forcectl.run.phase import enter_phase
from forcectl.spec.path import PathSpec
from tests.locations import TASKS

L = 0.05
PATH = {"frame": "surface", "back_and_forth": {"length": L, "passes": 3}}


def test_the_path_goes_there_and_back():
    start = np.array([0.0, 0.2, 0.3])
    path = path_from_spec(PathSpec.model_validate(PATH), start, np.zeros(3), np.array([1.0, 0, 0]))
    assert isinstance(path, BackAndForth)
    y = np.array([0.0, 1.0, 0.0])
    assert path.s_end == pytest.approx(3 * L)
    for s, expected in [
        (0.0, 0),
        (0.02, 0.02),
        (L, L),
        (L + 0.01, L - 0.01),
        (2 * L, 0.0),
        (2 * L + 0.03, 0.03),
        (3 * L, L),
    ]:
        np.testing.assert_allclose(path.g(s), start + expected * y, atol=1e-12)
    np.testing.assert_allclose(path.G(0.01), y)
    np.testing.assert_allclose(path.G(L + 0.01), -y)
    np.testing.assert_allclose(path.G(2 * L + 0.01), y)
    # G is the derivative of g, by central differences inside each pass
    for s in (0.01, L + 0.02, 2 * L + 0.04):
        h = 1e-6
        np.testing.assert_allclose((path.g(s + h) - path.g(s - h)) / (2 * h), path.G(s), atol=1e-6)
    assert stops(path) == pytest.approx((L, 2 * L, 3 * L))


def test_the_z_axis_and_a_single_pass():
    spec = PathSpec.model_validate({"back_and_forth": {"length": 0.1, "passes": 1, "axis": "z"}})
    path = path_from_spec(spec, np.zeros(3), np.zeros(3), np.array([1.0, 0, 0]))
    np.testing.assert_allclose(path.g(0.1), [0.0, 0.0, 0.1])
    assert stops(path) == pytest.approx((0.1,))


@pytest.mark.parametrize(
    "bad", [{"length": 0.0}, {"length": 0.1, "passes": 0}, {"length": 0.1, "axis": "x"}]
)
def test_bad_back_and_forth_specs_are_refused(bad):
    with pytest.raises(ValueError):
        PathSpec.model_validate({"back_and_forth": bad})


def test_the_planner_stops_at_every_turn_and_finishes_only_at_the_end():
    task = load(
        TASKS / "wipe_circle.yaml",
        [f"phases.wipe.path={PATH}", "phases.wipe.path_limits.sd_max=0.02"],
    )
    wipe = task.phases[2]
    q, qd = np.array(task.q0, dtype=float), np.zeros(len(task.q0))
    run = enter_phase(task, wipe, q, qd, 0.0)
    s, sd, trace = 0.0, 0.0, []
    for _ in range(5000):
        run.s, run.sd = s, sd
        step = run.plan(q, qd)
        # an ideal path integrator: take the planner's next state
        s, sd = float(step.position[0]), float(step.velocity[0])
        trace.append((s, sd, step.finished))
        if step.finished:
            break
    s_k = np.array([t[0] for t in trace])
    sd_k = np.array([t[1] for t in trace])
    assert trace[-1][2] and s_k[-1] == pytest.approx(3 * L, abs=1e-9)
    assert not any(t[2] for t in trace[:-1])
    assert np.all(sd_k >= -1e-12) and np.max(sd_k) == pytest.approx(0.02, rel=1e-6)
    for turn in (L, 2 * L):
        k = int(np.argmin(np.abs(s_k - turn)))
        assert s_k[k] == pytest.approx(turn, abs=1e-9) and abs(sd_k[k]) < 1e-9
