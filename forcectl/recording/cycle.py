"""The log's messages other than a control cycle's row (``forcectl.recording.cycle_row``):
events, the joint state of a stop's braking, and recorded problems (schemas in
``forcectl.recording.schemas``)."""

from __future__ import annotations

from collections.abc import Sequence

from forcectl.recording.problems import encode_problem
from forcectl.recording.sink import write_joint_state
from forcectl.recording.writer import MessageLog
from forcectl.solvers import HierarchicalProblem
from forcectl.types import Vector


class CycleRecorder:
    """Writes events, joint states and problems; every message carries ``t`` [s] and the
    phase name."""

    def __init__(self, log: MessageLog, joint_names: Sequence[str]) -> None:
        self.log = log
        self.joint_names = list(joint_names)

    def event(self, t: float, phase: str, kind: str, message: str) -> None:
        self.log.write("/events", t, {"t": t, "phase": phase, "kind": kind, "message": message})

    def joint_state(
        self,
        t: float,
        phase: str,
        q: Vector,
        qd: Vector,
        qdd: Vector,
        effort: Vector | None = None,
        torque: Vector | None = None,
    ) -> None:
        write_joint_state(self.log, t, phase, self.joint_names, q, qd, qdd, effort, torque)

    def problem(self, t: float, phase: str, problem: HierarchicalProblem) -> None:
        """The cycle's problem, bit-exact (``--record-problems``)."""
        self.log.write("/problem", t, {"t": t, "phase": phase, **encode_problem(problem)})
