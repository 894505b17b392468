"""The plant: exact integration of piecewise-constant joint accelerations (2.2–2.3)."""

from __future__ import annotations

import numpy as np

from forcectl import _kernels
from forcectl.types import Vector


class Plant:
    """Joint state of the whole robot (robot-file order), stepped one cycle at a time."""

    def __init__(self, q0: Vector, Ts: float) -> None:
        self.Ts = Ts
        self._half_Ts2 = 0.5 * Ts**2
        self.q = np.array(q0, dtype=float)
        self.qd = np.zeros_like(self.q)
        self.qdd = np.zeros_like(self.q)
        """The accelerations of the last step (the torque sensors read them, 6.1)."""

    def step(self, active: Vector, qdd_active: Vector) -> None:
        """Apply ``qdd_active`` to the ``active`` joints (others get 0) over one cycle."""
        # (2.2), (2.3) in one compiled call, not six numpy operations
        _kernels.plant_step(self.q, self.qd, self.qdd, active, qdd_active, self.Ts, self._half_Ts2)
