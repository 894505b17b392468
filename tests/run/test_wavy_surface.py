"""A wavy surface (5.24–5.25) through a whole run: the same surface in every phase.

The true force the log keeps is recomputed here from the tool's logged position alone,
with the height field written out from (5.24): K_amb (x + A cos(kθ) sin θ) about the first
circle's centre, in the home move, the approach, the wipe and the retract alike.
"""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.api import load, run, shipped_task

A, K_WAVES, RADIUS, K_AMB, UPPER = 0.005, 2, 0.05, 1000.0, 5.0
"""The issue's wavy wipe: tasks/wipe_circle.yaml's circle (radius 5 cm, bounds 1–5 N)."""


@pytest.fixture(scope="module")
def wavy(tmp_path_factory: pytest.TempPathFactory):
    task = load(
        shipped_task("wipe_circle"),
        [
            f"scene.waviness={{amplitude: {A}, k: {K_WAVES}}}",
            "phases.wipe.path.circle.turns=0.25",
        ],
    )
    return run(task, results=tmp_path_factory.mktemp("wavy"))


def test_the_true_force_is_the_height_field_in_every_phase(wavy) -> None:
    log = wavy.log
    p = log.matrix("/tool", "position")  # surface frame: x the normal
    true = log.column("/force", "true")
    phases = log.strings("/force", "phase")
    assert len(p) == len(true)
    dy, dz = p[:, 1] + RADIUS, p[:, 2]  # about the wave centre (−r, 0)
    theta = np.arctan2(dz, dy)
    height = A * np.cos(K_WAVES * theta) * np.sin(theta)  # (5.24)
    depth = p[:, 0] + height
    plate = load(shipped_task("wipe_circle")).task.spec.scene.surface  # extent, thickness
    on = (np.abs(p[:, 1]) <= plate.extent) & (np.abs(p[:, 2]) <= plate.extent)
    on &= (depth >= 0.0) & (depth <= plate.thickness)  # the finite plate (5.6)
    expected = np.where(on, K_AMB * depth, 0.0)  # (5.25)
    np.testing.assert_allclose(true, expected, atol=1e-9)
    touched = {ph for ph, f in zip(phases, true, strict=True) if f > 0.0}
    assert {"wipe", "retract"} <= touched


def test_no_phase_presses_harder_than_the_wipe_allows(wavy) -> None:
    """The retract starts where the wipe ended, inside the wipe's bounds, and only lifts
    the tool: its force never exceeds the wipe's upper bound (it reached 8 N when the
    waves were a function of the wipe's path abscissa)."""
    summary = wavy.metrics
    assert summary["contact_peak"] <= UPPER
    retract = summary["phases"]["retract"]
    assert 0.0 < retract["force_peak"] <= UPPER
