"""Backends by name. Each module registers itself if its package imports."""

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
    package: str
    install: str


_BACKENDS: dict[str, _Entry] = {
    "hqp-proxsuite": _Entry(
        "forcectl.solvers.hqp_proxsuite", "ProxsuiteHQP", "proxsuite", "pip install proxsuite"
    ),
    "hqp-daqp": _Entry("forcectl.solvers.hqp_daqp", "DaqpHQP", "daqp", "pip install daqp"),
    "cascade-osqp": _Entry(
        "forcectl.solvers.cascade_osqp", "CascadeOSQP", "osqp", "pip install osqp"
    ),
    "nullspace": _Entry(
        "forcectl.solvers.nullspace", "NullSpaceProjection", "numpy", "pip install numpy"
    ),
    "weighted": _Entry(
        "forcectl.solvers.weighted", "WeightedQP", "proxsuite", "pip install proxsuite"
    ),
}

STRICT_BACKENDS = ("hqp-proxsuite", "cascade-osqp", "hqp-daqp")
"""Backends whose answer honours strict priority (``hqp-daqp`` with its rows normalised
inside each level); ``nullspace`` and ``weighted`` say per solve whether they could."""


def known_solvers() -> list[str]:
    """Every backend name, installed or not."""
    return sorted(_BACKENDS)


def available_solvers() -> list[str]:
    """Names of the backends whose solver package imports on this machine."""
    names = []
    for name, entry in _BACKENDS.items():
        try:
            importlib.import_module(entry.package)
        except ImportError:
            continue
        names.append(name)
    return names


def get_solver(name: str, **options: float | bool) -> Backend:
    """A fresh backend instance; unknown or missing backends raise ``SolverUnavailable``."""
    entry = _BACKENDS.get(name)
    if entry is None:
        raise SolverUnavailable(f"unknown solver {name!r}; known: {', '.join(sorted(_BACKENDS))}")
    try:
        importlib.import_module(entry.package)
    except ImportError as exc:
        raise SolverUnavailable(
            f"solver {name!r} needs the package {entry.package!r} ({exc}); "
            f"install it with: {entry.install}"
        ) from exc
    module = importlib.import_module(entry.module)
    backend: Backend = getattr(module, entry.cls)(**options)
    return backend
