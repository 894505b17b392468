"""The MuJoCo plant's tests need MuJoCo (the ``mujoco`` extra, which ``dev`` includes)."""

from __future__ import annotations

import pytest

pytest.importorskip("mujoco", reason="the MuJoCo plant needs pip install 'forcectl[mujoco]'")
