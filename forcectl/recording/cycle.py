"""One cycle's messages on the log's channels (schemas in ``forcectl.recording.schemas``)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from forcectl.recording.problems import encode_problem
from forcectl.recording.ros2 import encode_joint_state
from forcectl.recording.writer import ROS_JOINT_STATES, MessageLog
from forcectl.solvers import HierarchicalProblem, Solution
from forcectl.types import Vector


class CycleRecorder:
    """Writes the per-cycle channels; every message carries ``t`` [s] and the phase name."""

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
        self.log.write(
            "/joint_state",
            t,
            {
                "t": t,
                "phase": phase,
                "name": self.joint_names,
                "position": q,
                "velocity": qd,
                "acceleration": qdd,
                "effort": effort,
                "torque": torque,
            },
        )
        self.log.write_raw(
            ROS_JOINT_STATES, t, encode_joint_state(t, self.joint_names, q, qd, effort)
        )

    def path(
        self,
        t: float,
        phase: str,
        s: float,
        sd: float,
        sdd: float,
        s_ref: float,
        sd_ref: float,
        sd_max: float,
        s_end: float,
    ) -> None:
        self.log.write(
            "/path",
            t,
            {
                "t": t,
                "phase": phase,
                "s": s,
                "sd": sd,
                "sdd": sdd,
                "s_ref": s_ref,
                "sd_ref": sd_ref,
                "sd_max": sd_max,
                "s_end": s_end,
            },
        )

    def tool(
        self,
        t: float,
        phase: str,
        position: Vector,
        orientation_xzx: Vector,
        position_ref: Vector | None,
        path_error: float | None,
    ) -> None:
        self.log.write(
            "/tool",
            t,
            {
                "t": t,
                "phase": phase,
                "position": position,
                "orientation_xzx": orientation_xzx,
                "position_ref": position_ref,
                "path_error": path_error,
            },
        )

    def force(
        self,
        t: float,
        phase: str,
        measured: float,
        true: float,
        reference: float | None,
        lower: float | None,
        upper: float | None,
        depth: float,
        tangential: Vector | None = None,
    ) -> None:
        self.log.write(
            "/force",
            t,
            {
                "t": t,
                "phase": phase,
                "measured": measured,
                "true": true,
                "reference": reference,
                "lower": lower,
                "upper": upper,
                "depth": depth,
                "tangential": tangential,
            },
        )

    def solver(
        self,
        t: float,
        phase: str,
        solution: Solution,
        levels: Sequence[str],
        times: tuple[float, float, float, float],
    ) -> None:
        """``times``: model, constraints (with the planner), solve and the whole cycle [s]."""
        t_model, t_constraints, t_solve, t_total = times
        residuals = solution.residuals
        self.log.write(
            "/solver",
            t,
            {
                "t": t,
                "phase": phase,
                "status": solution.status.value,
                "levels": list(levels),
                "residuals": residuals
                if np.isfinite(residuals).all()
                else np.where(np.isfinite(residuals), residuals, -1.0),
                "model_time": t_model,
                "constraints_time": t_constraints,
                "solve_time": t_solve,
                "cycle_time": t_total,
                "qp_solves": float(solution.stats.qp_solves),
            },
        )

    def problem(self, t: float, phase: str, problem: HierarchicalProblem) -> None:
        """The cycle's problem, bit-exact (``--record-problems``)."""
        self.log.write("/problem", t, {"t": t, "phase": phase, **encode_problem(problem)})
