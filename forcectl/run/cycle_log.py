"""What one control cycle writes to the log: the joint state with the motor torques (6.1),
the path state, the tool in the surface frame with its reference and path error, the force
and the solver's figures (channels in ``forcectl.recording.schemas``)."""

from __future__ import annotations

import math

import numpy as np

from forcectl import _kernels
from forcectl.constraints import CycleContext
from forcectl.estimation.sensing import ForceReading
from forcectl.model.dynamics import RobotDynamics
from forcectl.model.frames import FramePose, ToolState
from forcectl.model.kinematics import ArmKinematics
from forcectl.recording.cycle import CycleRecorder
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
    """Writes a cycle's messages through the recorder; τ from the applied acceleration."""

    def __init__(self, rec: CycleRecorder, dynamics: RobotDynamics, n_joints: int) -> None:
        self.rec = rec
        self.dynamics = dynamics
        self.n_joints = n_joints
        # the tool and its reference in the surface frame, by kernels into these arrays
        # (a message is encoded when written, so they are free again by the next cycle)
        self._position, self._xzx, self._reference = np.empty(3), np.empty(3), np.empty(3)

    def write(
        self,
        t: float,
        plant: Plant,
        run: PhaseRun,
        ctx: CycleContext,
        tool_arm: ArmKinematics,
        solution: Solution,
        reading: ForceReading,
        force: tuple[float, float, float],
        times: tuple[float, float, float, float],
        surface: FramePose,
        contact_external: np.ndarray,
        reference: Vector | None,
        error: float | None,
    ) -> None:
        """``force``: (measured, true, depth along the normal); ``contact_external``: the
        true contact's joint torques; ``reference``: g(s) in the path's frame (None in a
        joint move); ``error``: the path error (``path_error``)."""
        name, phase, rec = run.phase.name, run.phase, self.rec
        n = len(phase.active)
        qdd = np.zeros(self.n_joints)
        qdd[phase.active] = solution.x[:n]
        torque = self.dynamics.inverse_dynamics(plant.q, plant.qd, qdd) - contact_external
        rec.joint_state(t, name, plant.q, plant.qd, qdd, reading.torques, torque)
        ref_s = None
        if ctx.path is not None:
            assert run.frame is not None and run.path is not None
            assert phase.speed_limits is not None
            frame = surface if phase.moving_surface else run.frame  # the path's frame now
            assert reference is not None  # g(s), in every path phase's cycle
            ref_s = self._reference  # g(s) from the path's frame into the surface's
            _kernels.point_between(
                reference, frame.position, frame.rotation, surface.position, surface.rotation,
                ref_s,
            )  # fmt: skip
            rec.path(
                t,
                name,
                plant.s,
                plant.sd,
                float(solution.x[n]),
                ctx.path.s_ref,
                ctx.path.sd_ref,
                phase.speed_limits[0],
                run.path.s_end,
            )
        # the tool in the surface frame: its position (5.5) and XZX angles (5.3)
        _kernels.pose_in_frame(
            surface.position, surface.rotation, tool_arm.position, tool_arm.rotation,
            self._position, self._xzx,
        )  # fmt: skip
        rec.tool(t, name, self._position, self._xzx, ref_s, error)
        f_meas, f_true, depth = force
        target = phase.force_target
        rec.force(
            t, name, f_meas, f_true, target.reference, target.lower, target.upper, depth,
            reading.tangential,
        )  # fmt: skip
        rec.solver(t, name, solution, phase.stack.names, times)
