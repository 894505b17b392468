"""One small class per constraint family; each returns ``Rows`` over ``u = [qdd; sdd]``."""

from forcectl.constraints.base import Constraint, CycleContext, JointTarget, PathState, Rows
from forcectl.constraints.cartesian_limits import CartesianLimits
from forcectl.constraints.force import ForceBounds, ForceReference
from forcectl.constraints.joint_limits import JointLimits
from forcectl.constraints.path_following import ClosedLoopIK, NormalPosition
from forcectl.constraints.path_limits import PathLimits
from forcectl.constraints.regularization import MinJointVelocity
from forcectl.constraints.tracking import JointReference, PathTracking

__all__ = [
    "CartesianLimits",
    "ClosedLoopIK",
    "Constraint",
    "CycleContext",
    "ForceBounds",
    "ForceReference",
    "JointLimits",
    "JointReference",
    "JointTarget",
    "MinJointVelocity",
    "NormalPosition",
    "PathLimits",
    "PathState",
    "PathTracking",
    "Rows",
]
