"""The tool–surface contact in the engine, calibrated to the thesis' spring (5.6).

MuJoCo's contacts are soft constraints. With a flat impedance ``solimp = (d, d, …)`` and
the "direct" negative ``solref = (−k, −b)``, a frictionless contact's normal force is

    f = (k · p + b · ṗ + d · p̈) / ((1 − d) w)

for a penetration p [m] and its rates ṗ, p̈ (from ``aref = −b ṙ − k r`` of the
constraint's distance r = −p, both scaled by MuJoCo's 1/d for a direct solref), where ``w`` is the
contact's inverse weight at the model's reference posture (the sum of its two bodies'
``body_invweight0``, fixed when the model compiles). So ``k = K_amb (1 − d) w`` gives the
spring f = K_amb p at rest whatever the posture, ``b = B (1 − d) w`` a damper of B
[N·s/m], and the contact behaves as if a mass d / ((1 − d) w) sat on the surface: keep
``d`` small (MuJoCo's default 0.9–0.95 moved the force by 13 N under a ±1 mm, 2 Hz
oscillation; at 0.01 a torque-controlled Panda's wipe chattered ±0.32 N, the force loop
closing on the tool's acceleration in the reading: the task file's default is 0.001).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

WIDTH = 0.001
"""``solimp``'s width [m]: irrelevant with a flat impedance (d_min = d_max)."""


@dataclass(frozen=True)
class ContactSpring:
    """The contact the engine is asked to be: the thesis' spring (5.6) with the engine's
    impedance and an optional damper."""

    stiffness: float
    """K_amb [N/m], the task's ``scene.surface.stiffness``."""
    impedance: float = 0.001
    """d of ``solimp`` (0 < d < 1): the contact's apparent mass grows with it."""
    damping: float = 0.0
    """B [N·s/m] along the normal (the thesis' spring has none)."""

    def solimp(self) -> list[float]:
        d = self.impedance
        return [d, d, WIDTH, 0.5, 2.0]

    def solref(self, w: float) -> list[float]:
        """``(−k, −b)`` for a contact of inverse weight ``w`` (the module's formula)."""
        scale = (1.0 - self.impedance) * w
        return [-self.stiffness * scale, -self.damping * scale]


def add_contact(spec: mujoco.MjSpec, tool: str, surface: str, spring: ContactSpring) -> None:
    """The one contact of the model, between the geoms named ``tool`` and ``surface``:
    frictionless (``condim = 1``), no margin; its ``solref`` is set by ``calibrate`` once
    the model's inverse weights are known."""
    spec.add_pair(
        name="tool_surface",
        geomname1=tool,
        geomname2=surface,
        condim=1,
        solimp=spring.solimp(),
        solref=spring.solref(1.0),
        margin=0.0,
        gap=0.0,
    )


def inverse_weight(model: mujoco.MjModel, pair: int = 0) -> float:
    """The contact's ``w``: its two bodies' translational ``body_invweight0`` [1/kg], as
    MuJoCo approximates a contact's diagonal (a body welded to the world adds nothing)."""
    bodies = [model.geom_bodyid[model.pair_geom1[pair]], model.geom_bodyid[model.pair_geom2[pair]]]
    return float(np.sum(model.body_invweight0[bodies, 0]))


def calibrate(spec: mujoco.MjSpec, model: mujoco.MjModel, spring: ContactSpring) -> None:
    """Set the pair's ``solref`` for ``spring`` (5.6) in the compiled ``model`` and in its
    ``spec`` alike (the inverse weights do not depend on it: no second compile)."""
    solref = spring.solref(inverse_weight(model))
    model.pair_solref[0] = solref
    spec.pairs[0].solref = solref
