"""MuJoCo as the plant behind the seam (``forcectl.world.seam``): the robot built from
forcectl's own reduced Pinocchio model (``model``), the tool–surface contact calibrated to
the thesis' spring (``contact``, 5.6), and ``MujocoWorld`` (``world``), which integrates
each cycle's command into a reference and drives the engine onto it (``drive``).

MuJoCo is an optional dependency (``pip install 'forcectl[mujoco]'``): nothing here imports
it at module level but the modules that need it, and ``available()`` says whether it is
installed without importing it.
"""

from __future__ import annotations

import importlib.util

INSTALL = "pip install 'forcectl[mujoco]'"
"""The command that installs what the MuJoCo plant needs."""


def available() -> bool:
    """Whether the ``mujoco`` package is installed (not imported: that takes ~0.1 s)."""
    return importlib.util.find_spec("mujoco") is not None
