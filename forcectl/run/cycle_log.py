"""What one control cycle writes to the log, as one row (``forcectl.recording.cycle_row``):
the joint state with the motor torques (6.1, ``forcectl.run.motor_torques``), the path
state, the tool in the surface frame with its reference and path error, the force and the
solver's figures (channels in ``forcectl.recording.schemas``)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from forcectl import _kernels
from forcectl.constraints import CycleContext
from forcectl.estimation.sensing import ForceReading
from forcectl.model.frames import FramePose, ToolState
from forcectl.model.kinematics import ArmKinematics, Kinematics
from forcectl.recording import cycle_row as rows
from forcectl.recording.cycle_row import CycleRow, RowLayout
from forcectl.recording.writer import MessageLog
from forcectl.run.motor_torques import MotorTorques
from forcectl.run.phase import PhaseRun
from forcectl.sim.plant import Plant
from forcectl.solvers import Solution
from forcectl.types import Vector


def path_error(run: PhaseRun, tool: ToolState, reference: Vector) -> float | None:
    """‖g(s) − p‖ over the phase's tracked position rows [m] (None when it has none);
    ``reference``: g(s) in the path's frame."""
    assert run.tracked_rows is not None
    if not run.tracked_rows.size:
        return None
    err = (reference - tool.x[:3])[run.tracked_rows]
    return math.sqrt(float(err @ err))  # numpy's norm takes three times as long


class CycleLog:
    """Fills a cycle's row (``CycleRow``) and hands it to the log; its τ from the applied
    acceleration (6.1) with ``torques``, or by the log (None: a log process fills them). A
    phase's rows share a layout: its name, levels and the joints."""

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

    def _row_for(self, run: PhaseRun) -> CycleRow:
        if run is not self._run or self._row is None:
            layout = RowLayout(
                self._layouts, run.phase.name, self.joints, tuple(run.phase.stack.names)
            )
            self._layouts += 1
            self._run, self._row = run, CycleRow(layout)
            target = run.phase.force_target
            bounds = (target.reference, target.lower, target.upper)
            bits = (rows.REFERENCE, rows.LOWER, rows.UPPER)
            self._target = (
                sum(bit for value, bit in zip(bounds, bits, strict=True) if value is not None),
                tuple(math.nan if v is None else v for v in bounds),
            )
        return self._row

    def write(
        self,
        t: float,
        plant: Plant,
        run: PhaseRun,
        ctx: CycleContext,
        kin: Kinematics,
        tool_arm: ArmKinematics,
        solution: Solution,
        reading: ForceReading,
        force: tuple[float, float, float],
        times: tuple[float, float, float, float],
        surface: FramePose,
        contact_force: Vector,
        reference: Vector | None,
        error: float | None,
    ) -> None:
        """``kin``: the cycle's kinematics, ``tool_arm`` its tool's; ``force``: (measured,
        true, depth along the normal); ``times``: model, constraints (with the planner),
        solve and the whole cycle [s]; ``contact_force``: the true contact's force on the
        tool [N, world]; ``reference``: g(s) in the path's frame (None in a joint move);
        ``error``: the path error (``path_error``)."""
        phase = run.phase
        row = self._row_for(run)
        d, n = row.data, len(phase.active)
        flags = 0
        np.copyto(row.position, plant.q)
        np.copyto(row.velocity, plant.qd)
        qdd = row.acceleration
        qdd.fill(0.0)
        qdd[phase.active] = solution.x[:n]
        np.copyto(row.contact_force, contact_force)
        if reading.torques is not None:
            flags |= rows.EFFORT
            np.copyto(row.effort, reading.torques)
        if ctx.path is not None:
            assert run.frame is not None and run.path is not None
            assert phase.speed_limits is not None
            frame = surface if phase.moving_surface else run.frame  # the path's frame now
            assert reference is not None  # g(s), in every path phase's cycle
            flags |= rows.PATH | rows.POSITION_REF
            _kernels.point_between(  # g(s) from the path's frame into the surface's
                reference, frame.position, frame.rotation, surface.position, surface.rotation,
                row.position_ref,
            )  # fmt: skip
            d[rows.PATH_VALUES] = (
                plant.s, plant.sd, float(solution.x[n]), ctx.path.s_ref, ctx.path.sd_ref,
                phase.speed_limits[0], run.path.s_end,
            )  # fmt: skip
        if error is not None:
            flags |= rows.PATH_ERROR
            d[rows.AT_PATH_ERROR] = error
        # the tool in the surface frame: its position (5.5) and XZX angles (5.3)
        _kernels.pose_in_frame(
            surface.position, surface.rotation, tool_arm.position, tool_arm.rotation,
            row.tool_position, row.orientation_xzx,
        )  # fmt: skip
        f_meas, f_true, depth = force
        target_flags, bounds = self._target
        flags |= target_flags
        d[rows.FORCE_VALUES] = (f_meas, f_true, *bounds, depth)
        if reading.tangential is not None:
            flags |= rows.TANGENTIAL
            np.copyto(row.tangential, reading.tangential)
        np.copyto(row.residuals, solution.residuals)
        d[rows.SOLVER_VALUES] = (*times, solution.stats.qp_solves)
        d[rows.HEAD] = (t, flags, rows.STATUS_INDEX[solution.status])
        if self.torques is not None:  # after q, q̇, q̈, the force and its size
            self.torques.fill(row, kin)
        self.log.write_cycle(row)
