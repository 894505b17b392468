"""The backend registry: names, facts, availability, and the errors for unknown or missing
backends."""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import pkgutil

import pytest

from forcectl import solvers
from forcectl.errors import ForcectlError, SolverUnavailable
from forcectl.solvers import registry
from forcectl.solvers.registry import (
    BackendInfo,
    available_solvers,
    backend_info,
    get_solver,
    known_solvers,
    strict_solvers,
    unavailable_solvers,
)

MISSING = "forcectl_no_such_pkg"
"""A package name that no machine has."""


@pytest.fixture
def ghost(monkeypatch: pytest.MonkeyPatch) -> str:
    """A registered backend whose solver package is not installed."""
    entry = BackendInfo(
        name="ghost",
        module="forcectl.solvers.ghost",
        cls="GhostQP",
        packages=(MISSING,),
        install="pip install forcectl-ghost-solver",
        strict=False,
        color="tab:gray",
        semantics="a backend that is never installed",
        agreement_tol=1e-6,
    )
    monkeypatch.setitem(registry._BACKENDS, "ghost", entry)
    return "ghost"


def _backend_classes() -> dict[str, tuple[str, str]]:
    """``name: (module, class)`` of every class in a module of ``forcectl.solvers`` that has
    a ``name`` and a ``solve``: the backends, found without asking the registry."""
    found = {}
    for module_info in pkgutil.iter_modules(solvers.__path__, f"{solvers.__name__}."):
        try:
            module = importlib.import_module(module_info.name)
        except ImportError:  # a backend whose solver package is not installed here
            continue
        for cls in vars(module).values():
            if (
                inspect.isclass(cls)
                and cls.__module__ == module.__name__
                and isinstance(getattr(cls, "name", None), str)
                and callable(getattr(cls, "solve", None))
            ):
                found[cls.name] = (module.__name__, cls.__name__)
    return found


def test_every_backend_module_has_its_entry_and_every_entry_its_class():
    """A backend is one module plus one registry entry: neither without the other."""
    found = _backend_classes()
    missing = sorted(set(found) - set(known_solvers()))
    assert not missing, f"backends without a registry entry: {missing}"
    for name, (module, cls) in found.items():
        assert (backend_info(name).module, backend_info(name).cls) == (module, cls), name
    assert set(available_solvers()) <= set(found)


def test_known_solvers_are_every_entry_sorted():
    assert known_solvers() == sorted(info.name for info in registry._BACKENDS.values())


def test_available_solvers_are_known():
    assert set(available_solvers()) <= set(known_solvers())


def test_strict_solvers_are_the_strict_entries_in_table_order():
    expected = [info.name for info in registry._BACKENDS.values() if info.strict]
    assert expected and strict_solvers() == expected
    for name in known_solvers():
        assert backend_info(name).strict == (name in strict_solvers())


@pytest.mark.parametrize("name", known_solvers())
def test_every_backend_carries_its_facts(name):
    info = backend_info(name)
    assert info.name == name
    assert info.install.startswith("pip install ")
    for package in info.packages:
        assert package in info.install
    assert info.color.startswith("tab:")
    assert info.semantics and "\n" not in info.semantics
    assert 0.0 < info.agreement_tol <= 1e-5


def test_backends_have_distinct_colours():
    colours = [backend_info(name).color for name in known_solvers()]
    assert len(set(colours)) == len(colours)


def test_backend_info_is_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        backend_info("nullspace").strict = True  # type: ignore[misc]


def test_backend_info_of_an_unknown_name_lists_the_known_ones():
    with pytest.raises(SolverUnavailable) as info:
        backend_info("nope")
    assert "'nope'" in str(info.value)
    for name in known_solvers():
        assert name in str(info.value)


def test_the_table_is_keyed_by_each_entry_s_name():
    assert all(key == info.name for key, info in registry._BACKENDS.items())


def test_unknown_solver_names_the_known_ones():
    with pytest.raises(SolverUnavailable) as info:
        get_solver("nope")
    message = str(info.value)
    assert "'nope'" in message
    for name in known_solvers():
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
