"""Backends by name: a static table of where each lives and which packages it needs.

A backend is available when every package it needs imports; ``get_solver`` on one that
is not raises ``SolverUnavailable`` with the install command, never an ``ImportError``
from somewhere else.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Protocol

from forcectl.errors import SolverUnavailable
from forcectl.solvers.problem import HierarchicalProblem, Solution, Vector


class Backend(Protocol):
    name: str

    def solve(self, problem: HierarchicalProblem, warm_start: Vector | None = None) -> Solution: ...


@dataclass(frozen=True)
class _Entry:
    module: str
    cls: str
    packages: tuple[str, ...]
    install: str


_BACKENDS: dict[str, _Entry] = {
    "hqp-proxsuite": _Entry(
        "forcectl.solvers.hqp_proxsuite",
        "ProxsuiteHQP",
        ("proxsuite", "scipy"),
        "pip install proxsuite scipy",
    ),
    "hqp-daqp": _Entry("forcectl.solvers.hqp_daqp", "DaqpHQP", ("daqp",), "pip install daqp"),
    "cascade-osqp": _Entry(
        "forcectl.solvers.cascade_osqp",
        "CascadeOSQP",
        ("osqp", "scipy"),
        "pip install osqp scipy",
    ),
    "nullspace": _Entry(
        "forcectl.solvers.nullspace", "NullSpaceProjection", ("scipy",), "pip install scipy"
    ),
    "weighted": _Entry(
        "forcectl.solvers.weighted", "WeightedQP", ("proxsuite",), "pip install proxsuite"
    ),
}

STRICT_BACKENDS = ("hqp-proxsuite", "cascade-osqp", "hqp-daqp")
"""Backends built for strict priority: ``hqp-daqp`` with its rows normalised inside each
level and the limitation its module documents, ``cascade-osqp`` to OSQP's accuracy.
``nullspace`` and ``weighted`` are not; every backend says per solve, in its status,
whether it could guarantee the hierarchy."""


def _missing(entry: _Entry) -> str | None:
    """The first package of ``entry`` that does not import, with the reason; else None."""
    for package in entry.packages:
        try:
            importlib.import_module(package)
        except ImportError as exc:
            return f"{package!r} ({exc})"
    return None


def known_solvers() -> list[str]:
    """Every backend name, installed or not."""
    return sorted(_BACKENDS)


def available_solvers() -> list[str]:
    """Names of the backends whose packages import on this machine (table order)."""
    return [name for name, entry in _BACKENDS.items() if _missing(entry) is None]


def unavailable_solvers() -> dict[str, str]:
    """Backends that cannot run here, each with what is missing and how to install it."""
    out = {}
    for name, entry in _BACKENDS.items():
        missing = _missing(entry)
        if missing is not None:
            out[name] = f"needs {missing}; install with: {entry.install}"
    return out


def get_solver(name: str, **options: float | bool) -> Backend:
    """A fresh backend instance; unknown or missing backends raise ``SolverUnavailable``."""
    entry = _BACKENDS.get(name)
    if entry is None:
        raise SolverUnavailable(f"unknown solver {name!r}; known: {', '.join(sorted(_BACKENDS))}")
    missing = _missing(entry)
    if missing is None:
        try:
            module = importlib.import_module(entry.module)
        except ImportError as exc:  # a package the backend imports beyond its declared ones
            missing = f"a package of {entry.module} ({exc})"
    if missing is not None:
        raise SolverUnavailable(
            f"solver {name!r} needs {missing}; install it with: {entry.install}"
        )
    backend: Backend = getattr(module, entry.cls)(**options)
    return backend
