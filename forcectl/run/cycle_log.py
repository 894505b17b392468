"""What a run writes to the log: each control cycle as one row
(``forcectl.recording.cycle_row``) — the joint state with the motor torques (6.1,
``forcectl.run.motor_torques``), the path state, the tool in the surface frame with its
reference and path error, the force and the solver's figures (channels in
``forcectl.recording.schemas``) — and the run's events, recorded problems and the joint
states of a stop's braking."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from forcectl import _kernels
from forcectl.constraints import ForceTarget
from forcectl.model.frames import ToolState
from forcectl.recording import cycle_row as rows
from forcectl.recording.cycle_row import CycleRow, RowLayout
from forcectl.recording.problems import encode_problem
from forcectl.recording.sink import write_joint_state
from forcectl.recording.writer import MessageLog
from forcectl.run.cycle import Cycle
from forcectl.run.motor_torques import MotorTorques
from forcectl.run.phase import PhaseRun
from forcectl.solvers import HierarchicalProblem
from forcectl.types import Vector


def path_error(run: PhaseRun, tool: ToolState, reference: Vector) -> float | None:
    """‖g(s) − p‖ over the phase's tracked position rows [m] (None when it has none);
    ``reference``: g(s) in the path's frame."""
    assert run.tracked_rows is not None
    if not run.tracked_rows.size:
        return None
    err = (reference - tool.x[:3])[run.tracked_rows]
    return math.sqrt(float(err @ err))  # numpy's norm takes three times as long


def _target_row(target: ForceTarget) -> tuple[int, tuple[float, ...]]:
    """A force target as the row has it: its flag bits, and (reference, lower, upper) [N],
    NaN where it has none."""
    bounds = (target.reference, target.lower, target.upper)
    bits = (rows.REFERENCE, rows.LOWER, rows.UPPER)
    return (
        sum(bit for value, bit in zip(bounds, bits, strict=True) if value is not None),
        tuple(math.nan if v is None else v for v in bounds),
    )


class CycleLog:
    """Fills a cycle's row (``CycleRow``) and hands it to the log; its τ from the applied
    acceleration (6.1) with ``torques``, or by the log (None: a log process fills them). A
    phase's rows share a layout: its name, levels and the joints. Events, problems and a
    stop's joint states are messages of their own; each carries ``t`` [s] and the phase."""

    def __init__(
        self, log: MessageLog, joints: Sequence[str], torques: MotorTorques | None
    ) -> None:
        self.log = log
        self.torques = torques
        self.joints = tuple(joints)
        self._run: PhaseRun | None = None
        self._row: CycleRow | None = None
        self._layouts = 0
        self._target: tuple[int, tuple[float, ...]] = (0, (math.nan,) * 3)
        """The phase's force target: its flag bits, and (reference, lower, upper), NaN
        where it has none."""
        self._profiled = False
        """The phase's target follows a profile: read every cycle."""

    def _row_for(self, run: PhaseRun) -> CycleRow:
        if run is not self._run or self._row is None:
            layout = RowLayout(
                self._layouts, run.phase.name, self.joints, tuple(run.phase.stack.names)
            )
            self._layouts += 1
            self._run, self._row = run, CycleRow(layout)
            self._target = _target_row(run.phase.force_target)
            self._profiled = run.phase.force_profiled
        return self._row

    def event(self, t: float, phase: str, kind: str, message: str) -> None:
        self.log.write("/events", t, {"t": t, "phase": phase, "kind": kind, "message": message})

    def problem(self, t: float, phase: str, problem: HierarchicalProblem) -> None:
        """The cycle's problem, bit-exact (``--record-problems``)."""
        self.log.write("/problem", t, {"t": t, "phase": phase, **encode_problem(problem)})

    def braking(self, t: float, phase: str, q: Vector, qd: Vector, qdd: Vector) -> None:
        """The joint state of one step of a stop's braking."""
        write_joint_state(self.log, t, phase, list(self.joints), q, qd, qdd, None, None)

    def write(self, run: PhaseRun, cycle: Cycle) -> None:
        """One cycle of ``run``'s phase. The true force is the world's truth; where it has
        none (a robot, not a simulator) it is NaN, and the contact force the motor torques
        take is the force sensor's (none without one)."""
        seen, sensed, decision, times = cycle.seen, cycle.sensed, cycle.decision, cycle.times
        phase, ctx, solution = run.phase, decision.ctx, decision.solution
        assert solution is not None
        reading = sensed.reading
        surface = sensed.surface
        row = self._row_for(run)
        d, n = row.data, len(phase.active)
        flags = 0
        np.copyto(row.position, seen.q)
        np.copyto(row.velocity, seen.qd)
        qdd = row.acceleration
        qdd.fill(0.0)
        qdd[phase.active] = solution.x[:n]
        truth = seen.truth
        if truth is not None:
            np.copyto(row.contact_force, truth.on_tool)
            f_true = truth.contact.force
            flags |= rows.TRUTH
            d[rows.AT_TRUTH] = (truth.penetration, truth.surface_height)
            if truth.tracking_error is not None:
                flags |= rows.TRACKING
                np.copyto(row.tracking_error, truth.tracking_error)
        else:
            f_true = math.nan
            if seen.contact is not None:
                np.copyto(row.contact_force, seen.contact.on_tool)
            else:
                row.contact_force.fill(0.0)
        if reading.torques is not None:
            flags |= rows.EFFORT
            np.copyto(row.effort, reading.torques)
        if ctx.path is not None:
            assert run.frame is not None and run.path is not None
            assert phase.speed_limits is not None
            frame = surface if phase.moving_surface else run.frame  # the path's frame now
            reference = decision.reference
            assert reference is not None  # g(s), in every path phase's cycle
            flags |= rows.PATH | rows.POSITION_REF
            _kernels.point_between(  # g(s) from the path's frame into the surface's
                reference, frame.position, frame.rotation, surface.position, surface.rotation,
                row.position_ref,
            )  # fmt: skip
            d[rows.PATH_VALUES] = (
                run.s, run.sd, float(solution.x[n]), ctx.path.s_ref, ctx.path.sd_ref,
                phase.speed_limits[0], run.path.s_end,
            )  # fmt: skip
        if decision.error is not None:
            flags |= rows.PATH_ERROR
            d[rows.AT_PATH_ERROR] = decision.error
        # the tool in the surface frame: its position (5.5) and XZX angles (5.3)
        tool = sensed.tool
        _kernels.pose_in_frame(
            surface.position, surface.rotation, tool.position, tool.rotation,
            row.tool_position, row.orientation_xzx,
        )  # fmt: skip
        if self._profiled:  # a force profile: this cycle's reference and bounds
            self._target = _target_row(phase.current_force_target())
        target_flags, bounds = self._target
        flags |= target_flags
        d[rows.FORCE_VALUES] = (reading.normal, f_true, *bounds, sensed.normal.depth)
        estimating = phase.estimating
        if estimating is not None:
            estimate = estimating.estimate
            assert estimate is not None
            flags |= rows.ESTIMATE
            d[rows.ESTIMATE_VALUES] = (
                estimate.K, estimate.low, estimate.high, estimating.delta1,
                estimating.pole_radius, int(estimate.last),
            )  # fmt: skip
        if reading.tangential is not None:
            flags |= rows.TANGENTIAL
            np.copyto(row.tangential, reading.tangential)
        np.copyto(row.residuals, solution.residuals)
        d[rows.SOLVER_VALUES] = (
            times.model,
            times.constraints,
            times.solve,
            times.total,
            solution.stats.qp_solves,
        )
        d[rows.HEAD] = (cycle.t, flags, rows.STATUS_INDEX[solution.status])
        if self.torques is not None:  # after q, q̇, q̈, the force and its size
            self.torques.fill(row, sensed.kin)
        self.log.write_cycle(row)
