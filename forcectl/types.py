"""Types shared by every layer: arrays (model, constraints, solvers, simulator) and the
progress callback of long commands."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

Vector = NDArray[np.float64]
Matrix = NDArray[np.float64]

StageProgress = Callable[[str, float], None]
"""Called now and then by a long command with (what it is doing, a number: a fraction done,
or the simulated time [s] of the run in progress)."""
