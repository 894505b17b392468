"""What a result needs to be cited: forcectl's version and commit, and the versions of the
packages that compute it. Recorded in every log at run time (``run.session``) and shown by
the report, so a report rebuilt later still names what made the run."""

from __future__ import annotations

import functools
import platform
import subprocess
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

PACKAGES = ("pin", "proxsuite", "daqp", "osqp", "ruckig", "numpy", "mcap")
"""The distributions whose versions a run records (Pinocchio is ``pin``)."""

PLANT_PACKAGES = {"kinematic": (), "mujoco": ("mujoco",)}
"""The distributions a run on each plant records besides (the kinematic plant is
forcectl's own)."""


@functools.cache
def provenance() -> dict[str, str]:
    """``{"forcectl": …, "commit": …, "python": …, <package>: …}`` (strings)."""
    out = {"forcectl": _version("forcectl"), "python": platform.python_version()}
    commit = git_commit()
    if commit:
        out["commit"] = commit
    for name in PACKAGES:
        out[name] = _version(name)
    return out


def plant_provenance(plant: str) -> dict[str, str]:
    """The versions of what computes a run on ``plant`` (``kinematic``, ``mujoco``)."""
    return {name: _version(name) for name in PLANT_PACKAGES[plant]}


def _version(name: str) -> str:
    try:
        return version(name)
    except PackageNotFoundError:
        return "not installed"


def git_commit(root: Path | None = None) -> str:
    """The checkout's commit (``+modified`` with uncommitted changes to tracked files) when
    forcectl runs from a git checkout; empty otherwise."""
    root = root or Path(__file__).resolve().parents[1]
    if not (root / ".git").exists():
        return ""
    try:
        head = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""
    return f"{head}+modified" if dirty else head
