"""The import graph of ``forcectl/`` keeps the layering docs/architecture.md's Layout states.

Every module is parsed with ``ast`` and every import of it counts: at module level,
inside functions (still a dependency, only a later one) and under ``if TYPE_CHECKING:``
(never run, but a lower layer that names an upper one's type depends on it all the same:
it declares a protocol of what it needs instead, as ``model.kinematics.ToolFrames``).
Each module belongs to the component of ``LAYERS`` whose prefix names it most closely; a
component may import its own modules, the components of lower rows, and, within its row,
the others as long as no cycle forms. ``RULES`` add what the rows alone allow but the
design forbids.
"""

from __future__ import annotations

import ast
import sys
from collections.abc import Iterator
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "forcectl"

Row = tuple[tuple[str, tuple[str, ...]], ...]
"""A layer: its components, each a name and the module prefixes (below ``forcectl.``)
that are its modules."""

LAYERS: tuple[Row, ...] = (
    (("cli", ("cli",)),),  # the typer app: one module per group of commands
    (("api", ("api",)),),  # the Python API the commands call
    (  # the commands' workflows, one package each
        ("analyze", ("analyze",)),
        ("bench", ("bench",)),
        ("check", ("check",)),
        ("compare", ("compare",)),
        ("identify", ("identify",)),
        ("reproduce", ("reproduce",)),
    ),
    (("series", ("series",)),),  # sweeps and their executors
    (("run", ("run",)),),  # one run: the cycle loop, phases, its folder
    (("report", ("report",)),),  # what a run writes, and nothing below it
    (("recording", ("recording",)),),
    (("stack", ("stack", "joint_targets")),),  # the compiler: spec -> phases -> Stack
    (("world", ("world",)),),  # behind the seam: the kinematic simulator
    (("estimation", ("estimation",)),),  # sensing, observer, friction
    (("seam", ("world.seam",)),),  # what a world reports and takes
    (("task spec", ("spec", "spec.task", "spec.load", "spec.schema", "spec.keys")),),
    (  # the registries whose specs spec.task collects
        ("constraints", ("constraints",)),
        ("disturbances", ("world.disturbances",)),
    ),
    (("stability", ("stability",)),),  # the force loop's maths (4.20-4.30)
    (("model", ("model",)),),  # the robot model, kinematics, frames, the surface
    (("spec base", ("spec.base", "spec.robot", "spec.yamlload")),),  # what model reads
    (("solvers", ("solvers",)),),  # problem types, registry, backends
    (("neutral", ("types", "errors", "provenance", "_kernels", "")),),  # "": forcectl/__init__
)
"""The layers, highest first. A module belongs to the component whose prefix names it
most closely (``world.disturbances`` is not ``world``); docs/architecture.md's Layout states the
same order."""

NEUTRAL = ("types", "errors", "_kernels")
"""What a solver or the seam may import of forcectl besides its own package: the shared
types, the errors, and the compiled kernels, which sit below every layer (the problem
module's row check is one; a backend's own compiled core, as ``hqp``'s ``_lexqp``, is its
own package's)."""

RULES: tuple[tuple[str, tuple[str, ...], str], ...] = (
    ("constraints", ("solvers", "world", "seam", "disturbances"), "a constraint never "
     "imports a backend, the world or its disturbances (only the world knows them)"),
    ("disturbances", ("constraints",), "the world's disturbances know no constraint"),
    ("world", ("solvers",), "the world knows no solver: it takes the command"),
    ("seam", ("*",), "the seam is data and protocols: numpy and the neutral types"),
    ("solvers", ("*",), "a backend needs numpy, its solver package and the neutral types"),
)  # fmt: skip
"""(component, components it must not import, why) beyond the rows' order; ``*``: any
component but its own and the ``NEUTRAL`` modules."""

SOLVER_PACKAGES = frozenset({"numpy", "scipy", "daqp", "proxsuite", "osqp"})
"""What a solver module may import from outside forcectl and the standard library: numpy
(with scipy: its sparse matrices, which OSQP takes, and LAPACK), and the backends' solver
packages."""


def _modules() -> dict[str, Path]:
    """Every module of forcectl by dotted name (``""`` the package itself), compiled ones by
    their stubs."""
    found = {}
    for path in sorted(ROOT.rglob("*.py*")):
        if path.suffix not in (".py", ".pyi"):
            continue
        parts = list(path.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        found.setdefault(".".join(parts), path)
    return found


MODULES = _modules()


def _imported(module: str, path: Path) -> Iterator[tuple[str, int]]:
    """The absolute names ``module`` imports anywhere (a module's, or ``module.name`` for
    a name from a module) with their lines."""
    package = module if path.name.startswith("__init__") else module.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, node.lineno
        elif isinstance(node, ast.ImportFrom):
            source = node.module or ""
            if node.level:  # relative: from the package, up ``level - 1`` more
                base = ["forcectl", *package.split(".")] if package else ["forcectl"]
                base = base[: len(base) - node.level + 1]
                source = ".".join([*base, *([node.module] if node.module else [])])
            for alias in node.names:
                yield f"{source}.{alias.name}", node.lineno


def _target(name: str) -> str | None:
    """The forcectl module an imported name lives in (``None``: not forcectl's)."""
    if name != "forcectl" and not name.startswith("forcectl."):
        return None
    inner = name.removeprefix("forcectl").removeprefix(".")
    while inner not in MODULES:
        inner = inner.rpartition(".")[0]
    return inner


@cache
def graph() -> dict[str, dict[str, int]]:
    """``{module: {module it imports: line}}`` over forcectl's modules."""
    edges: dict[str, dict[str, int]] = {}
    for module, path in MODULES.items():
        out = edges.setdefault(module, {})
        for name, line in _imported(module, path):
            target = _target(name)
            if target is not None and target != module:
                out.setdefault(target, line)
    return edges


@cache
def external() -> dict[str, dict[str, int]]:
    """``{module: {top-level package outside forcectl: line}}``."""
    out: dict[str, dict[str, int]] = {}
    for module, path in MODULES.items():
        for name, line in _imported(module, path):
            if _target(name) is None:
                out.setdefault(module, {}).setdefault(name.split(".")[0], line)
    return out


def component(module: str) -> str:
    """The component of ``LAYERS`` whose prefix names ``module`` most closely."""
    best, length = None, -1
    for row in LAYERS:
        for name, prefixes in row:
            for prefix in prefixes:
                matches = prefix == "" or module == prefix or module.startswith(prefix + ".")
                if matches and len(prefix) > length:
                    best, length = name, len(prefix)
    assert best is not None, f"forcectl.{module} is in no layer"
    return best


ROW = {name: k for k, row in enumerate(LAYERS) for name, _ in row}


def _where(module: str, line: int) -> str:
    return f"{MODULES[module].relative_to(ROOT.parent)}:{line}"


def _cycle(edges: dict[str, set[str]]) -> list[str] | None:
    """One cycle of ``edges`` (its nodes, the first repeated last), or None."""
    state: dict[str, int] = {}  # 1 on the path, 2 done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(edges.get(node, ())):
            if state.get(nxt) == 1:
                return [*path[path.index(nxt) :], nxt]
            if nxt not in state and (found := visit(nxt)) is not None:
                return found
        path.pop()
        state[node] = 2
        return None

    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10 * len(MODULES)))
    for node in sorted(edges):
        if node not in state and (found := visit(node)) is not None:
            return found
    return None


def _package(module: str) -> str:
    """The package a module is in (its folder)."""
    path = MODULES[module]
    return module if path.name.startswith("__init__") else module.rpartition(".")[0]


def test_every_module_is_in_a_layer_and_every_component_is_used() -> None:
    """A new top-level package must be placed in ``LAYERS`` (and docs/architecture.md) on purpose,
    not fall through to the neutral catch-all; and a component names something."""
    top = {m.split(".")[0] for m in MODULES if m}
    named = {p.split(".")[0] for row in LAYERS for _, prefixes in row for p in prefixes}
    assert sorted(top - named) == []
    used = {component(m) for m in MODULES}
    assert sorted(set(ROW) - used) == []
    # and every prefix names a module (none is left over from a module since moved)
    stale = [
        prefix
        for row in LAYERS
        for _, prefixes in row
        for prefix in prefixes
        if prefix and not any(m == prefix or m.startswith(prefix + ".") for m in MODULES)
    ]
    assert stale == []


def test_no_cycle_between_components() -> None:
    edges: dict[str, set[str]] = {}
    for module, out in graph().items():
        for target in out:
            if component(target) != component(module):
                edges.setdefault(component(module), set()).add(component(target))
    assert _cycle(edges) is None


@pytest.mark.parametrize("package", sorted({_package(m) for m in MODULES}))
def test_no_cycle_inside_a_package(package: str) -> None:
    """Among a folder's own modules (two that import each other, if only for a type, are
    one piece in two files); a package importing its modules from its ``__init__`` is not
    a cycle unless one of them imports the ``__init__`` back."""
    inside = {m for m in MODULES if m != package and _package(m) == package} | {package}
    edges = {m: {t for t in graph()[m] if t in inside} for m in inside}
    assert _cycle(edges) is None


def test_imports_point_down_the_layers() -> None:
    wrong = [
        f"{_where(m, line)}: {component(m)} imports {component(t)} (forcectl.{t})"
        for m, out in graph().items()
        for t, line in out.items()
        if ROW[component(t)] < ROW[component(m)]
    ]
    assert wrong == []


@pytest.mark.parametrize("rule", RULES, ids=[r[0] for r in RULES])
def test_what_a_layer_never_imports(rule: tuple[str, tuple[str, ...], str]) -> None:
    name, forbidden, why = rule
    wrong = []
    for m, out in graph().items():
        if component(m) != name:
            continue
        for t, line in out.items():
            other = component(t)
            if other == name or ("*" in forbidden and t in NEUTRAL):
                continue
            if "*" in forbidden or other in forbidden:
                wrong.append(f"{_where(m, line)}: forcectl.{t} ({other})")
    assert wrong == [], why


def test_solvers_import_numpy_their_package_and_the_standard_library_only() -> None:
    allowed = SOLVER_PACKAGES | set(sys.stdlib_module_names)
    wrong = [
        f"{_where(m, line)}: {name}"
        for m, out in external().items()
        if component(m) == "solvers"
        for name, line in out.items()
        if name not in allowed
    ]
    assert wrong == []


def test_the_checker_sees_every_import(tmp_path: Path) -> None:
    """The parser itself: imports inside functions and for type checkers count, relative
    ones resolve against the package."""
    source = tmp_path / "mod.py"
    source.write_text(
        "from typing import TYPE_CHECKING\n"
        "if TYPE_CHECKING:\n"
        "    from forcectl.run import loop\n"
        "def f():\n"
        "    from forcectl.stack import compile_task\n"
        "from . import plan\n"
        "from ..model.frames import FramePose\n"
    )
    names = {name for name, _ in _imported("series.mod", source)}
    assert {
        "forcectl.run.loop",
        "forcectl.stack.compile_task",
        "forcectl.series.plan",
        "forcectl.model.frames.FramePose",
    } <= names
    assert _target("forcectl.model.frames.FramePose") == "model.frames"
    assert _target("numpy.linalg") is None
