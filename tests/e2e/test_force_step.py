"""Checked against the simulator: on a flat surface, a run's force step response is the
prediction of (4.29), with the poles of (4.27).

The task is wipe_circle.yaml's home and approach, then three force phases on the flat
surface with the wipe phase's stack and a path speed limit of 0.001 rad/s (the tool moves
~50 µm/s along the circle): ``press`` at 3 N for 1 s, ``step`` at 5 N for 1 s (the step of
the issue), ``nudge`` at 5.2 N for 1 s (a step small enough for the arm to follow
linearly). The force bounds are widened to 1–8 N so that the bounds row (level 2) never
binds: what is compared is the reference row's loop. δ1 = 0.03 s, δ2 = Ts = 4 ms,
K = K_amb = 1000 N/m: G = 7.5, R = 1, poles 0.876 and −0.076.

What the simulator has and (4.24)–(4.25) do not:
- the joint limits (level 1), among them the acceleration bound (4.47). A 2 N step asks at
  the first cycle for ε̈ = ΔF/(K δ1 δ2) = 16.7 m/s² along the normal; the Baxter arm's
  joints (3 and 8 rad/s²) cannot give it, and for the first six cycles some joints sit at
  their bound. The 3 → 5 N response is then slower than F's: up to 0.33 N (17 % of the
  step) below 3 + 2 F at sample 3. Once the bound lets go, the loop is linear again:
  the rest of the response is a free response of (4.27), checked below, but of its
  dominant pole only (the saturated start leaves almost nothing, ~1e-5, of the fast mode,
  which a fit cannot then see). The 0.2 N nudge (1.7 m/s²) stays inside every bound.
- the arm's nonlinear kinematics: q̈ is held for a cycle, not ε̈, so the tool moves by
  Ts³/6 · O(J̇ q̈) more than the double integrator of (4.24) says; with |J̇| ~ |q̇|·1 m this is
  ≲ 5e-10 m a cycle for the nudge (|q̇| ≲ 0.013 rad/s, |q̈| ≲ 3.3 rad/s²), some 5e-6 N over
  the ~10 cycles of the transient: 2.5e-5 of the 0.2 N step. It grows with the square of
  the step (q̇ and q̈ both scale with it; measured 2.5e-9 N for a 0.05 N step, 3.5e-8 N for
  0.2 N). Tolerance: 1e-4 of the step.
- the path tracking and the tangential motion: the clik rows (y, z, rx, ry, rz) leave the
  normal to the force rows, and on a flat surface the slow tangential motion changes no
  penetration; the solver's tolerance shows as a 1.4e-9 N static offset.
- the timing: the cycle that switches phase records nothing and does not step the plant,
  so the first sample of a phase is the force the previous phase left (F(z) is strictly
  proper: y[0] = 0) and sample j of the phase is y[j], with no offset; the clock counts
  plant steps, so the time stamps agree (``test_record_times_...``; it used to run one Ts
  ahead after every switch).

Measured (Baxter, ProxSuite): nudge max |f − (5 + 0.2 F)| = 3.5e-8 N, fitted poles
0.8760952, −0.0760922 (predicted 0.8760952, −0.0760952); 3 → 5 N: after the six saturated
cycles the (4.27) recursion holds to 1.3e-6 N and the fitted dominant pole is 0.8760948.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import yaml

from forcectl.api import load, run
from forcectl.stability.force_loop import LoopAnalysis
from tests.clirun import forcectl
from tests.locations import TASKS

pytestmark = pytest.mark.slow

G, R = 7.5, 1.0
"""δ1/Ts = 0.03/0.004 and K/K_amb of the force rows below."""
SPEED = 0.001
"""Path speed limit [rad/s]: the circle of 5 cm moves the tool ≤ 50 µm/s tangentially."""
STEPS = (("press", 3.0, 1.0), ("step", 5.0, 1.0), ("nudge", 5.2, 1.0))
"""(phase, force reference [N], duration [s])."""
REL = 1e-4
"""Tolerance relative to the step: the kinematics estimate of the module docstring ×4."""


def force_phase(name: str, reference: float, duration: float) -> dict:
    """The wipe phase of wipe_circle.yaml with another reference, a slow path and a time."""
    return {
        "name": name,
        "path": {"frame": "surface", "circle": {"radius": 0.05, "turns": 1}},
        "stack": [
            ["joint_limits"],
            [
                {"force_bounds": {"lower": 1, "upper": 8, "delta1": 0.03}},
                {"clik": {"rows": ["y", "z", "rx", "ry", "rz"]}},
            ],
            [{"path_limits": {"sd_max": SPEED, "sdd_max": 0.5}}],
            [{"force": {"reference": reference, "delta1": 0.03}}],
            [{"path_tracking": {"qp": 0.01, "qv": 1}}],
            ["min_joint_velocity"],
        ],
        "until": {"time": duration},
    }


def write_task(directory: Path) -> Path:
    source = TASKS / "wipe_circle.yaml"
    spec = yaml.safe_load(source.read_text())
    spec["robot"] = str((source.parent / spec["robot"]).resolve())  # relative to the file
    phases = {p["name"]: p for p in spec["phases"]}
    spec["phases"] = [phases["home"], phases["approach"], *(force_phase(*s) for s in STEPS)]
    path = directory / "force_step.yaml"
    path.write_text(yaml.safe_dump(spec, sort_keys=False))
    return path


@dataclass
class Phase:
    """The samples of one force phase: force [N], time [s], and whether some joint's q̈ was
    at its acceleration bound in that cycle; ``before`` is the previous phase's reference."""

    reference: float
    before: float | None
    force: np.ndarray
    t: np.ndarray
    at_bound: np.ndarray

    @property
    def size(self) -> float:
        assert self.before is not None
        return self.reference - self.before


@pytest.fixture(scope="module")
def phases(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Phase]:
    directory = tmp_path_factory.mktemp("force_step")
    result = run(load(write_task(directory)), results=directory / "results")
    assert result.outcome.status == "completed", result.outcome.message
    log = result.log
    force = log.column("/force", "measured")
    t = log.column("/force", "t")
    names = np.array(log.strings("/force", "phase"))
    qdd = log.matrix("/joint_state", "acceleration")
    assert np.array_equal(np.array(log.strings("/joint_state", "phase")), names)
    acc_max = np.array(json.loads(log.metadata["robot"]["limits"])["acceleration"])
    at_bound = np.any(np.abs(qdd) >= acc_max * (1 - 1e-9), axis=1)
    out = {}
    before = None
    for name, reference, _ in STEPS:
        mask = names == name
        out[name] = Phase(reference, before, force[mask], t[mask], at_bound[mask])
        before = reference
    return out


def fit_poles(e: np.ndarray) -> np.ndarray:
    """Least squares for e[k+2] + a1 e[k+1] + a0 e[k] = 0 (a constant input), then roots."""
    a = np.linalg.lstsq(np.column_stack([e[1:-1], e[:-2]]), -e[2:], rcond=None)[0]
    return np.sort(np.roots([1.0, *a]).real)[::-1]


PREDICTED = LoopAnalysis.of(G, R)
POLES = np.sort(PREDICTED.poles.real)[::-1]
A1, A0 = np.poly(POLES)[1:]


def test_the_task_validates_with_a_force_loop_line_per_constraint(tmp_path: Path) -> None:
    proc = forcectl("validate", str(write_task(tmp_path)))
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[-1].endswith("ok (5 phases: home, approach, press, step, nudge)")
    loop_lines = [line for line in lines if line.startswith("force loop ")]
    assert len(loop_lines) == 2 * len(STEPS)  # force_bounds and force in each
    assert all("G = 7.5, R = 1:" in line for line in loop_lines)


def test_press_settles_at_3_n_and_each_phase_starts_from_the_previous_force(
    phases: dict[str, Phase],
) -> None:
    """The first sample of a phase is the force the previous one left: the switching cycle
    does not step the plant, and the new reference has not acted yet (y[0] = 0)."""
    np.testing.assert_allclose(phases["press"].force[-50:], 3.0, rtol=0, atol=1e-8)
    for name in ("step", "nudge"):
        s = phases[name]
        assert s.force[0] == pytest.approx(s.before, abs=1e-8), name
        np.testing.assert_allclose(s.force[-20:], s.reference, rtol=0, atol=1e-8)  # F(1) = 1


def test_small_step_is_f_sample_by_sample_with_the_predicted_poles(
    phases: dict[str, Phase],
) -> None:
    """5 → 5.2 N: no joint at its acceleration bound, and f[j] = 5 + 0.2 y[j] (y F's unit
    step response) to 1e-4 of the step over the whole phase, and the poles fitted from the
    error match to 1e-4. That is loose against the data (a pole off by δp moves the
    response by up to max_k k p^k ≈ 2.8 δp of the step, so 1e-4 of the step would already
    pin it to ~4e-5) yet tight against what could be wrong: a cycle of extra delay or
    δ2 ≠ Ts moves the poles by 1e-2 or more. One sample of offset misses by over 5 %."""
    s = phases["nudge"]
    assert not np.any(s.at_bound)
    y = PREDICTED.step_response(s.force.size)
    predicted = s.before + s.size * y
    assert np.max(np.abs(s.force - predicted)) <= REL * abs(s.size)
    late = s.before + s.size * np.concatenate([[0.0], y[:-1]])
    assert np.max(np.abs(s.force - late)) > 0.05 * abs(s.size)
    np.testing.assert_allclose(fit_poles(s.force[:60] - s.reference), POLES, atol=1e-4)


def test_2_n_step_is_acceleration_bound_then_follows_the_dominant_pole(
    phases: dict[str, Phase],
) -> None:
    """3 → 5 N: the first cycles ask for more than the joints' acceleration bounds, so the
    force lags 3 + 2 F; from the first cycle off the bound the error obeys (4.27)'s
    recursion to 1e-4 of the step, the gap to 3 + 2 F decays at the dominant pole, and the
    fit finds that pole to 1e-4. (The fast pole is not asserted: see the module docstring.)
    """
    s = phases["step"]
    bound = np.nonzero(s.at_bound)[0]
    assert bound.size > 0 and bound[0] == 0
    free = int(bound[-1]) + 1
    assert np.array_equal(bound, np.arange(free)) and free <= 10
    predicted = s.before + s.size * PREDICTED.step_response(s.force.size)
    gap = s.force - predicted
    assert np.all(gap <= REL * s.size)  # slower, never ahead
    assert np.min(gap) < -0.1 * s.size  # F alone does not describe these cycles

    e = s.force - s.reference
    residual = e[free + 2 :] + A1 * e[free + 1 : -1] + A0 * e[free:-2]
    assert np.max(np.abs(residual)) <= REL * s.size
    window = slice(free + 5, free + 60)  # the fast pole (0.076^5 ≈ 3e-6) gone
    ratios = gap[window][1:] / gap[window][:-1]
    np.testing.assert_allclose(ratios, POLES[0], atol=1e-4)
    assert fit_poles(e[free : free + 60])[0] == pytest.approx(POLES[0], abs=1e-4)


def test_record_times_advance_one_cycle_per_sample(phases: dict[str, Phase]) -> None:
    """Every force sample is one plant step after the previous one, across the switches."""
    t = np.concatenate([phases[name].t for name, _, _ in STEPS])
    np.testing.assert_allclose(np.diff(t), 0.004, atol=1e-9)
