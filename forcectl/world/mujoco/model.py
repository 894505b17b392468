"""The MuJoCo model of a task's robot and surface, generated from forcectl's reduced
Pinocchio model (``RobotModel``), not from the URDF's meshes.

One source of truth: the robot file's locked joints are already fused into the bodies
Pinocchio keeps, so the engine's robot has the controller's joints, inertias and limits and
nothing else (MuJoCo's own URDF import resolves no ``package://`` path, reads no DAE mesh,
and would keep locked joints free: ``docs`` of the project, mujoco.md). One body per joint
at the joint's placement, its axis from the joint's motion subspace, the merged inertia,
the position limits and an armature; a site at each arm's tool frame with a small sphere
whose tip is the tool point; the surface as a box (``forcectl.world.mujoco.contact`` makes
the one contact between the task arm's sphere and it).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin

from forcectl.errors import SpecError
from forcectl.model.euler import rpy_matrix
from forcectl.model.robot import RobotModel
from forcectl.spec.scene import SurfaceSpec
from forcectl.types import Matrix, Vector
from forcectl.world.mujoco.contact import ContactSpring, add_contact, calibrate


@dataclass(frozen=True)
class ModelOptions:
    """What the engine's model adds to the robot file (all SI)."""

    armature: float = 0.1
    """Rotor inertia added to every joint's mass matrix diagonal [kg·m²] (Menagerie's
    Panda has 0.1; Pinocchio has none: 0 gives its mass matrix exactly)."""
    timestep: float = 0.001
    """The engine's step [s]."""
    tool_radius: float = 0.005
    """The tool-tip sphere's radius [m]."""
    tool_mass: float = 0.0
    """The task arm's tool [kg] at the sphere's centre, behind a wrist force sensor (0:
    a massless sphere on the arm's last body, no sensor)."""
    gravity_compensation: bool = False
    """Every robot body's weight compensated by the engine (``gravcomp``), as a position
    servo's controller does (the ``servo`` drive)."""
    surface_rotation: tuple[tuple[float, ...], ...] | None = None
    """The true surface's rotation in its own frame (3 × 3 rows; None: the nominal one):
    the scene's ``orientation_error``, which the controller does not know (ch. 8)."""


@dataclass(frozen=True)
class PlantModel:
    """A compiled model and where the robot file's joints, tools and surface are in it."""

    model: mujoco.MjModel
    spec: mujoco.MjSpec
    qpos: np.ndarray
    """``qpos`` address of each joint, robot-file order."""
    dof: np.ndarray
    """``qvel`` (dof) address of each joint, robot-file order."""
    tool_sites: dict[str, int]
    """Site id of each arm's tool frame."""
    task_arm: str
    """The arm whose tool touches the surface."""
    tool_geom: int
    """The task arm's tool-tip sphere."""
    surface_geom: int
    """The surface's box; its frame is the surface frame moved ``thickness`` into it."""
    thickness: float
    """The plate's thickness [m]: the box is twice as deep (``_add_surface``)."""
    extent: float
    """The plate's half-size in its y–z plane [m]."""
    stiffness: float
    """The surface's K_amb [N/m] the contact's ``solref`` is calibrated to (5.6)."""
    force_sensor: int | None = None
    """``sensordata`` address of the wrist force sensor of a tool with mass (None: none)."""
    tool_body: int | None = None
    """The tool's body (a tool with mass; None: the sphere is on the arm's last body)."""
    tool_mass: float = 0.0
    """The tool's mass [kg]."""


def _quat(R: Matrix) -> Vector:
    """MuJoCo's (w, x, y, z) quaternion of a rotation matrix."""
    q = np.empty(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(R, dtype=float).ravel())
    return q


def _axis(jmodel: pin.JointModel) -> tuple[mujoco.mjtJoint, Vector]:
    """A 1-DoF joint's MuJoCo type and axis, from its motion subspace S = [v; ω]."""
    data = jmodel.createData()
    jmodel.calc(data, np.zeros(jmodel.nq))
    S = np.asarray(data.S).reshape(6, -1)[:, 0]
    linear, angular = S[:3], S[3:]
    if np.linalg.norm(angular) > 0 and np.linalg.norm(linear) == 0:
        return mujoco.mjtJoint.mjJNT_HINGE, angular / np.linalg.norm(angular)
    if np.linalg.norm(linear) > 0 and np.linalg.norm(angular) == 0:
        return mujoco.mjtJoint.mjJNT_SLIDE, linear / np.linalg.norm(linear)
    raise SpecError(f"joint {jmodel.shortname()} is neither revolute nor prismatic")


def _check_inertias(robot: RobotModel) -> None:
    """MuJoCo takes no moving body without a mass and a positive-definite inertia (Pinocchio
    does): a URDF whose links lack ``<inertial>`` is refused naming the joints."""
    pm = robot.model
    bare = [
        pm.names[j]
        for j in range(1, pm.njoints)
        if not (
            pm.inertias[j].mass > 0
            and np.linalg.eigvalsh(np.asarray(pm.inertias[j].inertia))[0] > 0
        )
    ]
    if bare:
        raise SpecError(
            f"MuJoCo needs a mass and an inertia on every moving body; {robot.urdf.name} gives "
            f"none (or a point mass) to the links of joints {bare}"
        )


def robot_spec(robot: RobotModel, options: ModelOptions) -> tuple[mujoco.MjSpec, list]:
    """The kinematic tree: one body per joint of the reduced model (Pinocchio's order,
    each after its parent, as MuJoCo's depth-first order keeps it). Returns the spec and
    the body of each Pinocchio joint id (0: the world)."""
    _check_inertias(robot)
    pm = robot.model
    spec = mujoco.MjSpec()
    spec.modelname = robot.name
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    spec.compiler.degree = False  # the joint ranges are radians, as the robot file's
    spec.option.timestep = options.timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.gravity = np.asarray(pm.gravity.linear, dtype=float)
    bodies: list = [spec.worldbody]
    for j in range(1, pm.njoints):
        placement = pm.jointPlacements[j]
        body = bodies[pm.parents[j]].add_body(
            name=pm.names[j],
            pos=np.asarray(placement.translation),
            quat=_quat(placement.rotation),
        )
        inertia = pm.inertias[j]
        inertia_c = np.asarray(inertia.inertia)  # about the centre of mass, joint frame
        body.explicitinertial = True
        body.gravcomp = 1.0 if options.gravity_compensation else 0.0
        body.mass = float(inertia.mass)
        body.ipos = np.asarray(inertia.lever)
        body.fullinertia = [
            inertia_c[i, k] for i, k in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))
        ]
        kind, axis = _axis(pm.joints[j])
        iq = pm.joints[j].idx_q
        body.add_joint(
            name=pm.names[j],
            type=kind,
            axis=axis,
            range=[float(pm.lowerPositionLimit[iq]), float(pm.upperPositionLimit[iq])],
            limited=mujoco.mjtLimited.mjLIMITED_TRUE,
            armature=options.armature,
        )
        bodies.append(body)
    return spec, bodies


def _frame_in_body(robot: RobotModel, frame: int) -> tuple[int, Vector, Matrix]:
    """The Pinocchio joint a frame is on, and the frame's position and rotation there."""
    f = robot.model.frames[frame]
    return f.parentJoint, np.asarray(f.placement.translation), np.asarray(f.placement.rotation)


def _add_tools(
    spec: mujoco.MjSpec, bodies: list, robot: RobotModel, task_arm: str, options: ModelOptions
) -> None:
    """A site at each tool frame and a massless sphere whose tip, along the tool's z axis
    (the tool's axis, which the task points along the normal), is the tool point: held
    perpendicular to the surface, the sphere's penetration is the tool's x_rel (5.6). The
    task arm's tool with mass is a body of its own, fixed at the tool frame, its mass at
    the sphere's centre (a solid sphere's inertia), with a force sensor at the frame: the
    wrist's, between the arm and the tool."""
    radius = options.tool_radius
    for name, arm in robot.arms.items():
        joint, p, R = _frame_in_body(robot, arm.tool_frame)
        body = bodies[joint]
        if name == task_arm and options.tool_mass > 0:
            m = options.tool_mass
            body = body.add_body(name=f"{name}_tool_body", pos=p, quat=_quat(R))
            body.explicitinertial = True
            body.mass = m
            body.ipos = [0.0, 0.0, -radius]
            body.inertia = [0.4 * m * radius**2] * 3
            body.gravcomp = 1.0 if options.gravity_compensation else 0.0
            p, R = np.zeros(3), np.eye(3)
        body.add_site(name=f"{name}_tool", pos=p, quat=_quat(R))
        body.add_geom(
            name=f"{name}_tool_tip",
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[radius, 0, 0],
            pos=p - radius * R[:, 2],
            contype=0,
            conaffinity=0,  # no contact but the one pair of ``contact.add_contact``
        )
        if name == task_arm and options.tool_mass > 0:
            spec.add_sensor(
                name="wrist_force",
                type=mujoco.mjtSensor.mjSENS_FORCE,
                objtype=mujoco.mjtObj.mjOBJ_SITE,
                objname=f"{name}_tool",
            )


def _surface_frame(
    robot: RobotModel, bodies: list, surface: SurfaceSpec
) -> tuple[object, Vector, Matrix]:
    """The body that carries the surface and the surface frame in it, as
    ``forcectl.model.surface.Surface`` places it: the holding arm's tool frame with its
    offset and rotation, or a world pose."""
    if surface.pose is not None:
        R = rpy_matrix(np.radians(surface.pose.rpy_deg))
        return bodies[0], np.array(surface.pose.position, dtype=float), R
    assert surface.held_by is not None
    joint, p, R = _frame_in_body(robot, robot.arms[surface.held_by].tool_frame)
    offset_rot = rpy_matrix(np.radians(surface.rpy_deg))
    return bodies[joint], p + R @ np.array(surface.offset, dtype=float), R @ offset_rot


def _add_surface(spec: mujoco.MjSpec, body: object, p: Vector, R: Matrix, surface: SurfaceSpec):
    """The plate as a massless box: its face at the surface frame's x = 0, square of
    half-size ``extent`` in y–z. It is twice the plate's ``thickness`` deep, so that the
    engine's contact stays on the front face (a box pushes a deep sphere out of its nearest
    face) down to the plate's thickness, beyond which the world stops as a fault."""
    T = surface.thickness
    return body.add_geom(  # type: ignore[attr-defined]
        name="surface",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[T, surface.extent, surface.extent],
        pos=p + R[:, 0] * T,
        quat=_quat(R),
        contype=0,
        conaffinity=0,
        rgba=[0.6, 0.6, 0.7, 0.5],
    )


def build_model(
    robot: RobotModel,
    surface: SurfaceSpec,
    task_arm: str,
    spring: ContactSpring,
    options: ModelOptions | None = None,
) -> PlantModel:
    """The compiled model of a robot, its tools and its surface, with the task arm's
    contact calibrated to ``spring`` (``contact.calibrate``). A robot MuJoCo cannot take
    (a moving body without mass or inertia, as a URDF without inertias makes) is a
    ``SpecError`` naming its joints, or what the engine said."""
    options = options or ModelOptions()
    spec, bodies = robot_spec(robot, options)
    _add_tools(spec, bodies, robot, task_arm, options)
    body, p, R = _surface_frame(robot, bodies, surface)
    if options.surface_rotation is not None:  # the true surface, about its own origin
        R = R @ np.array(options.surface_rotation, dtype=float)
    _add_surface(spec, body, p, R, surface)
    add_contact(spec, f"{task_arm}_tool_tip", "surface", spring)
    try:
        model = spec.compile()
    except ValueError as exc:
        raise SpecError(
            f"MuJoCo cannot build the robot {robot.name!r} from {robot.urdf.name}: "
            f"{str(exc).strip().splitlines()[0]}"
        ) from None
    calibrate(spec, model, spring)
    joint = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n) for n in robot.names]
    return PlantModel(
        model,
        spec,
        np.array([model.jnt_qposadr[j] for j in joint]),
        np.array([model.jnt_dofadr[j] for j in joint]),
        {
            name: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{name}_tool")
            for name in robot.arms
        },
        task_arm,
        mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"{task_arm}_tool_tip"),
        mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "surface"),
        surface.thickness,
        surface.extent,
        spring.stiffness,
        int(model.sensor_adr[0]) if model.nsensor else None,
        mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"{task_arm}_tool_body")
        if options.tool_mass > 0
        else None,
        options.tool_mass,
    )
