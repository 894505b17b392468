"""One module per scene disturbance: its spec (a key under ``scene:``) and its effect.

Adding a disturbance: a new module here whose class is decorated with ``@register``, and
its name in the import line below (which is what registers it).
"""

from forcectl.world.disturbances import (  # noqa: F401  (importing a module registers it)
    orientation_error,
    soft_patch,
    waviness,
)
from forcectl.world.disturbances.base import (
    DISTURBANCES,
    Disturbance,
    DisturbanceSpec,
    SceneGeometry,
)

__all__ = ["DISTURBANCES", "Disturbance", "DisturbanceSpec", "SceneGeometry"]
