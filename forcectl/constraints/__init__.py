"""One module per constraint type: its spec (task-file form) and its rows over ``u = [qdd; sdd]``.

Adding a constraint: a new module here whose class is decorated with ``@register``, and
its name in the import line below (which is what registers it).
"""

from forcectl.constraints import (  # noqa: F401  (importing a module registers its types)
    cartesian_limits,
    dynamic_velocity_limit,
    force,
    joint_limits,
    path_following,
    path_limits,
    regularization,
    surface_motion,
    torque_limits,
    tracking,
)
from forcectl.constraints.base import (
    CONSTRAINTS,
    PHASE_PROVIDES,
    CompileEnv,
    Constraint,
    ConstraintSpec,
    CycleContext,
    ForceTarget,
    JointDynamics,
    JointTarget,
    Needs,
    PathState,
    RowBlock,
    Rows,
    SpecProblem,
    SurfaceMotion,
    constraint_specs,
)

__all__ = [
    "CONSTRAINTS",
    "PHASE_PROVIDES",
    "CompileEnv",
    "Constraint",
    "ConstraintSpec",
    "CycleContext",
    "ForceTarget",
    "JointDynamics",
    "JointTarget",
    "Needs",
    "PathState",
    "RowBlock",
    "Rows",
    "SpecProblem",
    "SurfaceMotion",
    "constraint_specs",
]
