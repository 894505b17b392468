"""Watch a path phase for a path the arm cannot follow: a growing error or a stalled path."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from forcectl.model.robot import RobotModel
    from forcectl.stack import Phase
    from forcectl.types import Vector


class PathWatch:
    """One warning per phase, when the tool leaves its path or the path stops progressing;
    and how long the path has been stalled, for the phase's ``stall_timeout``.

    An arm that cannot follow (out of reach, singular) shows either as a growing position
    error on the CLIK rows, or — because ``sdd`` is a decision variable of the CLIK level
    (4.55) — as the abscissa s stalling while the planner still asks for motion.
    """

    def __init__(self, phase: str, error_limit: float, sd_max: float, window: float = 1.0) -> None:
        self.phase = phase
        self.error_limit = error_limit
        self.min_progress = 0.02 * sd_max * window
        """Less than 2 % of full speed over a window counts as stalled."""
        self.window = window
        self.warned = False
        self._mark: tuple[float, float] | None = None
        self._stalled_since: float | None = None

    def update(self, t: float, s: float, path_error: float | None, s_end: float) -> str | None:
        """A warning message the first time something is wrong in this phase, else None."""
        stall = self._track(t, s, s_end)
        if self.warned:
            return None
        message = None
        if path_error is not None and path_error > self.error_limit:
            message = (
                f"path error {path_error * 1000:.1f} mm exceeds {self.error_limit * 1000:.1f} mm "
                f"in phase '{self.phase}' at t = {t:.2f} s (out of reach or near a singularity?)"
            )
        elif stall is not None:
            message = stall
        if message is not None:
            self.warned = True
        return message

    def stalled_for(self, t: float) -> float:
        """How long [s] the path has made no progress, up to the last full window (0 if it
        is moving)."""
        return 0.0 if self._stalled_since is None else t - self._stalled_since

    def _track(self, t: float, s: float, s_end: float) -> str | None:
        """Progress over each window; the stall message when a window shows none."""
        if self._mark is None:
            self._mark = (t, s)
            return None
        if t - self._mark[0] < self.window:
            return None
        progress = s - self._mark[1]
        stalled = progress < self.min_progress and s_end - s > self.min_progress
        message = None
        if stalled:
            if self._stalled_since is None:
                self._stalled_since = self._mark[0]
            message = (
                f"path stalled in phase '{self.phase}' at t = {t:.2f} s: s advanced "
                f"{progress:.3g} in {self.window:g} s at s = {s:.3g} "
                "(out of reach or near a singularity?)"
            )
        else:
            self._stalled_since = None
        self._mark = (t, s)
        return message


def stall_message(model: RobotModel, active: Vector, q: Vector, phase: Phase, s: float) -> str:
    """The fault of a path stalled for its ``stall_timeout``: the levels above the one that
    moves the tool along the path (they leave it no motion: s̈ is a variable of that level,
    4.55), and which joint is nearest to a position limit (robot-file joint vector ``q``
    [rad], phase joints ``active``). What is seen, not a guess at the cause."""
    to_upper, to_lower = model.upper[active] - q[active], q[active] - model.lower[active]
    k = int(np.argmin(np.minimum(to_upper, to_lower)))
    joint = int(active[k])
    upper = to_upper[k] <= to_lower[k]
    side, limit = ("upper", model.upper[joint]) if upper else ("lower", model.lower[joint])
    margin = min(to_upper[k], to_lower[k])
    levels = phase.stack.levels
    moving = next(
        (k for k, level in enumerate(levels) if any(c.held_path_rows() for c in level.constraints)),
        None,
    )
    above = (
        f"the levels above {levels[moving].name} ({', '.join(lv.name for lv in levels[:moving])}) "
        "leave the path no motion here; "
        if moving
        else ""
    )
    return (
        f"phase '{phase.name}' stalled for {phase.spec.stall_timeout:g} s at s = "
        f"{s:.3g} (stall_timeout): {above}{model.names[joint]} is {margin:.3g} rad "
        f"from its {side} limit {limit:.3g} rad"
    )
