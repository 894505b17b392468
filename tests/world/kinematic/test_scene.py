"""The scene: a finite elastic plate (5.6), waviness (5.24–5.25) and the orientation error of
ch. 8, which only the simulator knows."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.api import load, shipped_task
from forcectl.model.euler import rpy_matrix
from forcectl.model.frames import FramePose
from forcectl.model.surface import Surface
from forcectl.spec.scene import SceneSpec
from forcectl.world.disturbances import DISTURBANCES
from forcectl.world.kinematic.contact import ElasticContact
from forcectl.world.kinematic.scene import Scene

K_AMB = 1000.0
PLATE = FramePose(np.array([0.7, 0.1, 0.9]), rpy_matrix(np.radians([10.0, 80.0, -20.0])))
"""A surface frame in the world, tilted on every axis."""


def scene(**disturbances: object) -> Scene:
    spec = {"surface": {"pose": {"position": [0, 0, 0]}, "stiffness": K_AMB}, **disturbances}
    return Scene(SceneSpec.model_validate(spec))


def world(local: list[float], frame: FramePose = PLATE) -> np.ndarray:
    """A point given in ``frame``'s coordinates, in the world."""
    return frame.position + frame.rotation @ np.array(local, dtype=float)


@pytest.mark.parametrize(
    ("local", "force"),
    [
        ([0.003, 0.0, 0.0], 3.0),  # (5.6): K_amb x_rel inside
        ([-0.001, 0.0, 0.0], 0.0),  # in front of the surface
        ([0.003, 0.199, -0.199], 3.0),  # inside the square plate
        ([0.003, 0.201, 0.0], 0.0),  # beside it (extent 0.2 m)
        ([0.003, 0.0, -0.201], 0.0),
        ([0.049, 0.0, 0.0], 49.0),  # within the thickness (0.05 m)
        ([0.051, 0.0, 0.0], 0.0),  # behind the plate
    ],
)
def test_the_plate_is_finite(local: list[float], force: float) -> None:
    contact = ElasticContact(K_AMB, extent=0.2, thickness=0.05)
    assert contact.force(np.array(local)) == pytest.approx(force, abs=1e-12)


def test_waviness_traces_5_24_along_a_circle_about_its_centre() -> None:
    """The height field's trace along a circle about its centre, starting on the centre's
    +y side, is Δ(s) = A cos(k s) sin(s) (5.24), s the circle's angle; the force adds it
    to the penetration (5.25)."""
    centre = np.array([-0.03, 0.02])
    s = scene(waviness={"amplitude": 0.004, "k": 3, "center": centre.tolist()})
    for radius in (0.01, 0.05):
        for sv in (0.0, 0.4, 1.3, 2.9, 4.0, 6.0):
            y, z = centre + radius * np.array([np.cos(sv), np.sin(sv)])
            height = 0.004 * np.cos(3 * sv) * np.sin(sv)  # (5.24)
            expected = K_AMB * max(0.002 + height, 0.0)  # (5.25)
            contact = s.true_contact(world([0.002, y, z]), PLATE, 0.0)
            assert contact.force == pytest.approx(expected, abs=1e-12)


def test_waviness_is_a_property_of_the_surface() -> None:
    """The same point of the surface has the same height at any time and along any line
    through it; the field is continuous across θ = ±π whatever k (sin θ = 0 there)."""
    s = scene(waviness={"amplitude": 0.005, "k": 2.5, "center": [0.0, 0.0]})
    p = world([0.001, 0.02, 0.03])
    forces = {s.true_contact(p, PLATE, t).force for t in (0.0, 1.0, 17.3)}
    assert len(forces) == 1
    above = s.true_contact(world([0.001, -0.02, 1e-9]), PLATE, 0.0).force
    below = s.true_contact(world([0.001, -0.02, -1e-9]), PLATE, 0.0).force
    assert above == pytest.approx(below, abs=1e-6) and above == pytest.approx(1.0, abs=1e-6)


def test_the_wave_centre_defaults_to_the_first_surface_circle_from_the_origin() -> None:
    """Default centre: (−r, 0), r the radius of the task's first circle on the surface, so
    a circle that starts at the surface origin rides (5.24)."""
    task = load(shipped_task("petri_dish"), ["scene.waviness={amplitude: 0.004, k: 2}"])
    world_scene = Scene.of(task.task.spec)
    (waves,) = world_scene.disturbances
    assert waves.center == (-0.01, 0.0)  # petri_dish's circle: radius 1 cm
    for sv in (0.3, 1.1, 2.0):
        y, z = -0.01 + 0.01 * np.cos(sv), 0.01 * np.sin(sv)
        expected = 0.004 * np.cos(2 * sv) * np.sin(sv)
        assert waves.height(np.array([0.0, y, z])) == pytest.approx(expected, abs=1e-12)


def test_orientation_error_rotates_the_true_surface_about_its_z_axis() -> None:
    """Rotated by θ about its own z, the true normal is n' = cos θ n + sin θ y of the nominal
    frame, so at nominal coordinates (x, y) the true penetration is x cos θ + y sin θ."""
    theta = np.radians(-8.0)
    s = scene(orientation_error={"z_deg": -8.0})
    for local in ([0.002, 0.03, 0.01], [0.004, -0.05, 0.02], [0.0, -0.02, 0.0]):
        x, y, _ = local
        expected = K_AMB * max(x * np.cos(theta) + y * np.sin(theta), 0.0)
        contact = s.true_contact(world(local), PLATE, 1.0)
        assert contact.force == pytest.approx(expected, abs=1e-9)
        n = PLATE.rotation[:, 0] * np.cos(theta) + PLATE.rotation[:, 1] * np.sin(theta)
        np.testing.assert_allclose(contact.normal, n, atol=1e-12)


def test_the_controller_keeps_the_nominal_surface() -> None:
    """Disturbances change the contact, not the surface frame the constraints are given."""
    spec = SceneSpec.model_validate(
        {"surface": {"pose": {"position": [0, 0, 0]}}, "orientation_error": {"z_deg": 30.0}}
    )
    nominal = Surface(spec.surface).pose(None)  # type: ignore[arg-type]  (fixed: no arm)
    np.testing.assert_array_equal(nominal.rotation, np.eye(3))
    assert len(Scene(spec).disturbances) == 1


def test_every_disturbance_is_a_scene_key() -> None:
    """The scene spec's keys are derived from the registry, not typed again."""
    assert set(DISTURBANCES) <= set(SceneSpec.model_fields)
    assert {"waviness", "orientation_error"} <= set(DISTURBANCES)
    assert not scene().disturbances
