"""Compiled kernels of the control cycle (``cpp/kernels/``): outputs go into the caller's
arrays (float64, C order)."""

from typing import Any

import numpy as np
from numpy.typing import NDArray

_F = NDArray[np.float64]

def rows_valid(A: _F, lower: _F, upper: _F) -> bool: ...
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
def pose_in_frame(frame_p: _F, frame_R: _F, p: _F, R: _F, position: _F, xzx: _F) -> None: ...
def point_between(point: _F, from_p: _F, from_R: _F, to_p: _F, to_R: _F, out: _F) -> None: ...
def to_local(p: _F, origin: _F, R: _F, out: _F) -> None: ...
def plant_step(
    q: _F, qd: _F, qdd: _F, active: NDArray[Any], qdd_active: _F, Ts: float, half_Ts2: float
) -> None: ...
def held_contact_torques(
    J_tool: _F, J_holder: _F, p_tool: _F, p_holder: _F, f: _F, out: _F
) -> None: ...
def normal_kinematics(
    p: _F, n: _F, surface_p: _F, J: _F, active: NDArray[Any], a: _F, J_n: _F
) -> tuple[float, float]: ...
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

class TrackingParams:
    """The row weights of reference tracking (7.14)."""

    wp: float
    """√Qp, of the position rows."""
    wv: float
    """√Qv, of the velocity rows."""
    def __init__(self) -> None: ...

class ForceParams:
    """The force loop (4.14–4.19) and the band it keeps the force in."""

    stiffness: float
    """K [N/m], the estimated stiffness."""
    delta1: float
    """δ1 [s], the dominant time constant."""
    delta2: float
    """δ2 [s]."""
    lower: float
    """f_lb [N]; lower == upper: a reference."""
    upper: float
    """f_ub [N]."""
    def __init__(self) -> None: ...

class PathLimitsParams:
    """The path-abscissa limits (4.67–4.70)."""

    sd_max: float
    """ṡ_max [unit of s per s]."""
    sdd_max: float
    """s̈_max [unit of s per s²]."""
    def __init__(self) -> None: ...

class ClikParams:
    """The CLIK's gains (4.53) and the normal's reference shift."""

    kp: float
    """Kp [1/s²]."""
    kd: float
    """Kd [1/s]."""
    depth: float
    """Added to the reference of row x [m]."""
    def __init__(self) -> None: ...

class RowProgram:
    """A phase's compiled constraints: one entry per constraint, written at its row; an
    entry reads its params struct (kept alive by the program) every run."""

    def __init__(self) -> None: ...
    def __len__(self) -> int: ...
    def add_joint_limits(self, row: int, n: int) -> None: ...
    def add_min_joint_velocity(self, row: int, n: int) -> None: ...
    def add_joint_tracking(self, row: int, n: int, params: TrackingParams) -> None: ...
    def add_path_tracking(self, row: int, params: TrackingParams) -> None: ...
    def add_path_limits(self, row: int, params: PathLimitsParams) -> None: ...
    def add_force(self, row: int, params: ForceParams) -> None: ...
    def add_clik(self, row: int, index: NDArray[Any], params: ClikParams) -> None: ...
    def set_joints(
        self, Ts: float, q: _F, qd: _F, q_lower: _F, q_upper: _F, qd_max: _F, qdd_max: _F
    ) -> None: ...
    def set_path(
        self, s: float, sd: float, s_ref: float, sd_ref: float, g: _F, G: _F, dG: _F, phi_ref: _F
    ) -> None: ...
    def set_tool(self, J: _F, bias: _F, x: _F, xd: _F) -> None: ...
    def set_normal(self, J_n: _F, bias: float, force: float) -> None: ...
    def set_target(self, q_ref: _F, qd_ref: _F) -> None: ...
    def run(self, A: _F, lower: _F, upper: _F) -> None: ...

class Chain:
    """The robot's joint tree: ``update`` writes each tool's pose, Jacobian and J̇ q̇."""

    def __init__(
        self,
        parents: NDArray[Any],
        R: _F,
        p: _F,
        axes: _F,
        revolute: NDArray[Any],
        columns: NDArray[Any],
        tool_joints: NDArray[Any],
        tool_R: _F,
        tool_p: _F,
        n: int,
    ) -> None: ...
    @property
    def size(self) -> int: ...
    def update(self, q: _F, qd: _F, out: _F) -> None: ...
