"""The thesis' kinematic simulator behind the seam (``forcectl.world.seam``).

The robot follows the commanded accelerations exactly (2.2–2.3, ``Plant``); the surface is
where the task file puts it, moved by the scene's disturbances (``Scene``), and pushes
back as a spring along its normal (5.6); where the task senses force from joint torques,
the torque sensors read (6.1) with the true friction, noise and bias
(``JointTorqueSensor``). The force sensor is ideal: it reads the true contact.
"""

from __future__ import annotations

from forcectl.model.contact import contact_jacobian
from forcectl.model.robot import RobotModel
from forcectl.model.surface import Surface
from forcectl.types import Vector
from forcectl.world.kinematic.plant import Plant
from forcectl.world.kinematic.scene import Scene
from forcectl.world.kinematic.torques import ContactLoad, JointTorqueSensor
from forcectl.world.seam import Command, JointState, Observation, Truth


class KinematicWorld:
    """One run's simulated robot and contact, from its start posture ``q0`` at rest."""

    def __init__(
        self,
        model: RobotModel,
        surface: Surface,
        scene: Scene,
        q0: Vector,
        Ts: float,
        tool_arm: str,
        torque_sensor: JointTorqueSensor | None = None,
    ) -> None:
        self.Ts = Ts
        self.model = model
        self.joint_names = tuple(model.names)
        self.surface = surface
        self.scene = scene
        self.plant = Plant(q0, Ts)
        self.tool_arm = tool_arm
        self.holder = surface.spec.held_by
        """The arm that holds the surface (None: a fixed surface), which feels −f."""
        self.torque_sensor = torque_sensor
        self.steps = 0
        self._torques: Vector | None = None
        self._torques_at = -1

    @property
    def t(self) -> float:
        """The simulated time [s]: the steps taken times Ts."""
        return self.steps * self.Ts

    def observe(self) -> Observation:
        plant = self.plant
        kin = self.model.kinematics(plant.q, plant.qd)
        tool = kin.arm(self.tool_arm) if self.torque_sensor is not None else None
        position = tool.position if tool is not None else kin.pose(self.tool_arm)[0]
        nominal = self.surface.pose(kin)
        touched = self.scene.touch(position, nominal, self.t)
        contact = touched.contact
        on_tool = contact.on_tool
        # the torques read now reflect the acceleration of the cycle just ended: read once
        # per step, with the contact of the cycle that reads them
        if self.torque_sensor is not None and self._torques_at != self.steps:
            assert tool is not None
            # a force at the contact point, no moment: J_cᵀ f on both arms (6.1)
            J_c = contact_jacobian(kin, tool, self.holder) if contact.force else tool.J[:3]
            load = ContactLoad(J_c, on_tool)
            self._torques = self.torque_sensor.measure(plant.q, plant.qd, plant.qdd, load)
            self._torques_at = self.steps
        # the spring's depth (5.6): f = K (x_rel + Δ), Δ the surface's height there, K its
        # stiffness (K_amb, or a soft patch's)
        truth = Truth(contact, on_tool, touched.depth, touched.height)
        return Observation(self.steps, plant.q, plant.qd, contact, self._torques, truth)

    def joint_state(self) -> JointState:
        return JointState(self.plant.q, self.plant.qd)

    def apply(self, command: Command) -> None:
        self.plant.step(command.joints, command.qdd)
        self.steps += 1
