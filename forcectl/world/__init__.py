"""The world the controller acts on, behind one seam (``forcectl.world.seam``): the thesis'
kinematic simulator (``forcectl.world.kinematic``) or MuJoCo (``forcectl.world.mujoco``),
a robot's driver beside them one day; and the scene's disturbances
(``forcectl.world.disturbances``), which only the world knows."""

from forcectl.world.seam import (
    Command,
    Contact,
    JointState,
    Observation,
    Truth,
    World,
    WorldFault,
)

__all__ = [
    "Command",
    "Contact",
    "JointState",
    "Observation",
    "Truth",
    "World",
    "WorldFault",
]
