"""Constraints whose rows compiled code writes (``cpp/kernels/rows.hpp``, ``clik.hpp``).

The stack's most used constraints (joint limits, CLIK, force, path tracking and limits,
joint-velocity minimisation) each add an entry to the phase's ``RowProgram``; the stack
sets the cycle's inputs once and one call writes every entry's rows into the block
(``Stack.problem``). Alone (``rows``, ``write``), such a constraint runs a program of its
own entry. The maths of each is in the kernel, with the equation numbers; its Python class
holds the parameters, the checks and what it declares.
"""

from __future__ import annotations

import abc

from forcectl._kernels import RowProgram
from forcectl.constraints.base import Constraint, CycleContext, RowBlock


class CompiledRows(Constraint):
    """A constraint whose rows a ``RowProgram`` entry writes."""

    @abc.abstractmethod
    def add_to(self, program: RowProgram, row: int, ctx: CycleContext) -> None:
        """Add this constraint's entry at ``row`` of the block; raises what ``write`` would
        for a context that lacks what it needs."""

    def write(self, ctx: CycleContext, out: RowBlock) -> None:
        program = RowProgram()
        self.add_to(program, 0, ctx)
        load_inputs(program, ctx)
        program.run(out.A, out.lower, out.upper)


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
