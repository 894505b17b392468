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
        [--drives ideal,computed_torque,servo] [--json]

``--json`` prints the figures as one JSON object instead (``benchmarks/page.py`` reads it).
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np

from forcectl.api import load, run, shipped_task
from forcectl.recording.writer import LogWriter
from forcectl.run.loop import Runner
from forcectl.run.worlds import world_of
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


def measure(task: str, turns: float, repeats: int, timestep: float, drives: str) -> dict:
    """Per plant, the medians over ``repeats`` runs of: the physics a cycle (median, p99)
    [µs], the loop's real-time factor, the whole run's wall time [s] and real-time factor;
    and MuJoCo's calls [µs a call] with the cycle's steps (``engine``, or None)."""
    overrides = [f"phases.wipe.path.circle.turns={turns}"]
    plants = {"kinematic": ["plant=kinematic"]}
    for drive in drives.split(","):
        name = "mujoco" if drive == "ideal" else f"mj/{drive}"
        plants[name] = [f"plant={{mujoco: {{timestep: {timestep}, drive: {drive}}}}}"]
    per_cycle: dict[str, list[float]] = {p: [] for p in plants}
    apply_p99: dict[str, list[float]] = {p: [] for p in plants}
    loop_rtf: dict[str, list[float]] = {p: [] for p in plants}
    whole: dict[str, list[tuple[float, float]]] = {p: [] for p in plants}
    last: MujocoWorld | None = None
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(repeats):
            for plant, extra in plants.items():
                compiled = load(task, [*overrides, *extra])
                log = Path(tmp) / f"{plant.replace('/', '-')}-{k}.mcap"
                world, wall, simulated = physics(compiled, log)
                cost = np.array(world.applied) + np.array(world.observed[: len(world.applied)])
                per_cycle[plant].append(float(np.median(cost)) * 1e6)
                apply_p99[plant].append(float(np.percentile(cost, 99)) * 1e6)
                loop_rtf[plant].append(simulated / wall)
                if isinstance(world.inner, MujocoWorld) and plant == "mujoco":
                    last = world.inner  # the ideal drive's calls
                t = time.perf_counter()
                result = run(load(task, [*overrides, *extra]), results=tmp, log_process=True)
                wall = time.perf_counter() - t
                simulated = float(result.log.column("/joint_state", "t")[-1])
                whole[plant].append((wall, simulated / wall))
    rows = []
    for plant in plants:
        walls, rtfs = zip(*whole[plant], strict=True)
        rows.append(
            {
                "plant": plant,
                "physics_median_us": statistics.median(per_cycle[plant]),
                "physics_p99_us": statistics.median(apply_p99[plant]),
                "loop_rtf": statistics.median(loop_rtf[plant]),
                "run_wall": statistics.median(walls),
                "run_rtf": statistics.median(rtfs),
            }
        )
    engine = None
    if last is not None:
        n = last.drive.n
        calls = engine_calls(last)
        steps = calls["mj_step1"] * (n - 1) + (calls["mj_inverseSkip"] + calls["mj_step2"]) * n
        engine = {"steps": n, "calls": calls, "cycle_us": steps + calls["mj_forward"]}
    return {
        "task": Path(task).stem,
        "turns": turns,
        "repeats": repeats,
        "plants": rows,
        "engine": engine,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("task", nargs="?", default=str(shipped_task("wipe_circle")))
    parser.add_argument("--turns", type=float, default=1.0, help="circle turns per run")
    parser.add_argument("--repeats", type=int, default=3, help="runs per plant")
    parser.add_argument("--timestep", type=float, default=0.001, help="MuJoCo's step [s]")
    parser.add_argument("--drives", default="ideal", help="MuJoCo's drives, comma-separated")
    parser.add_argument("--json", action="store_true", help="the figures as JSON")
    args = parser.parse_args()
    r = measure(args.task, args.turns, args.repeats, args.timestep, args.drives)
    if args.json:
        print(json.dumps(r))
        return
    print(f"{r['task']}, {args.turns:g} turns, {args.repeats} runs a plant, interleaved")
    head = ("plant", "physics/cycle median", "p99", "loop RTF", "run wall", "run RTF")
    print(f"{head[0]:10s} {head[1]:>21s} {head[2]:>8s} {head[3]:>9s} {head[4]:>9s} {head[5]:>8s}")
    for row in r["plants"]:
        print(
            f"{row['plant']:10s} {row['physics_median_us']:18.1f} µs "
            f"{row['physics_p99_us']:5.0f} µs {row['loop_rtf']:8.1f}x "
            f"{row['run_wall']:8.2f} s {row['run_rtf']:7.1f}x"
        )
    if r["engine"] is not None:
        n, calls = r["engine"]["steps"], r["engine"]["calls"]
        listed = ", ".join(f"{name} {us:.1f}" for name, us in calls.items())
        print(f"MuJoCo's calls at the last state [µs a call]: {listed}")
        print(
            f"a cycle of {n} steps: {r['engine']['cycle_us']:.1f} µs in the engine "
            f"({n - 1} mj_step1, {n} mj_inverseSkip and mj_step2, 1 mj_forward); the rest of "
            "the physics per cycle is Python (reference, deadbeat profile, readout, checks)"
        )


if __name__ == "__main__":
    main()
