"""Constraints whose rows compiled code writes (``cpp/kernels/rows.hpp``, ``clik.hpp``).

The stack's most used constraints (joint limits, CLIK, force, path tracking and limits,
joint-velocity minimisation) each add an entry to the phase's ``RowProgram``; the stack
sets the cycle's inputs once and one call writes every entry's rows into the block
(``Stack.problem``). Alone (``rows``, ``write``), such a constraint runs a program of its
own entry. The maths of each is in the kernel, with the equation numbers; its Python class
holds the parameters, the checks and what it declares.

Parameters are shared by name, and read every cycle. A constraint owns its kernel's params
struct (``self.params``: a ``TrackingParams``, ``ForceParams``, ``PathLimitsParams`` or
``ClikParams``, whose fields the kernel, the binding and ``forcectl/_kernels.pyi`` name
alike); its parameters are ``Param`` attributes that live in that struct, and the
program's entry holds the struct itself, not a copy of its values. So a parameter set
inside a phase (``force.reference = 4.0``) is in the next cycle's rows, as it is for a
constraint written in Python, at no cost a cycle. Fixed per phase is what sets the entry's
place and size in the block (the joints, the CLIK's ``rows``, read-only); and, as for every
constraint, what it declares to the phase when the phase is compiled (``force_target`` for
the log and the constraints below it, ``path_speed_limits`` for the planner, ``describe``
for its level's name) is read then, once.
"""

from __future__ import annotations

import abc
import math
from collections.abc import Callable
from typing import Any, overload

from forcectl._kernels import RowProgram
from forcectl.constraints.base import Constraint, CycleContext, RowBlock


class CompiledRows(Constraint):
    """A constraint whose rows a ``RowProgram`` entry writes."""

    params: Any
    """Its kernel's params struct, which its entries read every cycle (``Param``); the
    constraints without parameters (joint limits, velocity minimisation) have none."""

    @abc.abstractmethod
    def add_to(self, program: RowProgram, row: int, ctx: CycleContext) -> None:
        """Add this constraint's entry at ``row`` of the block; raises what ``write`` would
        for a context that lacks what it needs."""

    def write(self, ctx: CycleContext, out: RowBlock) -> None:
        program = RowProgram()
        self.add_to(program, 0, ctx)
        load_inputs(program, ctx)
        program.run(out.A, out.lower, out.upper)


class Param:
    """A parameter of a ``CompiledRows`` kept in its params struct, in the field of its
    own name (or ``field``). Setting it checks the value as the constructor does: finite,
    or positive (``positive``), and ``check(constraint, value)`` where given."""

    def __init__(
        self,
        *,
        positive: bool = False,
        field: str | None = None,
        check: Callable[[Any, float], None] | None = None,
    ) -> None:
        self.positive = positive
        self.field = field or ""
        self.check = check
        self.name = ""

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name
        self.field = self.field or name

    @overload
    def __get__(self, obj: None, owner: type | None = None) -> Param: ...
    @overload
    def __get__(self, obj: CompiledRows, owner: type | None = None) -> float: ...
    def __get__(self, obj: CompiledRows | None, owner: type | None = None) -> Param | float:
        if obj is None:
            return self
        value: float = getattr(obj.params, self.field)
        return value

    def __set__(self, obj: CompiledRows, value: float) -> None:
        if not (math.isfinite(value) and (value > 0 or not self.positive)):
            what = "finite and positive" if self.positive else "finite"
            raise ValueError(f"{type(obj).__name__}: {self.name} must be {what}, got {value}")
        if self.check is not None:
            self.check(obj, value)
        setattr(obj.params, self.field, value)


def load_inputs(program: RowProgram, ctx: CycleContext) -> None:
    """The cycle's inputs of ``program``: the joints, and the path, the tool, the normal
    and the joint target where the phase has them."""
    program.set_joints(ctx.Ts, ctx.q, ctx.qd, ctx.q_lower, ctx.q_upper, ctx.qd_max, ctx.qdd_max)
    path = ctx.path
    if path is not None:
        g, G, dG = path.point
        program.set_path(path.s, path.sd, path.s_ref, path.sd_ref, g, G, dG, path.orientation_ref)
    tool = ctx.tool
    if tool is not None:
        program.set_tool(tool.J, tool.bias, tool.x, tool.xd)
    normal = ctx.normal
    if normal is not None:
        program.set_normal(normal.J, normal.bias, ctx.force)
    target = ctx.joint_target
    if target is not None:
        program.set_target(target.q_ref, target.qd_ref)
