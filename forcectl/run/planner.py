"""Online trajectory generation with Ruckig, re-planned every cycle from the current state (§1).

Jerk is unlimited, so profiles have piecewise-constant acceleration: the planner's next
state is reachable exactly by the integrator (4.34–4.35) with one constant qdd.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import ruckig

from forcectl.types import Vector


@dataclass(frozen=True)
class PlannedStep:
    position: Vector
    velocity: Vector
    finished: bool
    """The plan from this state reaches the target within this cycle."""


class Planner:
    """Time-synchronised multi-DoF planner to a fixed target at rest."""

    def __init__(self, Ts: float, target: Vector, v_max: Vector, a_max: Vector) -> None:
        target = np.atleast_1d(np.asarray(target, dtype=float))
        self.dofs = target.shape[0]
        self.Ts = Ts
        self._otg = ruckig.Ruckig(self.dofs, Ts)
        self._inp = ruckig.InputParameter(self.dofs)
        self._out = ruckig.OutputParameter(self.dofs)
        self._inp.target_position = target.tolist()
        self._inp.target_velocity = [0.0] * self.dofs
        self._inp.target_acceleration = [0.0] * self.dofs
        self._inp.max_velocity = np.atleast_1d(v_max).astype(float).tolist()
        self._inp.max_acceleration = np.atleast_1d(a_max).astype(float).tolist()
        self._inp.max_jerk = [float("inf")] * self.dofs
        self._inp.current_acceleration = [0.0] * self.dofs
        self.target = target

    @property
    def remaining(self) -> float:
        """Duration of the current plan from the last ``step`` [s] (0 before any)."""
        return float(self._out.trajectory.duration)

    def retarget(self, target: Vector) -> None:
        """Plan to a new target at rest from the next ``step`` on."""
        self.target = np.atleast_1d(np.asarray(target, dtype=float))
        self._inp.target_position = self.target.tolist()

    def step(self, position: Sequence[float], velocity: Sequence[float]) -> PlannedStep:
        """The next reference from the current state (position, velocity): lists or arrays
        of one value a DoF (lists go to Ruckig as they are)."""
        self._inp.current_position = _floats(position)
        self._inp.current_velocity = _floats(velocity)
        try:
            result = self._otg.update(self._inp, self._out)
        except ruckig.RuckigError:
            # With unlimited jerk Ruckig can fail on a state exactly on its braking curve
            # (seen at 1e-5 rad from it). Retry once with a jerk that reaches the
            # acceleration limit in a thousandth of a cycle: the same profile in effect.
            self._inp.max_jerk = (np.asarray(self._inp.max_acceleration) * 1e3 / self.Ts).tolist()
            try:
                result = self._otg.update(self._inp, self._out)
            except ruckig.RuckigError as exc:
                raise RuntimeError(f"Ruckig could not plan ({exc})") from None
            finally:
                self._inp.max_jerk = [float("inf")] * self.dofs
        finished = result == ruckig.Result.Finished
        if not finished and result != ruckig.Result.Working:
            raise RuntimeError(f"Ruckig could not plan ({result})")
        return PlannedStep(
            np.array(self._out.new_position), np.array(self._out.new_velocity), finished
        )


def _floats(values: Sequence[float]) -> list[float]:
    return values if isinstance(values, list) else np.asarray(values, dtype=float).tolist()
