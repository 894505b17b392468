"""Shared fixtures for the solver tests (problems and the reference in sibling modules)."""

from __future__ import annotations

import pytest

from forcectl.solvers.registry import available_solvers, get_solver

STRICT_HQP_BACKENDS = ("hqp-proxsuite", "hqp")
"""Backends that promise the exact strict-priority, least-norm semantics.

A new exact backend is tested against the reference by adding its name here.
"""


@pytest.fixture(params=[name for name in STRICT_HQP_BACKENDS if name in available_solvers()])
def backend(request: pytest.FixtureRequest):
    """A fresh instance of every installed strict-HQP backend."""
    return get_solver(request.param)


@pytest.fixture(params=available_solvers())
def backend_name(request: pytest.FixtureRequest) -> str:
    """The name of every installed backend, strict or not (``get_solver`` takes options)."""
    name: str = request.param
    return name
