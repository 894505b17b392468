"""The phase state machine and the cycle loop (ch. 2, §5.1): one ``Runner.run()`` per run.

Every cycle the world reports (``World.observe``); the controller computes its kinematics
and senses the force, checks the phase's events, plans, builds the constraint rows, solves
the hierarchical QP, and hands the world its command (``World.apply``), recorded as it
goes. The log is always finalised: also on a solver failure (the robot is braked to rest
first), Ctrl-C, or a crash.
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
from forcectl.errors import ForcectlError
from forcectl.estimation.sensing import ForceReading
from forcectl.model.contact import contact_jacobian
from forcectl.model.dynamics import RobotDynamics
from forcectl.model.frames import tool_state
from forcectl.recording.room import DiskRoom
from forcectl.recording.writer import MessageLog
from forcectl.run import worlds
from forcectl.run.braking import brake_to_rest
from forcectl.run.contact import joint_dynamics, surface_motion, tracked_tool
from forcectl.run.cycle import Cycle, CycleTimes, Decision, Sensed, Tracked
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
from forcectl.solvers import Backend, HierarchicalProblem, InvalidLevel, Solution, SolveStatus
from forcectl.stack import CompiledTask, Phase
from forcectl.world.seam import Command, JointState, Observation, World, WorldFault


class _Abort(Exception):
    def __init__(self, kind: str, message: str) -> None:
        super().__init__(message)
        self.kind = kind


def _as_failed(solution: Solution, n_u: int) -> Solution:
    """A failed or non-finite answer as the log keeps it: no acceleration, finite
    residuals (-1 where there were none), no caveat."""
    return dataclasses.replace(
        solution,
        x=np.zeros(n_u),
        status=SolveStatus.FAILED,
        residuals=np.nan_to_num(solution.residuals, nan=-1.0, posinf=-1.0),
        caveat=None,
    )


class Runner:
    """One run of a compiled task against a ``World`` (default: the thesis' kinematic
    simulator of the task's scene)."""

    def __init__(
        self,
        task: CompiledTask,
        log: MessageLog,
        solver: Backend,
        progress: Progress | None = None,
        should_stop: Callable[[], bool] | None = None,
        record_problems: bool = False,
        time_limit: float | None = None,
        world: World | None = None,
        room: DiskRoom | None = None,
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
        self.room = room
        """Where the log goes, watched for space (None: not watched)."""
        self.world: World = worlds.world_of(task) if world is None else world
        if self.world.Ts != task.Ts or tuple(self.world.joint_names) != tuple(task.model.names):
            raise ForcectlError(
                f"the world steps at {self.world.Ts:g} s with joints "
                f"{list(self.world.joint_names)}; the task's cycle is {task.Ts:g} s with "
                f"joints {list(task.model.names)}"
            )
        self.t = 0.0
        """The controller's time [s]: the commands applied times Ts (a cycle that only
        switches phase applies none, so it does not advance the clock)."""
        self.steps = 0
        self.arm = self.spec.task_arm
        self.holder = task.surface.spec.held_by
        """The arm that holds the surface (None: a fixed surface; never the task arm), which
        feels −f."""
        self.warnings: list[str] = []
        self.sensing = task.sensing.start(
            RobotDynamics(self.model) if task.sensing.needs_torques else None, self.arm, self.Ts
        )
        self.dynamics = RobotDynamics(self.model)
        """The controller's and the log's (6.1): torque rows, and τ on /joint_state."""
        torques = MotorTorques(self.dynamics, self.arm, self.holder)
        self.log = CycleLog(
            log, self.model.names, None if log.fills_torques(torques.recipe) else torques
        )
        self.reading = ForceReading(0.0)
        self._read_stamp: int | None = None
        for estimate in task.estimates:  # what a previous run of the task learnt
            estimate.reset()

    # --- events ------------------------------------------------------------------------

    def _event(self, kind: str, message: str, phase: str) -> None:
        self.log.event(self.t, phase, kind, message)

    def _warn(self, message: str, phase: str) -> None:
        self.warnings.append(message)
        self._event("warning", message, phase)

    def _enter(self, phase: Phase, joints: JointState | Observation) -> PhaseRun:
        run = enter_phase(self.task, phase, joints.q, joints.qd, self.t)
        self._event(
            "phase_start",
            f"phase {phase.index + 1}/{len(self.task.phases)} '{phase.name}'",
            phase.name,
        )
        return run

    # --- the loop ----------------------------------------------------------------------

    def run(self) -> Outcome:
        phases = self.task.phases
        index = 0
        try:
            run = self._enter(phases[0], self.world.joint_state())
            cycle = 0
            while True:
                if self.should_stop is not None and self.should_stop():
                    raise KeyboardInterrupt
                if self.room is not None and (full := self.room.short(cycle)) is not None:
                    raise _Abort("disk_full", str(full))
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
        except WorldFault as fault:  # nothing left to brake
            self._event("world_fault", str(fault), phases[index].name)
            return Outcome("failed", EXIT_FAULT, str(fault), self.warnings)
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
        """kinematics → sensing → events → planner → rows → QP → the world's step."""
        seen = self.world.observe()
        c0 = time.perf_counter()
        sensed = self._sense(run, seen)
        t_model = time.perf_counter() - c0

        c1 = time.perf_counter()
        step = run.plan(seen.q, seen.qd)
        phase = run.phase
        threshold = self.spec.sensing.contact_threshold
        if run.ended(self.t, seen.qd, step.finished, sensed.reading.normal, threshold):
            self._event("phase_end", f"'{phase.name}' ended: {until_text(phase.until)}", phase.name)
            if index + 1 >= len(self.task.phases):
                return True, run, index
            return False, self._enter(self.task.phases[index + 1], seen), index + 1
        self._check_time(run)
        decision = self._context(run, step, seen, sensed)
        problem = self._problem(run, decision.ctx)
        t_constraints = time.perf_counter() - c1

        solution = self.solver.solve(problem)
        times = CycleTimes(t_model, t_constraints, solution.solve_time, time.perf_counter() - c0)
        if self.record_problems:  # after the clock: recording is not part of the cycle
            self.log.problem(self.t, phase.name, problem)
        usable = solution.ok and math.isfinite(solution.x.sum())  # a NaN or inf: in the sum
        # a failed answer is not applied: it is recorded as "no acceleration"
        decision.solution = solution if usable else _as_failed(solution, decision.ctx.n_u)
        self._record(run, Cycle(self.t, seen, sensed, decision, times))
        if not usable:
            raise _Abort(
                "solver_failure",
                f"solver {self.solver.name} failed at t = {self.t:.3f} s "
                f"in phase '{phase.name}' ({solution.status.value})",
            )
        self._check_faults(run, seen, solution, decision.ctx)
        n = len(phase.active)
        self.world.apply(Command(phase.active, solution.x[:n]))
        if phase.is_path:
            run.advance(float(solution.x[n]), self.Ts)
        self.steps += 1
        self.t = self.steps * self.Ts
        if self.progress is not None and cycle % 50 == 0:
            self.progress(RunProgress(self.t, index, phase.name, run.fraction(self.t)))
        return False, run, index

    def _sense(self, run: PhaseRun, seen: Observation) -> Sensed:
        """The cycle's kinematics, the nominal surface, the tool along its normal, and the
        force: read anew once per sample of the world (a cycle that only switches phase
        reads the same sample, and its torques must not reach the observer twice)."""
        phase = run.phase
        kin = self.model.kinematics(seen.q, seen.qd)
        surface = self.task.surface.pose(kin)  # nominal: what the controller is told
        tool = kin.arm(self.arm)
        frame_motion = self.task.surface.motion(kin) if phase.moving_surface else None
        normal, track = tracked_tool(
            tool, surface, frame_motion, phase.spec.relative_terms, phase.active, seen.qd
        )
        if self._read_stamp != seen.stamp:
            self.reading = self.sensing.read(kin, seen, surface)
            self._read_stamp = seen.stamp
        tracked = None if track is None else Tracked(*track)
        return Sensed(kin, tool, surface, normal, tracked, frame_motion, self.reading)

    def _check_time(self, run: PhaseRun) -> None:
        if self.time_limit is not None and self.t > self.time_limit:
            raise _Abort("time_limit", f"stopped at the run's time limit of {self.time_limit:g} s")
        spec = run.phase.spec
        if self.t - run.start_t > spec.timeout:
            raise _Abort(
                "timeout",
                f"phase '{run.phase.name}' did not reach '{until_text(run.phase.until)}' "
                f"within {spec.timeout:g} s",
            )

    def _problem(self, run: PhaseRun, ctx: CycleContext) -> HierarchicalProblem:
        try:
            return run.phase.stack.problem(ctx)
        except InvalidLevel as exc:  # a non-finite state or a bad constraint parameter
            raise _Abort(
                "invalid_rows",
                f"phase '{run.phase.name}' at t = {self.t:.3f} s built rows no solver can "
                f"take: {exc}",
            ) from exc

    def _context(
        self, run: PhaseRun, step: PlannedStep, seen: Observation, sensed: Sensed
    ) -> Decision:
        """The rows' context of this cycle (the solution and the path error still to
        come)."""
        phase = run.phase
        active = phase.active
        dynamics = None
        if phase.needs_dynamics:
            # the contact as the controller knows it: the measured (or estimated) force,
            # against the nominal surface normal (x of the surface frame), on the tool
            force = -sensed.reading.normal * sensed.surface.rotation[:, 0]
            contact_J = contact_jacobian(sensed.kin, sensed.tool, self.holder)
            dynamics = joint_dynamics(
                self.dynamics, seen.q, seen.qd, active, contact_J, force, self.model.tau_max
            )
        q_lower, q_upper, qd_max, qdd_max = phase.joint_limits
        qd = seen.qd[active]
        common = dict(
            Ts=self.Ts,
            q=seen.q[active],
            qd=qd,
            q_lower=q_lower,
            q_upper=q_upper,
            qd_max=qd_max,
            qdd_max=qdd_max,
            force=sensed.reading.normal,
            dynamics=dynamics,
            posture=run.posture,
            phase_time=self.t - run.start_t,
        )
        if not phase.is_path:
            target = JointTarget(step.position, step.velocity)
            return Decision(CycleContext(**common, joint_target=target))
        assert run.path is not None and run.frame is not None and run.orientation_ref is not None
        tracked = sensed.tracked or Tracked(sensed.tool, run.frame)
        tool = tool_state(tracked.tool, active, tracked.frame, qd)
        moving = None
        if sensed.frame_motion is not None:
            assert run.surface_start is not None
            moving = surface_motion(
                sensed.frame_motion, active, seen.qd, run.surface_start, self.t - run.start_t
            )
        path = PathState(
            run.path,
            run.s,
            run.sd,
            float(step.position[0]),
            float(step.velocity[0]),
            run.orientation_ref,
        )
        ctx = CycleContext(
            **common, n_paths=1, path=path, tool=tool, normal=sensed.normal, surface=moving
        )
        return Decision(ctx, tool, path.point[0])  # g(s): the path error's and the log's

    def _check_faults(
        self, run: PhaseRun, seen: Observation, solution: Solution, ctx: CycleContext
    ) -> None:
        """A hardware limit no admissible acceleration keeps, a stalled path: each a
        fault that stops the run."""
        phase = run.phase
        if phase.limit_levels:
            self._check_limits(phase, ctx, solution)
        if run.watch is not None and run.watch.stalled_for(self.t) >= phase.spec.stall_timeout:
            raise _Abort("stall", stall_message(self.model, phase.active, seen.q, phase, run.s))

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

    def _record(self, run: PhaseRun, cycle: Cycle) -> None:
        """The cycle's messages (``CycleLog``), the solver's caveat once a phase, and the
        stall watch on the path error."""
        decision = cycle.decision
        solution = decision.solution
        assert solution is not None
        caveat = solution.caveat
        if caveat is not None and not run.solver_warned:
            run.solver_warned = True
            self._warn(
                f"solver {self.solver.name}: {caveat} in phase '{run.phase.name}' "
                f"at t = {self.t:.2f} s",
                run.phase.name,
            )
        if decision.reference is not None:  # after the cycle's clock, as the log
            assert run.watch is not None and run.path is not None and decision.tool is not None
            decision.error = path_error(run, decision.tool, decision.reference)
            message = run.watch.update(self.t, run.s, decision.error, run.path.s_end)
            if message is not None:
                self._warn(message, run.phase.name)
        self.log.write(run, cycle)

    def _brake(self, phase_name: str) -> None:
        """Bring the robot to rest (``run.braking``), recorded as it goes."""
        stopped = brake_to_rest(
            self.world, self.model.acc_max, self.Ts, self.t, self.log, phase_name
        )
        self.t = stopped.t
        kind, message = (
            ("world_fault", str(stopped.fault))
            if stopped.fault is not None
            else ("stopped", "robot braked to rest")
        )
        self._event(kind, message, phase_name)
