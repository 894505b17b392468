"""The compiled core of the ``hqp`` backend (``cpp/lexqp.hpp``)."""

import numpy as np
from numpy.typing import NDArray

RANK_RTOL: float

class LexQP:
    warm_start: bool
    def __init__(self) -> None: ...
    def solve(
        self,
        A: NDArray[np.float64],
        lower: NDArray[np.float64],
        upper: NDArray[np.float64],
        ends: list[int],
        x: NDArray[np.float64],
        residuals: NDArray[np.float64] | None = None,
    ) -> tuple[int, int, int, int, int]: ...
    def forget(self) -> None: ...
    @staticmethod
    def residuals(
        A: NDArray[np.float64],
        lower: NDArray[np.float64],
        upper: NDArray[np.float64],
        ends: list[int],
        x: NDArray[np.float64],
        out: NDArray[np.float64],
    ) -> None: ...
