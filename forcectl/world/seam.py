"""The seam between the controller and the world it acts on.

Each 4 ms cycle the run loop (``forcectl.run.loop``) asks its ``World`` what a robot would
report (``observe``), decides, and hands it the cycle's command (``apply``): joint
accelerations held over one cycle, the thesis' command (2.2–2.3). Nothing else of the
world is seen by the controller: not the simulator's plant, its scene, its contact model
or its sensors. What stands behind the seam is the thesis' kinematic simulator
(``forcectl.world.kinematic``) or a physics engine (``forcectl.world.mujoco``), one
package each, which the task file's ``plant:`` picks.

What a ``World`` must provide
-----------------------------
- ``observe()`` at the start of every cycle: an ``Observation`` with the joint state
  of the whole robot (robot-file order), the tool's measured contact force where the robot
  has a force sensor, the measured joint torques where it has torque sensors (for the
  momentum observer of ch. 6), and, in simulation only, the ``Truth`` the log keeps (the
  true contact). ``stamp`` counts the world's samples: the controller reads its sensors
  anew when it changes, once per applied command, as a real sensor's reading is read once.
  A cycle that only switches phase calls ``observe`` again without ``apply``: the joint
  state and the sensors are the same sample, the truth may be recomputed.
- ``joint_state()``: the latest joint state alone, without a reading of the sensors (for
  a phase's set-up and a stop's braking).
- ``apply(command)``: the accelerations of the command's joints over one cycle ``Ts``;
  the joints it does not name are held (q̈ = 0). After it, the next ``observe`` is the
  state one cycle later.
- ``Ts`` [s], the cycle the world is stepped at, and ``joint_names`` (robot-file order).

A physics engine (MuJoCo, for one) steps at its own rate inside the cycle: ``apply``
integrates the command into a reference (q, q̇ at the cycle's end) that its inner drive
tracks over several engine steps; ``observe`` reports that reference as the joint state,
the engine's contact force on the tool (its sensor, or the contact solver's force as the
truth) and its joint torques, and the engine's own joints against the reference as the
truth's ``tracking_error``. The joint state the controller acts from is thus the one it
commanded, as the thesis' controller integrates its own solution (2.2–2.3) and sends it
to the robot's position interface: a controller that closed its loop through an inner
servo's lagging joints would fight the servo (a limit cycle at rest). The robot's true
position reaches the controller through the contact: its force. A real robot's driver
streams joint states at its own clock: ``observe`` returns the latest sample (``stamp``
its sequence number), ``apply`` sends the command as the position/velocity reference the
robot's interface takes at the cycle's end; ``truth`` is ``None`` (the log then has no
true force).

A world that can no longer go on (a physics engine that diverged: a non-finite state, the
tool through the plate) raises ``WorldFault`` from ``apply`` or ``observe``: the run stops
as a fault (exit 3), its log finalised, without braking a robot whose state is no longer
one.

The controller tells the world nothing but the command: what the world is (the surface's
waviness, say) is the world's own, the same whatever the controller is doing.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from forcectl.errors import ForcectlError
from forcectl.types import Vector


class WorldFault(ForcectlError):
    """The world cannot be stepped any further; the message says what happened and when."""


@dataclass(slots=True)
class JointState:
    """The joint positions [rad] and velocities [rad/s] of the whole robot, robot-file
    order."""

    q: Vector
    qd: Vector


@dataclass(slots=True)
class Contact:
    """A contact force on the tool: its size [N] along ``normal`` (world, into the
    surface), pressing the tool against the surface when positive."""

    force: float
    normal: Vector

    @property
    def on_tool(self) -> Vector:
        """The surface's force on the tool [N, world]: ``−force · normal``."""
        return -self.force * self.normal


@dataclass(slots=True)
class Truth:
    """What only a simulated world knows, for the log: the true contact, how deep the tool
    is in the true surface, and how far the robot is from the reference it was commanded."""

    contact: Contact
    on_tool: Vector
    """``contact.on_tool``, computed once [N, world]."""
    penetration: float = 0.0
    """The tool point's depth in the true surface where it touches it [m] (0 out of
    contact; a physics engine's tool sphere tilted by θ to the normal is r (1 − cos θ)
    deeper than its tip)."""
    surface_height: float = 0.0
    """The true surface's height Δ over its plane under the tool [m] (5.25, waviness)."""
    tracking_error: Vector | None = None
    """q − q_ref [rad], robot-file order: the joints against the command integrated
    exactly (2.2–2.3); None for a world that follows it exactly (the kinematic plant)."""


@dataclass(slots=True)
class Observation:
    """What the world reports at the start of a cycle."""

    stamp: int
    """The sample's sequence number: a new value, a new reading of the sensors."""
    q: Vector
    """Joint positions of the whole robot [rad], robot-file order (valid until the next
    ``apply``)."""
    qd: Vector
    """Joint velocities [rad/s]."""
    contact: Contact | None
    """The tool's force sensor (``None``: the robot has none)."""
    torques: Vector | None
    """Measured joint torques [N·m], robot-file order (``None``: no torque sensors)."""
    truth: Truth | None
    """The simulator's truth (``None`` on a real robot)."""


@dataclass(slots=True)
class Command:
    """One cycle's command: accelerations ``qdd`` [rad/s²] of the ``joints`` (indices in
    robot-file order), held for one cycle; every other joint is held at q̈ = 0."""

    joints: np.ndarray
    qdd: Vector


class World(Protocol):
    """What the run loop talks to: a simulator, a physics engine or a robot's driver."""

    Ts: float
    """The cycle [s]."""
    joint_names: tuple[str, ...]

    def observe(self) -> Observation:
        """What the robot reports now."""
        ...

    def joint_state(self) -> JointState:
        """The latest joint state, the sensors not read."""
        ...

    def apply(self, command: Command) -> None:
        """Carry out ``command`` over one cycle."""
        ...
