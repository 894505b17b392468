"""A soft patch on the kinematic plant: within the disc the spring of (5.6) is K_patch, out
of it K_amb, over the rim the linear blend between them, the expected stiffness computed
here from the patch's geometry. The truth's penetration stays the tool's depth whatever the
stiffness; the task loader locates a bad patch; its default centre is the point of the
task's circle opposite its start, found from the circle path itself."""

from __future__ import annotations

import math

import numpy as np
import pytest

from forcectl.api import load, shipped_task
from forcectl.errors import SpecError
from forcectl.model.euler import rpy_matrix
from forcectl.model.frames import FramePose
from forcectl.model.surface import Surface
from forcectl.run.paths import Circle
from forcectl.spec.load import load_task
from forcectl.spec.scene import SceneSpec, SurfaceSpec
from forcectl.world.kinematic.scene import Scene
from forcectl.world.kinematic.world import KinematicWorld
from tests.locations import TASKS, line_of
from tests.world.pressing import CASES, pressing

K_AMB, K_PATCH, DEPTH = 1000.0, 300.0, 0.003
PLATE = FramePose(np.array([0.4, -0.2, 0.6]), rpy_matrix(np.radians([-15.0, 70.0, 30.0])))
"""A surface frame in the world, tilted on every axis."""
WIPE = TASKS / "wipe_circle.yaml"


def scene(surface: SurfaceSpec | None = None, **disturbances: object) -> Scene:
    plate = surface or {"pose": {"position": [0, 0, 0]}, "stiffness": K_AMB}
    return Scene(SceneSpec.model_validate({"surface": plate, **disturbances}))


def world(local: list[float]) -> np.ndarray:
    """A point given in the plate's coordinates, in the world."""
    return PLATE.position + PLATE.rotation @ np.array(local, dtype=float)


def blend(rho: float, radius: float, edge: float) -> float:
    """K at a distance ``rho`` [m] from the centre: K_patch out to radius − edge/2, K_amb
    from radius + edge/2, the straight line between the two points in between."""
    inner, outer = radius - edge / 2, radius + edge / 2
    if rho <= inner:
        return K_PATCH
    if rho >= outer:
        return K_AMB
    return K_PATCH + (K_AMB - K_PATCH) * (rho - inner) / (outer - inner)


@pytest.mark.parametrize("edge", [0.0, 0.004])
@pytest.mark.parametrize(
    "rho", [0.0, 0.005, 0.0179, 0.0185, 0.019, 0.0199, 0.0201, 0.021, 0.0215, 0.03, 0.19]
)
def test_the_spring_is_the_patch_within_the_surface_without_and_the_blend_on_the_rim(
    rho: float, edge: float
) -> None:
    centre = (0.03, -0.04)
    s = scene(
        soft_patch={"stiffness": K_PATCH, "center": list(centre), "radius": 0.02, "edge": edge}
    )
    for angle in (0.0, 2.0, 4.5):  # any direction from the centre
        y, z = centre[0] + rho * math.cos(angle), centre[1] + rho * math.sin(angle)
        if abs(y) > 0.2 or abs(z) > 0.2:
            continue  # off the plate
        touched = s.touch(world([DEPTH, y, z]), PLATE, 0.0)
        K = blend(rho, 0.02, edge)
        assert touched.stiffness == pytest.approx(K, rel=1e-9)
        assert touched.contact.force == pytest.approx(K * DEPTH, rel=1e-9)  # (5.6)
        assert touched.depth == pytest.approx(DEPTH, abs=1e-15)


def test_the_step_rim_is_inside_the_patch_and_the_contact_keeps_the_surface_stiffness() -> None:
    s = scene(soft_patch={"stiffness": K_PATCH, "center": [0.0, 0.0], "radius": 0.02})
    assert s.touch(world([DEPTH, 0.0, 0.02 - 1e-9]), PLATE, 0.0).stiffness == K_PATCH
    assert s.touch(world([DEPTH, 0.0, 0.02 + 1e-9]), PLATE, 0.0).stiffness == K_AMB
    assert s.contact.stiffness == K_AMB  # the plate's own K_amb: the nominal spring


def test_a_patch_on_a_wavy_surface_presses_its_stiffness_on_the_height() -> None:
    """Waviness adds Δ to the depth (5.25), the patch sets K: f = K_patch (x_rel + Δ)."""
    s = scene(
        waviness={"amplitude": 0.001, "k": 2, "center": [0.0, 0.0]},
        soft_patch={"stiffness": K_PATCH, "center": [0.0, 0.01], "radius": 0.02},
    )
    y, z = 0.004, 0.012
    theta = math.atan2(z, y)
    height = 0.001 * math.cos(2 * theta) * math.sin(theta)  # (5.24)
    touched = s.touch(world([DEPTH, y, z]), PLATE, 0.0)
    assert touched.height == pytest.approx(height, abs=1e-15)
    assert touched.contact.force == pytest.approx(K_PATCH * (DEPTH + height), rel=1e-9)


def test_out_of_contact_there_is_no_force_in_the_patch() -> None:
    s = scene(soft_patch={"stiffness": K_PATCH, "center": [0.0, 0.0]})
    before = s.touch(world([-0.001, 0.0, 0.0]), PLATE, 0.0)
    assert before.contact.force == 0.0 and before.depth == 0.0 and before.stiffness == K_PATCH


@pytest.mark.parametrize("robot", sorted(CASES))
@pytest.mark.parametrize(
    ("centre", "edge", "K"),
    [
        ((0.01, 0.0), 0.0, K_PATCH),  # the tool 1 cm from the centre: inside
        ((0.0, 0.05), 0.0, K_AMB),  # 5 cm away: outside
        ((0.0, -0.022), 0.01, K_AMB + 0.3 * (K_PATCH - K_AMB)),  # 0.3 of the way in
    ],
    ids=["inside", "outside", "rim"],
)
def test_a_static_press_reads_the_local_spring(robot: str, centre, edge: float, K: float):
    """The tool of the home posture held DEPTH into the surface at its origin, the patch
    (radius 2 cm) placed about it: the plant's contact and truth."""
    name = CASES[robot]
    task = load(TASKS / f"{name}.yaml")
    surface = pressing(name, K_AMB, DEPTH)
    patch = {"stiffness": K_PATCH, "center": list(centre), "radius": 0.02, "edge": edge}
    plant = KinematicWorld(
        task.model,
        Surface(surface),
        scene(surface, soft_patch=patch),
        task.phases[0].joint_target,
        task.Ts,
        task.task.spec.task_arm,
    )
    seen = plant.observe()
    assert seen.contact is not None and seen.truth is not None
    assert seen.contact.force == pytest.approx(K * DEPTH, rel=1e-12)  # (5.6) with K there
    assert seen.truth.penetration == pytest.approx(DEPTH, abs=1e-15)  # not f / K_amb


def test_the_default_centre_is_on_the_circle_opposite_its_start() -> None:
    """wipe_circle's circle (5 cm) starts at the surface origin; half a turn along the
    circle path itself is the patch's default centre, and its radius is half the circle's."""
    task = load(WIPE, ["scene.soft_patch={stiffness: 300}"])
    (patch,) = Scene.of(task.task.spec).disturbances
    circle = Circle(start=np.zeros(3), radius=0.05, k=1.0, turns=1.0)
    opposite = circle.g(math.pi)
    assert patch.center == pytest.approx(tuple(opposite[1:]), abs=1e-15)
    assert patch.radius == pytest.approx(0.025)
    # the circle enters the patch where its distance to the centre is the radius
    inside = [s for s in np.linspace(0, 2 * math.pi, 721) if patch.share(circle.g(s)) == 1.0]
    assert min(inside) == pytest.approx(math.acos(-7 / 8), abs=0.01)  # 2 r²(1 + cos s) = (r/2)²
    assert max(inside) == pytest.approx(2 * math.pi - math.acos(-7 / 8), abs=0.01)
    petri = load(shipped_task("petri_dish"), ["scene.soft_patch={stiffness: 300}"])
    (patch,) = Scene.of(petri.task.spec).disturbances
    assert patch.center == pytest.approx((-0.02, 0.0)) and patch.radius == pytest.approx(0.005)


def test_without_a_circle_the_patch_is_at_the_origin() -> None:
    (patch,) = scene(soft_patch={"stiffness": K_PATCH}).disturbances
    assert patch.center == (0.0, 0.0) and patch.radius == 0.02 and patch.edge == 0.0


@pytest.mark.parametrize(
    ("patch", "where", "message"),
    [
        ("{stiffness: 0}", "soft_patch.stiffness", "greater than 0"),
        ("{stiffness: -300}", "soft_patch.stiffness", "greater than 0"),
        ("{stiffness: 300, radius: -0.01}", "soft_patch.radius", "greater than or equal to 0"),
        ("{stiffness: 300, edge: -0.001}", "soft_patch.edge", "greater than or equal to 0"),
        ("{radius: 0.01}", "soft_patch", "Field required"),  # the mapping that lacks it
        ("{stiffness: 300, centre: [0, 0]}", "soft_patch.centre", "did you mean 'center'?"),
    ],
)
def test_a_bad_patch_is_a_located_error(patch: str, where: str, message: str) -> None:
    """From --set, the error names the file at its ``scene:`` line (the deepest key the
    file has) and the field."""
    with pytest.raises(SpecError) as info:
        load_task(WIPE, [f"scene.soft_patch={patch}"])
    located = f"{WIPE}:{line_of(WIPE, 'scene:')}: scene.{where}: "
    assert str(info.value).startswith(located), str(info.value)
    assert message in str(info.value)


def test_a_bad_patch_in_the_file_points_at_its_line(tmp_path) -> None:
    text = WIPE.read_text().replace("../robots/", f"{TASKS.parent}/robots/")
    text = text.replace("  waviness: null", "  soft_patch:\n    stiffness: 300\n    edge: -0.002")
    path = tmp_path / "wipe_circle.yaml"
    path.write_text(text)
    with pytest.raises(SpecError) as info:
        load_task(path)
    assert str(info.value).startswith(f"{path}:{line_of(path, 'edge: -0.002')}: ")
    assert "scene.soft_patch.edge" in str(info.value)
