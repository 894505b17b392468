"""Backends by name: a static table of what forcectl knows about each (``BackendInfo``).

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
class BackendInfo:
    """Everything forcectl knows about a backend, in one place: where it lives, what it
    needs, and what ``compare``, ``bench``, the figures and the tests say about it."""

    name: str
    module: str
    cls: str
    """The backend class in ``module``."""
    packages: tuple[str, ...]
    """The packages it needs; it is available when every one of them imports."""
    install: str
    """The command that installs them."""
    strict: bool
    """Built for strict priority: ``hqp-daqp`` with its rows normalised inside each level
    and the limitation its module documents, ``cascade-osqp`` to OSQP's accuracy.
    ``nullspace`` and ``weighted`` are not; every backend says per solve, in its status,
    whether it could guarantee the hierarchy."""
    color: str
    """Its matplotlib colour, the same in every figure."""
    semantics: str
    """One paragraph: what its answer means, against the reference's."""
    agreement_tol: float
    """Per-level residual tolerance ``agreement_tol * (1 + r_ref)`` [row units] within which
    its answers must agree with the reference (Clarabel) where it promises the strict
    answer: the tests' bound, at least 10x the worst measured on their problems."""


_BACKENDS: dict[str, BackendInfo] = {
    info.name: info
    for info in (
        BackendInfo(
            name="hqp-proxsuite",
            module="forcectl.solvers.hqp_proxsuite",
            cls="ProxsuiteHQP",
            packages=("proxsuite", "scipy"),
            install="pip install proxsuite scipy",
            strict=True,
            color="tab:blue",
            semantics="the reference: strict priority, violations in row units (row weights "
            "inside a level count, 7.14), least-norm tie-break, every QP verified",
            # measured: residuals 4.4e-7 off (inside the reference's uncertainty allowance)
            agreement_tol=1e-6,
        ),
        BackendInfo(
            name="hqp",
            module="forcectl.solvers.hqp",
            cls="StrictHQP",
            packages=(),
            # built with forcectl itself (cpp/): needs a C++17 compiler and CMake
            install="pip install -e . (with a C++17 compiler and CMake on the machine)",
            strict=True,
            color="tab:brown",
            semantics="the reference's semantics in compiled code: strict priority, violations "
            "in row units (7.14), least-norm tie-break; a dense active set per level, "
            "warm-started from the previous cycle's working sets",
            agreement_tol=1e-6,
        ),
        BackendInfo(
            name="hqp-daqp",
            module="forcectl.solvers.hqp_daqp",
            cls="DaqpHQP",
            packages=("daqp",),
            install="pip install daqp",
            strict=True,
            color="tab:orange",
            semantics="DAQP's hierarchical mode: strict priority, but each row's slack is "
            "measured after normalising the row, so where a level conflicts, row weights inside "
            "it (7.14) have no effect; 'not honoured' counts the solves where a level was "
            "relaxed",
            # against the reference on the row-normalised problem: 4.8e-6 on robot_like seed 14,
            # whose reference uncertainty is 1e-4 (covered by the allowance), 2.5e-9 elsewhere
            agreement_tol=1e-6,
        ),
        BackendInfo(
            name="cascade-osqp",
            module="forcectl.solvers.cascade_osqp",
            cls="CascadeOSQP",
            packages=("osqp", "scipy"),
            install="pip install osqp scipy",
            strict=True,
            color="tab:green",
            semantics="one full QP per level (3.11–3.15) on OSQP: strict to OSQP's accuracy "
            "(about 1e-6 row units), at the cost of a QP per level",
            # ADMM with polishing: 8.2e-7 measured on OPTIMAL answers
            agreement_tol=1e-5,
        ),
        BackendInfo(
            name="nullspace",
            module="forcectl.solvers.nullspace",
            cls="NullSpaceProjection",
            packages=("scipy",),
            install="pip install scipy",
            strict=False,
            color="tab:red",
            semantics="projection (3.1–3.10), inequalities by saturation: exact only without "
            "saturation; a saturated row is never released, and higher levels' inequalities "
            "can break",
            # compared with the reference only when OPTIMAL (no saturation)
            agreement_tol=1e-6,
        ),
        BackendInfo(
            name="weighted",
            module="forcectl.solvers.weighted",
            cls="WeightedQP",
            packages=("proxsuite",),
            install="pip install proxsuite",
            strict=False,
            color="tab:purple",
            semantics="one weighted QP (3.16), level 0 hard: no strict hierarchy at all; lower "
            "levels trade against higher ones by the weight ratio",
            # never promises the strict answer: not compared with the reference
            agreement_tol=1e-6,
        ),
    )
}


def backend_info(name: str) -> BackendInfo:
    """The registry entry of ``name``; an unknown name raises ``SolverUnavailable``."""
    info = _BACKENDS.get(name)
    if info is None:
        known = ", ".join(sorted(_BACKENDS))
        raise SolverUnavailable(f"unknown solver {name!r}; known: {known}")
    return info


def strict_solvers() -> list[str]:
    """Names of the backends built for strict priority (``BackendInfo.strict``), installed
    or not, in table order."""
    return [name for name, info in _BACKENDS.items() if info.strict]


def _missing(entry: BackendInfo) -> str | None:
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
    entry = backend_info(name)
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
