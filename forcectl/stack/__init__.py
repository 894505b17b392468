"""A task compiled: phases, each a stack of levels of constraint objects bound to the robot
and the scene, and the rows those write every cycle.

``compiler`` builds it from a validated task (``compile_task``, with the checks that need
the robot or the whole task); ``phase`` is what it builds (``CompiledTask``, ``Phase``,
which the run loop reads); ``layout`` is a phase's stack and its block of rows every cycle
(``Stack.problem``).
"""

from forcectl.stack.compiler import DEFAULT_JOINT_MOVE_STACK, compile_task
from forcectl.stack.layout import CompiledLevel, Stack
from forcectl.stack.phase import CompiledTask, Phase

__all__ = [
    "DEFAULT_JOINT_MOVE_STACK",
    "CompiledLevel",
    "CompiledTask",
    "Phase",
    "Stack",
    "compile_task",
]
