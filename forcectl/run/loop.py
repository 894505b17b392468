"""The phase state machine and the cycle loop (ch. 2, §5.1): one ``Runner.run()`` per run.

Every cycle: kinematics -> sensing -> phase events -> planner -> constraint rows ->
hierarchical QP -> plant integration, recorded as it goes. The log is always finalised:
also on a solver failure (the robot is braked to rest first), Ctrl-C, or a crash.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import time
import traceback
from collections.abc import Callable

import numpy as np

from forcectl.constraints import CycleContext, JointTarget, PathState
from forcectl.estimation.sensing import ForceReading
from forcectl.model.dynamics import RobotDynamics
from forcectl.model.frames import FramePose, NormalKinematics, ToolState, tool_state
from forcectl.model.kinematics import ArmKinematics, Kinematics
from forcectl.recording.cycle import CycleRecorder
from forcectl.recording.writer import MessageLog
from forcectl.run.contact import (
    contact_jacobian,
    joint_dynamics,
    surface_motion,
    tracked_tool,
)
from forcectl.run.cycle_log import CycleLog, path_error
from forcectl.run.monitor import stall_message
from forcectl.run.motor_torques import MotorTorques
from forcectl.run.outcome import (
    EXIT_CRASH,
    EXIT_FAULT,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_TERMINATED,
    Outcome,
    Progress,
    RunProgress,
)
from forcectl.run.phase import PhaseRun, enter_phase, until_text
from forcectl.run.planner import PlannedStep
from forcectl.run.signals import Terminated
from forcectl.sim.plant import Plant
from forcectl.sim.torques import JointTorqueSensor
from forcectl.solvers import Backend, InvalidLevel, Solution, SolveStatus
from forcectl.stack import CompiledTask, Phase
from forcectl.types import Matrix, Vector


class _Abort(Exception):
    def __init__(self, kind: str, message: str) -> None:
        super().__init__(message)
        self.kind = kind


class Runner:
    def __init__(
        self,
        task: CompiledTask,
        log: MessageLog,
        solver: Backend,
        progress: Progress | None = None,
        should_stop: Callable[[], bool] | None = None,
        record_problems: bool = False,
        time_limit: float | None = None,
    ) -> None:
        self.task = task
        self.record_problems = record_problems
        self.time_limit = time_limit
        self.spec = task.task.spec
        self.model = task.model
        self.Ts = task.Ts
        self.solver = solver
        self.progress = progress
        self.should_stop = should_stop
        self.scene = task.scene
        self.plant = Plant(task.q0, self.Ts)
        self.t = 0.0
        """Simulated time [s]: the plant's steps times Ts (a cycle that only switches
        phase does not step the plant, so it does not advance the clock)."""
        self.steps = 0
        self.arm = self.spec.task_arm
        holder = task.surface.spec.held_by
        self.holder = None if holder == self.arm else holder
        """The arm that holds the surface (None: a fixed surface), which feels −f."""
        self.warnings: list[str] = []
        self.rec = CycleRecorder(log, self.model.names)
        dynamics = RobotDynamics(self.model) if task.sensing.needs_torques else None
        self.torque_sensor = (
            None if dynamics is None else JointTorqueSensor.simulating(task.sensing, dynamics)
        )
        self.sensing = task.sensing.start(dynamics, self.arm, self.Ts)
        self.dynamics = RobotDynamics(self.model)
        """The controller's and the log's (6.1): torque rows, and τ on /joint_state."""
        torques = MotorTorques(self.dynamics, self.arm, self.holder)
        self.cycle_log = CycleLog(
            log, self.model.names, None if log.fills_torques(torques.recipe) else torques
        )
        self.reading = ForceReading(0.0)
        self._read_at: float | None = None

    # --- events ------------------------------------------------------------------------

    def _event(self, kind: str, message: str, phase: str) -> None:
        self.rec.event(self.t, phase, kind, message)

    def _warn(self, message: str, phase: str) -> None:
        self.warnings.append(message)
        self._event("warning", message, phase)

    def _enter(self, phase: Phase) -> PhaseRun:
        run = enter_phase(self.task, phase, self.plant, self.t)
        self._event(
            "phase_start",
            f"phase {phase.index + 1}/{len(self.task.phases)} '{phase.name}'",
            phase.name,
        )
        return run

    # --- the loop ----------------------------------------------------------------------

    def run(self) -> Outcome:
        phases = self.task.phases
        try:
            index = 0
            run = self._enter(phases[0])
            cycle = 0
            while True:
                if self.should_stop is not None and self.should_stop():
                    raise KeyboardInterrupt
                done, run, index = self._cycle(run, index, cycle)
                if done:
                    break
                cycle += 1
            self._event("run_end", "all phases done", phases[-1].name)
            return Outcome("completed", EXIT_OK, "all phases done", self.warnings)
        except _Abort as abort:
            self._event(abort.kind, str(abort), phases[index].name)
            self._brake(phases[index].name)
            return Outcome("failed", EXIT_FAULT, str(abort), self.warnings)
        except KeyboardInterrupt as stop:
            if isinstance(stop, Terminated):
                kind, message, code = "terminated", "stopped by SIGTERM", EXIT_TERMINATED
            else:
                kind, message, code = (
                    "interrupted",
                    "stopped by the user (Ctrl-C)",
                    EXIT_INTERRUPTED,
                )
            self._event(kind, message, phases[index].name)
            self._brake(phases[index].name)
            return Outcome(kind, code, kind, self.warnings)
        except Exception as exc:  # a bug: record it, finalise, report
            detail = traceback.format_exc()
            message = f"internal error: {type(exc).__name__}: {exc}"
            with contextlib.suppress(Exception):
                self._event("crash", message, phases[index].name)
            return Outcome("crashed", EXIT_CRASH, message, self.warnings, detail)

    def _cycle(self, run: PhaseRun, index: int, cycle: int) -> tuple[bool, PhaseRun, int]:
        c0 = time.perf_counter()
        model, plant, phase = self.model, self.plant, run.phase
        kin = model.kinematics(plant.q, plant.qd)
        surface = self.task.surface.pose(kin)  # nominal: what the controller is told
        active = phase.active
        tool_arm = kin.arm(self.arm)
        frame_motion = self.task.surface.motion(kin) if phase.moving_surface else None
        normal, track = tracked_tool(
            tool_arm, surface, frame_motion, phase.spec.relative_terms, active, plant.qd
        )
        contact = self.scene.true_contact(
            tool_arm.position, surface, self.t, plant.s, run.on_surface
        )
        f_true = contact.force
        contact_force = -f_true * contact.normal  # the surface's force on the tool [N]
        # both arms' share of the contact (the holding arm's Jacobian): where the torques
        # are simulated or constrained; the log's τ gets it after the cycle's clock
        needs_J = (f_true and self.torque_sensor is not None) or phase.needs_dynamics
        contact_J = contact_jacobian(kin, tool_arm, self.holder) if needs_J else None
        # the torques read now reflect the acceleration of the cycle just ended; a cycle
        # that only switches phase does not step the plant, so the state is read once
        if self._read_at != self.t:
            torques = None
            if self.torque_sensor is not None:  # the contact's torques on both arms (6.1)
                J_c = contact_J if contact_J is not None else tool_arm.J[:3]
                # a force at the contact point, no moment: J_cᵀ f
                torques = self.torque_sensor.measure(
                    plant.q, plant.qd, plant.qdd, J_c, contact_force
                )
            self.reading = self.sensing.read(kin, f_true, torques, surface)
            self._read_at = self.t
        f_meas = self.reading.normal
        t_model = time.perf_counter() - c0

        # planner
        c1 = time.perf_counter()
        step = run.plan(plant)
        if run.ended(
            self.t, self.plant, step.finished, f_meas, self.spec.sensing.contact_threshold
        ):
            self._event("phase_end", f"'{phase.name}' ended: {until_text(phase.until)}", phase.name)
            if index + 1 >= len(self.task.phases):
                return True, run, index
            index += 1
            run = self._enter(self.task.phases[index])
            return False, run, index
        if self.time_limit is not None and self.t > self.time_limit:
            raise _Abort("time_limit", f"stopped at the run's time limit of {self.time_limit:g} s")
        if self.t - run.start_t > phase.spec.timeout:
            raise _Abort(
                "timeout",
                f"phase '{phase.name}' did not reach '{until_text(phase.until)}' within "
                f"{phase.spec.timeout:g} s",
            )
        ctx, tool = self._context(
            run, step, f_meas, normal, tool_arm, surface, contact_J, track, frame_motion
        )
        try:
            problem = phase.stack.problem(ctx)
        except InvalidLevel as exc:  # a non-finite state or a bad constraint parameter
            raise _Abort(
                "invalid_rows",
                f"phase '{phase.name}' at t = {self.t:.3f} s built rows no solver can take: {exc}",
            ) from exc
        t_constraints = time.perf_counter() - c1

        solution = self.solver.solve(problem)
        t_total = time.perf_counter() - c0
        if self.record_problems:  # after the clock: recording is not part of the cycle
            self.rec.problem(self.t, phase.name, problem)
        if solution.stats.unverified_qps > 0 and not run.solver_warned:
            run.solver_warned = True
            self._warn(
                f"solver answer not verified optimal in phase '{phase.name}' at "
                f"t = {self.t:.2f} s (used within ProxSuite's tolerances)",
                phase.name,
            )
        times = (t_model, t_constraints, solution.solve_time, t_total)

        def record(answer: Solution) -> None:
            self._record(
                run, ctx, tool, kin, tool_arm, answer, (f_meas, f_true, normal.depth), times,
                surface, contact_force,
            )  # fmt: skip

        if not solution.ok or not math.isfinite(solution.x.sum()):  # a NaN or inf in x: in its sum
            # the failed answer is not applied: record it as "no acceleration"
            failed = dataclasses.replace(
                solution,
                x=np.zeros(ctx.n_u),
                status=SolveStatus.FAILED,
                residuals=np.nan_to_num(solution.residuals, nan=-1.0, posinf=-1.0),
            )
            record(failed)
            raise _Abort(
                "solver_failure",
                f"solver {self.solver.name} failed at t = {self.t:.3f} s "
                f"in phase '{phase.name}' ({solution.status.value})",
            )
        record(solution)
        if phase.limit_levels:
            self._check_limits(phase, ctx, solution)
        if run.watch is not None and run.watch.stalled_for(self.t) >= phase.spec.stall_timeout:
            raise _Abort(
                "stall",
                stall_message(self.model, phase.active, self.plant.q, phase, self.plant.s),
            )
        n = len(active)
        plant.step(active, solution.x[:n], float(solution.x[n]) if phase.is_path else 0.0)
        self.steps += 1
        self.t = self.steps * self.Ts
        if self.progress is not None and cycle % 50 == 0:
            self.progress(RunProgress(self.t, index, phase.name, run.fraction(self.t, plant)))
        return False, run, index

    def _context(
        self,
        run: PhaseRun,
        step: PlannedStep,
        f_meas: float,
        normal: NormalKinematics,
        tool_arm: ArmKinematics,
        surface: FramePose,
        contact_J: Matrix | None,
        track: tuple[ArmKinematics, FramePose] | None = None,
        frame_motion: ArmKinematics | None = None,
    ) -> tuple[CycleContext, ToolState | None]:
        """This cycle's context; ``contact_J`` maps the contact force to both arms' joint
        torques (``contact_jacobian``), ``track`` replaces (the tool, the path frame) when
        the tool is followed in the moving surface frame, ``frame_motion`` is that frame's
        motion."""
        model, plant, phase = self.model, self.plant, run.phase
        active = phase.active
        dynamics = None
        if phase.needs_dynamics:
            assert contact_J is not None  # computed for a phase that needs the dynamics
            # the contact as the controller knows it: the measured (or estimated) force,
            # against the nominal surface normal (x of the surface frame), on the tool
            force = -f_meas * surface.rotation[:, 0]
            dynamics = joint_dynamics(
                self.dynamics, plant.q, plant.qd, active, contact_J, force, model.tau_max
            )
        q_lower, q_upper, qd_max, qdd_max = phase.joint_limits
        qd = plant.qd[active]
        common = dict(
            Ts=self.Ts,
            q=plant.q[active],
            qd=qd,
            q_lower=q_lower,
            q_upper=q_upper,
            qd_max=qd_max,
            qdd_max=qdd_max,
            force=f_meas,
            dynamics=dynamics,
            posture=run.posture,
        )
        if not phase.is_path:
            return CycleContext(
                **common, joint_target=JointTarget(step.position, step.velocity)
            ), None
        assert run.path is not None and run.frame is not None and run.orientation_ref is not None
        arm, frame = track if track is not None else (tool_arm, run.frame)
        tool = tool_state(arm, active, frame, qd)
        moving = None
        if frame_motion is not None:
            assert run.surface_start is not None
            t_phase = self.t - run.start_t
            moving = surface_motion(frame_motion, active, plant.qd, run.surface_start, t_phase)
        path_state = PathState(
            run.path,
            plant.s,
            plant.sd,
            float(step.position[0]),
            float(step.velocity[0]),
            run.orientation_ref,
        )
        return CycleContext(
            **common, n_paths=1, path=path_state, tool=tool, normal=normal, surface=moving
        ), tool

    def _check_limits(self, phase: Phase, ctx: CycleContext, solution: Solution) -> None:
        """Every hardware limit of the stack met, or a fault: no admissible acceleration
        keeps within it (a posture that loads a motor beyond τ_max, a contact too strong)."""
        joints = [self.model.names[int(i)] for i in phase.active]
        for index, constraints in phase.limit_levels:
            if solution.residuals[index] <= 1e-6:
                continue
            for constraint in constraints:
                why = constraint.fault(ctx, solution.x, joints)
                if why is not None:
                    raise _Abort(
                        constraint.name, f"phase '{phase.name}' at t = {self.t:.3f} s: {why}"
                    )

    # --- monitoring and recording --------------------------------------------------

    def _record(
        self,
        run: PhaseRun,
        ctx: CycleContext,
        tool: ToolState | None,
        kin: Kinematics,
        tool_arm: ArmKinematics,
        solution: Solution,
        force: tuple[float, float, float],
        times: tuple[float, float, float, float],
        surface: FramePose,
        contact_force: Vector,
    ) -> None:
        """The cycle's messages (``CycleLog``), and the stall watch on the path error."""
        error = reference = None
        if ctx.path is not None:
            assert tool is not None and run.path is not None and run.watch is not None
            reference = ctx.path.point[0]  # g(s): the error and the log's reference
            error = path_error(run, tool, reference)
            message = run.watch.update(self.t, self.plant.s, error, run.path.s_end)
            if message is not None:
                self._warn(message, run.phase.name)
        self.cycle_log.write(
            self.t, self.plant, run, ctx, kin, tool_arm, solution, self.reading, force, times,
            surface, contact_force, reference, error,
        )  # fmt: skip

    def _brake(self, phase_name: str) -> None:
        """Bring every joint to rest as fast as its acceleration limit allows."""
        plant, model = self.plant, self.model
        all_joints = np.arange(model.n)
        for _ in range(100000):
            if float(np.max(np.abs(plant.qd))) <= 0.0 and abs(plant.sd) <= 0.0:
                break
            qdd = np.clip(-plant.qd / self.Ts, -model.acc_max, model.acc_max)
            plant.step(all_joints, qdd, -plant.sd / self.Ts)
            self.t += self.Ts
            self.rec.joint_state(self.t, phase_name, plant.q, plant.qd, qdd)
        self._event("stopped", "robot braked to rest", phase_name)
