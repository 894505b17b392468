"""The plant: exact integration of piecewise-constant accelerations (2.2–2.3, 4.34–4.35)."""

from __future__ import annotations

import numpy as np

from forcectl import _kernels
from forcectl.types import Vector


class Plant:
    """Joint state of the whole robot (robot-file order) and the current path abscissa."""

    def __init__(self, q0: Vector, Ts: float) -> None:
        self.Ts = Ts
        self._half_Ts2 = 0.5 * Ts**2
        self.q = np.array(q0, dtype=float)
        self.qd = np.zeros_like(self.q)
        self.qdd = np.zeros_like(self.q)
        self.s = 0.0
        self.sd = 0.0
        self.sdd = 0.0

    def reset_path(self) -> None:
        self.s = self.sd = self.sdd = 0.0

    def step(self, active: Vector, qdd_active: Vector, sdd: float = 0.0) -> None:
        """Apply ``qdd`` to the active joints (others get 0) and ``sdd`` to s over one cycle."""
        Ts = self.Ts
        # (2.2), (2.3) in one compiled call: six numpy operations took 5 µs
        _kernels.plant_step(self.q, self.qd, self.qdd, active, qdd_active, Ts, self._half_Ts2)
        self.sdd = sdd
        self.s += Ts * self.sd + 0.5 * Ts**2 * sdd
        self.sd += Ts * sdd
