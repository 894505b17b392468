"""Compiled kernels of the control cycle (``cpp/kernels/``): outputs go into the caller's
arrays (float64, C order)."""

from typing import Any

import numpy as np
from numpy.typing import NDArray

_F = NDArray[np.float64]

def tool_state(
    p: _F,
    R: _F,
    J: _F,
    active: NDArray[Any],
    a: _F,
    frame_p: _F,
    frame_R: _F,
    qd: _F,
    x: _F,
    xd: _F,
    J_A: _F,
    bias: _F,
    rotation: _F,
) -> None: ...
def normal_kinematics(
    p: _F, n: _F, surface_p: _F, J: _F, active: NDArray[Any], a: _F, J_n: _F
) -> tuple[float, float]: ...
def clik_rows(
    J: _F,
    bias: _F,
    x: _F,
    xd: _F,
    g: _F,
    G: _F,
    dG: _F,
    sd: float,
    phi_ref: _F,
    kp: float,
    kd: float,
    depth: float,
    rows: NDArray[Any],
    A: _F,
    b: _F,
) -> None: ...
def braking_bounds(
    q: _F,
    qd: _F,
    lower: _F,
    upper: _F,
    v_max: _F,
    a_max: _F,
    Ts: float,
    lo: _F,
    hi: _F,
) -> None: ...
def friction_torque(qd: _F, theta: _F, band: float, out: _F) -> None: ...
def external_wrench(J: _F, r: _F, sigma_min: float, f: _F) -> None: ...
def joint_state_cdr(
    layout: bytes,
    sec: int,
    nanosec: int,
    position_at: int,
    position: _F,
    velocity_at: int,
    velocity: _F,
    effort_at: int,
    effort: _F | None,
) -> bytes: ...
