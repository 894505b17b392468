"""The ``/problem`` channel: every cycle's ``HierarchicalProblem``, exactly, for replay.

Arrays travel as base64 of little-endian float64 (row-major for ``A``): bit-exact, ±inf
kept, and a fifth of the size of JSON numbers. ``forcectl compare solvers RUN_DIR``
decodes them and hands the very same problems to every backend.
"""

from __future__ import annotations

import base64
from typing import Any

import numpy as np

from forcectl.solvers.problem import HierarchicalProblem, Level
from forcectl.types import Vector


def _pack(a: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(a, dtype="<f8").tobytes()).decode("ascii")


def _unpack(text: str) -> Vector:
    return np.frombuffer(base64.b64decode(text), dtype="<f8").astype(float)


def encode_problem(problem: HierarchicalProblem) -> dict[str, Any]:
    """The message body (without ``t`` and ``phase``) of one problem."""
    return {
        "n_variables": problem.n_variables,
        "levels": [
            {
                "name": level.name,
                "rows": level.n_rows,
                "A": _pack(level.A),
                "lower": _pack(level.lower),
                "upper": _pack(level.upper),
            }
            for level in problem.levels
        ],
    }


def decode_problem(message: dict[str, Any]) -> HierarchicalProblem:
    """Inverse of ``encode_problem``; raises ``ValueError`` on a malformed message."""
    n = int(message["n_variables"])
    levels = []
    for entry in message["levels"]:
        rows = int(entry["rows"])
        A = _unpack(entry["A"])
        if A.size != rows * n:
            raise ValueError(f"level {entry['name']!r}: A has {A.size} values, expected {rows}×{n}")
        levels.append(
            Level(
                A.reshape(rows, n), _unpack(entry["lower"]), _unpack(entry["upper"]), entry["name"]
            )
        )
    return HierarchicalProblem(levels)
