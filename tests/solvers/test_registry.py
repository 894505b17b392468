"""The backend registry: names, availability, and the errors for unknown or missing backends."""

from __future__ import annotations

import dataclasses

import pytest

from forcectl.errors import ForcectlError, SolverUnavailable
from forcectl.solvers import registry
from forcectl.solvers.registry import (
    STRICT_BACKENDS,
    available_solvers,
    get_solver,
    known_solvers,
    unavailable_solvers,
)

FIVE = ["cascade-osqp", "hqp-daqp", "hqp-proxsuite", "nullspace", "weighted"]
MISSING = "forcectl_no_such_pkg"
"""A package name that no machine has."""


@pytest.fixture
def ghost(monkeypatch: pytest.MonkeyPatch) -> str:
    """A registered backend whose solver package is not installed."""
    entry = registry._Entry(
        "forcectl.solvers.ghost", "GhostQP", (MISSING,), "pip install forcectl-ghost-solver"
    )
    monkeypatch.setitem(registry._BACKENDS, "ghost", entry)
    return "ghost"


def test_known_solvers_lists_all_five_sorted():
    assert known_solvers() == FIVE


def test_available_solvers_are_known():
    assert set(available_solvers()) <= set(known_solvers())


def test_strict_backends_are_known_and_exclude_the_approximations():
    assert set(STRICT_BACKENDS) <= set(known_solvers())
    assert "nullspace" not in STRICT_BACKENDS
    assert "weighted" not in STRICT_BACKENDS


def test_unknown_solver_names_the_known_ones():
    with pytest.raises(SolverUnavailable) as info:
        get_solver("nope")
    message = str(info.value)
    assert "'nope'" in message
    for name in FIVE:
        assert name in message


def test_solver_unavailable_is_a_forcectl_error():
    assert issubclass(SolverUnavailable, ForcectlError)


def test_missing_package_is_not_available(ghost):
    assert ghost in known_solvers()
    assert ghost not in available_solvers()


def test_missing_package_raises_with_an_install_hint(ghost):
    with pytest.raises(SolverUnavailable) as info:
        get_solver(ghost)
    message = str(info.value)
    assert "pip install forcectl-ghost-solver" in message
    assert MISSING in message
    assert "'ghost'" in message


def test_installed_backend_whose_package_goes_missing(monkeypatch):
    """Availability follows the packages, not the backend module: give ``nullspace`` a
    missing second package and it is reported unavailable, with its own hint."""
    entry = dataclasses.replace(registry._BACKENDS["nullspace"], packages=("scipy", MISSING))
    monkeypatch.setitem(registry._BACKENDS, "nullspace", entry)
    assert "nullspace" not in available_solvers()
    assert MISSING in unavailable_solvers()["nullspace"]
    with pytest.raises(SolverUnavailable, match="pip install scipy"):
        get_solver("nullspace")


def test_a_backend_module_that_fails_to_import_is_unavailable_not_a_traceback(monkeypatch):
    """The declared packages import, but the backend module itself does not."""
    entry = dataclasses.replace(registry._BACKENDS["nullspace"], module="forcectl.solvers.nope")
    monkeypatch.setitem(registry._BACKENDS, "nullspace", entry)
    with pytest.raises(SolverUnavailable, match=r"forcectl\.solvers\.nope"):
        get_solver("nullspace")


def test_unavailable_solvers_say_what_is_missing_and_how_to_install(ghost):
    hints = unavailable_solvers()
    assert set(hints) == {ghost} | (set(known_solvers()) - set(available_solvers()) - {ghost})
    assert MISSING in hints[ghost] and "pip install forcectl-ghost-solver" in hints[ghost]


@pytest.mark.parametrize("name", available_solvers())
def test_get_solver_gives_a_fresh_backend_of_that_name(name):
    first, second = get_solver(name), get_solver(name)
    assert first is not second
    assert first.name == name


def test_get_solver_passes_options_to_the_backend():
    if "weighted" not in available_solvers():
        pytest.skip("weighted needs proxsuite")
    with pytest.raises(ValueError, match="WeightedQP: ratio must be > 0, got -1"):
        get_solver("weighted", ratio=-1.0)
