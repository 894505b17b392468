"""Where the tool touches the surface: the contact point's Jacobian over both arms and the
contact's joint torques (6.1, 6.9). The arm that holds the surface feels the contact's
force reversed, at the point the tool touches."""

from __future__ import annotations

import numpy as np

from forcectl import _kernels
from forcectl.model.dynamics import contact_torques
from forcectl.model.kinematics import ArmKinematics, Kinematics
from forcectl.model.relative import point_jacobian
from forcectl.types import Matrix, Vector


def contact_jacobian(kin: Kinematics, tool: ArmKinematics, holder: str | None) -> Matrix:
    """3 × n: the tool point's velocity relative to the surface point it touches. Its
    transpose maps the surface's force f on the tool to the contact's joint torques on both
    arms, ``τ_ext = J_cᵀ f``: the arm that holds the surface feels −f there."""
    if holder is None:
        return tool.J[:3]
    # the holder's Jacobian alone: its J̇q̇ (kin.arm) is not needed here
    return tool.J[:3] - point_jacobian(kin.pose(holder)[0], kin.jacobian(holder), tool.position)


def contact_external(
    kin: Kinematics, tool: ArmKinematics, holder: str | None, magnitude: float, force: Vector
) -> Vector:
    """τ_ext = J_cᵀ f (``contact_jacobian``) of the surface's force ``f`` [N] on the tool
    and, reversed, on the arm that holds the surface, for the log's τ (6.1), by a kernel
    that does not form J_c; ``magnitude``: the force's size [N], 0 without contact."""
    if not magnitude:  # no contact (a float, not numpy's any() on the vector)
        return np.zeros(tool.J.shape[1])
    if holder is None:
        return contact_torques(tool.J, force)
    out = np.empty(tool.J.shape[1])
    _kernels.held_contact_torques(
        tool.J, kin.jacobian(holder), tool.position, kin.pose(holder)[0], force, out
    )
    return out
