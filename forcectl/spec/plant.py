"""The task file's ``plant:``: what the controller acts on, the thesis' kinematic simulator
or the MuJoCo plant with its options (``forcectl.world.mujoco``). The check that needs the
task's cycle time (the engine's timestep divides it) is ``TaskSpec``'s."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any, Literal, Union, get_args

from pydantic import Discriminator, Field, Tag

from forcectl.spec.base import NonNegative, Strict


class MujocoOptions(Strict):
    """The MuJoCo plant (``forcectl.world.mujoco``): the robot built from the robot file,
    the contact calibrated to the scene's K_amb (5.6)."""

    timestep: Annotated[float, Field(ge=1e-5, allow_inf_nan=False, strict=True)] = 0.001
    """The engine's step [s], from 1e-5 s; it divides the cycle time into 2 steps or more."""
    drive: Literal["ideal", "computed_torque", "servo"] = "ideal"
    """How the engine's robot follows the command (``forcectl.world.mujoco.drive``):
    ``ideal``, inverse dynamics of the commanded acceleration, contact included (the
    thesis' ideal robot; only the contact is physical); ``computed_torque``, a
    torque-controlled arm: its model's inverse dynamics of the reference's acceleration
    plus PD feedback of ``bandwidth``, blind to the contact; ``servo``, joint position
    servos of ``bandwidth`` with gravity compensation (an industrial position-controlled
    arm). The last two yield under the contact's force."""
    bandwidth: Annotated[float, Field(gt=0, allow_inf_nan=False, strict=True)] = 25.0
    """The inner loop's natural frequency f [Hz] (``computed_torque``, ``servo``): gains
    ω² and 2ζω, ω = 2π f, each joint's scaled by its inertia for ``servo``. The engine
    applies the stiffness explicitly, a step at a time (computed torque its damping too;
    the servo's damping is implicit): ω · timestep ≤ 0.5 and 2ζω · timestep ≤ 1 (at most
    79.5 Hz at 1 ms, critically damped), well inside the step's stability."""
    damping_ratio: Annotated[float, Field(ge=0.1, le=4.0, allow_inf_nan=False, strict=True)] = 1.0
    """ζ of the inner loop, 0.1 to 4 (1: critically damped)."""
    impedance: Annotated[float, Field(ge=1e-4, le=0.9999, allow_inf_nan=False, strict=True)] = 0.001
    """The contact's impedance d of MuJoCo's ``solimp`` (flat), 1e-4 to 0.9999: the
    contact behaves as if a mass d / ((1 − d) w) sat on the surface, which the force
    reading sees as the tool's acceleration; keep it small. At 0.01 the Panda's wipe on
    the ``computed_torque`` drive chattered ±0.32 N, a cycle up and one down, the force
    loop closing on that term; at 0.001 it holds 3 N as on the other drives."""
    contact_damping: NonNegative = 0.0
    """A damper along the normal beside the spring [N·s/m] (5.6 has none)."""
    armature: NonNegative = 0.1
    """Rotor inertia added to each joint [kg·m²] (0: Pinocchio's mass matrix exactly)."""
    tool_radius: Annotated[float, Field(gt=0, le=0.05, allow_inf_nan=False, strict=True)] = 0.005
    """The tool-tip sphere's radius [m], its tip at the tool point."""
    tool_mass: Annotated[float, Field(ge=0, le=20, allow_inf_nan=False, strict=True)] = 0.0
    """The task arm's tool [kg], 0 to 20, its mass at the sphere's centre (0: massless,
    the contact's own force is the measured one). With mass, the measured force is a
    wrist force sensor's between the arm and the tool, compensated for the tool's weight
    and inertia (m g, m a) as F/T sensors' software does; the robot's dynamics carry the
    tool, which the controller's model (and the observer's) has not."""


class MujocoPlant(Strict):
    """``plant: {mujoco: {…}}`` (or ``plant: mujoco``, every option its default)."""

    mujoco: MujocoOptions = MujocoOptions()
    """The engine's options (``{}``: every one its default)."""


def _plant_form(plant: Any) -> str | None:
    """``kinematic`` (the name), or a mapping: the MuJoCo plant's (``mujoco`` itself is
    made one before); any other name is no plant."""
    if isinstance(plant, str):
        return "kinematic" if plant == "kinematic" else None
    return "mujoco"


if TYPE_CHECKING:
    Plant = Literal["kinematic"] | MujocoPlant
else:
    Plant = Annotated[
        Union[  # noqa: UP007
            Annotated[Literal["kinematic"], Tag("kinematic")],
            Annotated[MujocoPlant, Tag("mujoco")],
        ],
        Discriminator(
            _plant_form,
            custom_error_type="plant",
            custom_error_message="a plant is 'kinematic' or 'mujoco' (or {mujoco: {…}}, "
            "its options)",
        ),
    ]
"""``kinematic``: the thesis' simulator (2.2–2.3, the spring of 5.6); or the MuJoCo plant."""


DRIVES: tuple[str, ...] = get_args(MujocoOptions.model_fields["drive"].annotation)
"""The MuJoCo plant's drives: ``ideal``, ``computed_torque``, ``servo``."""

PLANTS = ("kinematic", "mujoco")
"""The plants' names (``plant_kind``)."""


def plant_kind(plant: Plant) -> str:
    """The plant's name, of ``PLANTS``."""
    return plant if isinstance(plant, str) else "mujoco"
