"""Benchmark: what a plant costs, the kinematic simulator against MuJoCo (drive ideal).

Prints figures (it asserts nothing). For each repeat, one run on each plant, interleaved
(kinematic, mujoco, kinematic, …) in one process:

- the physics a 4 ms cycle: the world's ``apply`` (the command's integration and, on
  MuJoCo, the engine's steps) and ``observe`` (its joint state and contact), timed around
  the world inside an unchanged run loop (``Runner(world=…)``, the log in this process);
- the whole run as ``forcectl run`` makes it (``api.run`` with its log process: set-up,
  loop, log, report), its wall time and real-time factor (simulated s per wall s);
- on MuJoCo, what the engine's calls cost a cycle (``mj_step1``, ``mj_inverseSkip``,
  ``mj_step2`` per step, the closing ``mj_forward``), timed alone at the run's last state.

    python benchmarks/plant_time.py [TASK.yaml] [--turns 1] [--repeats 3] [--timestep 0.001]
        [--drives ideal,computed_torque,servo]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np

from forcectl.api import load, run, shipped_task
from forcectl.recording.writer import LogWriter
from forcectl.run.loop import Runner, world_of
from forcectl.solvers import get_solver
from forcectl.stack import CompiledTask
from forcectl.world.mujoco.world import MujocoWorld
from forcectl.world.seam import Command, JointState, Observation, World


class Timed:
    """A world whose ``apply`` and ``observe`` are timed, cycle by cycle [s]."""

    def __init__(self, inner: World) -> None:
        self.inner = inner
        self.Ts, self.joint_names = inner.Ts, inner.joint_names
        self.applied: list[float] = []
        self.observed: list[float] = []

    def observe(self) -> Observation:
        t = time.perf_counter()
        seen = self.inner.observe()
        self.observed.append(time.perf_counter() - t)
        return seen

    def joint_state(self) -> JointState:
        return self.inner.joint_state()

    def apply(self, command: Command) -> None:
        t = time.perf_counter()
        self.inner.apply(command)
        self.applied.append(time.perf_counter() - t)


def physics(task: CompiledTask, out: Path) -> tuple[Timed, float, float]:
    """One run through the loop with its world timed; (world, loop wall [s], simulated
    [s])."""
    world = Timed(world_of(task))
    log = LogWriter(out)
    runner = Runner(task, log, get_solver(task.task.spec.solver), world=world)
    wall = time.perf_counter()
    outcome = runner.run()
    wall = time.perf_counter() - wall
    log.close()
    assert outcome.status == "completed", outcome.message
    return world, wall, runner.t


def engine_calls(world: MujocoWorld, repeats: int = 2000) -> dict[str, float]:
    """Each engine call a cycle makes, timed alone at the world's state [µs a call]."""
    m, d = world.plant.model, world.data
    saved = (d.qpos.copy(), d.qvel.copy(), d.qfrc_applied.copy())
    calls = {
        "mj_step1": lambda: mujoco.mj_step1(m, d),
        "mj_inverseSkip": lambda: mujoco.mj_inverseSkip(m, d, mujoco.mjtStage.mjSTAGE_VEL, 1),
        "mj_step2": lambda: mujoco.mj_step2(m, d),
        "mj_forward": lambda: mujoco.mj_forward(m, d),
    }
    out = {}
    for name, call in calls.items():
        best = np.inf
        for _ in range(5):
            d.qpos[:], d.qvel[:], d.qfrc_applied[:] = saved
            mujoco.mj_forward(m, d)
            t = time.perf_counter()
            for _ in range(repeats):
                call()
            best = min(best, (time.perf_counter() - t) / repeats)
        out[name] = 1e6 * best
    d.qpos[:], d.qvel[:], d.qfrc_applied[:] = saved
    mujoco.mj_forward(m, d)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("task", nargs="?", default=str(shipped_task("wipe_circle")))
    parser.add_argument("--turns", type=float, default=1.0, help="circle turns per run")
    parser.add_argument("--repeats", type=int, default=3, help="runs per plant")
    parser.add_argument("--timestep", type=float, default=0.001, help="MuJoCo's step [s]")
    parser.add_argument("--drives", default="ideal", help="MuJoCo's drives, comma-separated")
    args = parser.parse_args()
    overrides = [f"phases.wipe.path.circle.turns={args.turns}"]
    plants = {"kinematic": ["plant=kinematic"]}
    for drive in args.drives.split(","):
        name = "mujoco" if drive == "ideal" else f"mj/{drive}"
        plants[name] = [f"plant={{mujoco: {{timestep: {args.timestep}, drive: {drive}}}}}"]
    per_cycle: dict[str, list[float]] = {p: [] for p in plants}
    apply_p99: dict[str, list[float]] = {p: [] for p in plants}
    loop_rtf: dict[str, list[float]] = {p: [] for p in plants}
    whole: dict[str, list[tuple[float, float]]] = {p: [] for p in plants}
    last: MujocoWorld | None = None
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.repeats):
            for plant, extra in plants.items():
                task = load(args.task, [*overrides, *extra])
                log = Path(tmp) / f"{plant.replace('/', '-')}-{k}.mcap"
                world, wall, simulated = physics(task, log)
                cost = np.array(world.applied) + np.array(world.observed[: len(world.applied)])
                per_cycle[plant].append(float(np.median(cost)) * 1e6)
                apply_p99[plant].append(float(np.percentile(cost, 99)) * 1e6)
                loop_rtf[plant].append(simulated / wall)
                if isinstance(world.inner, MujocoWorld) and plant == "mujoco":
                    last = world.inner  # the ideal drive's calls
                t = time.perf_counter()
                result = run(load(args.task, [*overrides, *extra]), results=tmp, log_process=True)
                wall = time.perf_counter() - t
                simulated = float(result.log.column("/joint_state", "t")[-1])
                whole[plant].append((wall, simulated / wall))
    print(f"{Path(args.task).stem}, {args.turns:g} turns, {args.repeats} runs a plant, interleaved")
    head = ("plant", "physics/cycle median", "p99", "loop RTF", "run wall", "run RTF")
    print(f"{head[0]:10s} {head[1]:>21s} {head[2]:>8s} {head[3]:>9s} {head[4]:>9s} {head[5]:>8s}")
    for plant in plants:
        walls, rtfs = zip(*whole[plant], strict=True)
        median, p99 = statistics.median(per_cycle[plant]), statistics.median(apply_p99[plant])
        print(
            f"{plant:10s} {median:18.1f} µs {p99:5.0f} µs "
            f"{statistics.median(loop_rtf[plant]):8.1f}x "
            f"{statistics.median(walls):8.2f} s {statistics.median(rtfs):7.1f}x"
        )
    if last is not None:
        n = last.drive.n
        calls = engine_calls(last)
        steps = calls["mj_step1"] * (n - 1) + (calls["mj_inverseSkip"] + calls["mj_step2"]) * n
        listed = ", ".join(f"{name} {us:.1f}" for name, us in calls.items())
        print(f"MuJoCo's calls at the last state [µs a call]: {listed}")
        print(
            f"a cycle of {n} steps: {steps + calls['mj_forward']:.1f} µs in the engine "
            f"({n - 1} mj_step1, {n} mj_inverseSkip and mj_step2, 1 mj_forward); the rest of "
            "the physics per cycle is Python (reference, deadbeat profile, readout, checks)"
        )


if __name__ == "__main__":
    main()
