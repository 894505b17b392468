"""The world the controller acts on, behind one seam (``forcectl.world.seam``): the thesis'
kinematic simulator (``forcectl.world.kinematic``) today, a physics engine or a robot's
driver beside it; and the scene's disturbances (``forcectl.world.disturbances``), which
only the world knows."""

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
