"""Run the project's benchmarks and write their figures as a page: ``docs/benchmarks.md``.

One command, a few minutes on a 2-core machine (short settings that still time thousands
of cycles; ``--long`` or the options below for longer runs)::

    python benchmarks/page.py [--out docs/benchmarks.md] [--long] [--turns 0.25]
        [--run-turns 1] [--repeats 3] [--bench-problems 150] [--bench-repeats 10]

Each benchmark script runs in a process of its own with ``--json`` (``cycle_time.py``,
``recording_time.py``, ``run_time.py``, ``problem_build.py``, ``plant_time.py``), and the
solver backends are timed by ``forcectl.api.bench`` (what ``forcectl bench`` runs), here in
this process. The page states the date, the CPU, the core count, the OS, Python, the
versions of forcectl's dependencies and forcectl's commit, and beside each table when it
was measured, the commit, the load average before and after and the command that
reproduces it alone. Too slow for CI, which builds the docs only: the page is committed.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import shlex
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
HERE = Path(__file__).resolve().parent
PACKAGES = (
    "numpy",
    "pin",
    "proxsuite",
    "osqp",
    "daqp",
    "ruckig",
    "mujoco",
    "mcap",
    "foxglove-sdk",
    "orjson",
)
"""The distributions whose versions the page states (Pinocchio is ``pin``)."""

CYCLE_TASKS = (
    "wipe_circle",
    "force_bounds_circle",
    "wipe_circle_panda",
    "wipe_circle_ur5",
    "wipe_circle_sensorless",
    "wipe_moving_surface",
    "wipe_cooperative",
    "petri_dish",
)
"""The shipped tasks with a ``wipe`` circle (``identify_friction`` has none)."""


# --- the machine and the software -------------------------------------------------------


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            if line.startswith("Model name:"):
                return line.split(":", 1)[1].strip()
    except (OSError, subprocess.SubprocessError):
        pass
    return platform.processor() or "unknown"


def os_name() -> str:
    try:
        for line in Path("/etc/os-release").read_text().splitlines():
            if line.startswith("PRETTY_NAME="):
                name = line.split("=", 1)[1].strip('"')
                return f"{name}, {platform.system()} {platform.release()}"
    except OSError:
        pass
    return platform.platform()


def package_version(name: str) -> str:
    try:
        return version(name)
    except PackageNotFoundError:
        return "not installed"


def commit() -> str:
    """``HEAD``'s hash, with ``+ local changes`` when tracked files differ from it."""

    def git(*args: str) -> str:
        return subprocess.run(
            ["git", "-C", str(ROOT), *args], capture_output=True, text=True, check=True
        ).stdout.strip()

    try:
        head = git("rev-parse", "HEAD")
        changed = git("status", "--porcelain", "--untracked-files=no").splitlines()
    except (OSError, subprocess.SubprocessError):
        return "unknown (not a git checkout)"
    if not changed:
        return head
    return f"{head} + local changes ({len(changed)} tracked files modified)"


@dataclass
class Machine:
    date: str
    cpu: str
    cores: int
    os: str
    python: str
    versions: dict[str, str]
    commit: str

    @classmethod
    def now(cls) -> Machine:
        return cls(
            date=datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
            cpu=cpu_model(),
            cores=os.cpu_count() or 0,
            os=os_name(),
            python=platform.python_version(),
            versions={
                "forcectl": package_version("forcectl"),
                **{name: package_version(name) for name in PACKAGES},
            },
            commit=commit(),
        )

    def short(self) -> str:
        """One line for beside a table."""
        versions = ", ".join(
            f"{name} {v}" for name, v in self.versions.items() if v != "not installed"
        )
        head = self.commit.split()[0][:10]
        local = " + local changes" if "local changes" in self.commit else ""
        return (
            f"{self.cpu}, {self.cores} cores; Python {self.python}, {versions}; "
            f"forcectl {head}{local}"
        )


# --- the benchmarks ----------------------------------------------------------------------


@dataclass
class Section:
    title: str
    what: str
    command: str
    tables: list[tuple[str, list[str], list[list[str]]]] = field(default_factory=list)
    """``(caption, header, rows)``."""
    notes: list[str] = field(default_factory=list)
    start: str = ""
    load: tuple[float, float] = (0.0, 0.0)
    wall: float = 0.0


def script(name: str, *args: str) -> Any:
    """``benchmarks/NAME.py ARGS --json`` in a process of its own: its JSON."""
    out = subprocess.run(
        [sys.executable, str(HERE / f"{name}.py"), *args, "--json"],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        text=True,
        check=True,
    ).stdout
    return json.loads(out.strip().splitlines()[-1])


def command(name: str, *args: str) -> str:
    return shlex.join(["python", f"benchmarks/{name}.py", *args])


def n_runs(n: int) -> str:
    return f"{n} run" if n == 1 else f"{n} runs"


def turns_text(turns: float) -> str:
    return f"{turns:g} turn" if turns == 1 else f"{turns:g} turns"


def spread(values: Sequence[float], fmt: str) -> str:
    """``median (min–max)`` of repeated runs; the value alone for one run."""
    if len(values) == 1:
        return format(values[0], fmt)
    med = format(statistics.median(values), fmt)
    return f"{med} ({format(min(values), fmt)}–{format(max(values), fmt)})"


def cycle_section(args: argparse.Namespace) -> Section:
    tasks = [f"tasks/{name}.yaml" for name in CYCLE_TASKS]
    turns = ["--turns", f"{args.turns:g}"]
    s = Section(
        "Cycle time",
        "The controller's compute time a 4 ms cycle (kinematics and model, constraints and "
        f"planner, the QP solve), read back from each run's log: one run per task, "
        f"{turns_text(args.turns)} of its wipe circle (and its approach and home phases), each "
        "task's own backend.",
        command("cycle_time", *tasks, *turns),
    )
    data = script("cycle_time", *tasks, *turns)
    by_task: dict[str, dict[str, dict[str, float]]] = {}
    for row in data:
        by_task.setdefault(row["task"], {})[row["part"]] = row
    rows = []
    for task, parts in by_task.items():
        c = parts["cycle"]
        rows.append(
            [
                f"`{task}`",
                str(int(c["cycles"])),
                f"{c['median']:.0f}",
                f"{c['p99']:.0f}",
                f"{c['max']:.0f}",
                *(f"{parts[p]['median']:.0f}" for p in ("model", "constraints", "solve")),
            ]
        )
    header = ["task", "cycles", "cycle median", "p99", "max", "model", "constraints", "solve"]
    s.tables.append(("µs a cycle; model, constraints and solve are medians", header, rows))
    s.notes.append(
        "The max is one cycle of thousands (a scheduler's preemption, a page fault); a p99 "
        "of several ms means the machine was busy during that run (other processes on its "
        "cores), not that the controller took that long: compare medians first."
    )
    return s


def recording_section(args: argparse.Namespace) -> Section:
    turns = ["--turns", f"{args.turns:g}"]
    s = Section(
        "Recording",
        "What writing the log costs the run's process a cycle (`Runner._record` timed, "
        "after the cycle's clock, so not in the cycle time): in one process, and with the "
        f"log written by a process of its own (`forcectl run`'s default). `wipe_circle`, "
        f"{turns_text(args.turns)}, {n_runs(args.repeats)} each, alternating.",
        f"{command('recording_time', *turns)}; "
        f"{command('recording_time', *turns, '--log-process')}",
    )
    runs: dict[bool, list[dict[str, Any]]] = {False: [], True: []}
    for _ in range(args.repeats):
        for log_process in (False, True):
            extra = ["--log-process"] if log_process else []
            runs[log_process].append(script("recording_time", *turns, *extra))
    rows = []
    for log_process, results in runs.items():
        rows.append(
            [
                "log process" if log_process else "one process",
                str(results[0]["cycles"]),
                spread([r["recording_us"] for r in results], ".1f"),
                spread([r["wall"] for r in results], ".2f"),
            ]
        )
    header = ["log written by", "cycles", "recording µs a cycle", "run wall s"]
    s.tables.append((f"median (min–max) of {n_runs(args.repeats)}", header, rows))
    return s


def run_section(args: argparse.Namespace) -> Section:
    turns = f"{args.run_turns:g}"
    s = Section(
        "Whole run",
        "One whole run in one process as the API's `run` makes it (set-up, loop, log, "
        f"report; imports excluded): `wipe_circle`, {turns_text(args.run_turns)}, "
        f"{n_runs(args.repeats)}.",
        command("run_time", "wipe_circle", turns),
    )
    results = [script("run_time", "wipe_circle", turns) for _ in range(args.repeats)]
    cycles = results[0]["cycles"]
    rows = [
        [
            "`wipe_circle`",
            str(cycles),
            spread([r["wall"] for r in results], ".2f"),
            spread([r["cpu"] for r in results], ".2f"),
            spread([1e6 * r["cpu"] / cycles for r in results], ".0f"),
        ]
    ]
    header = ["task", "cycles", "wall s", "CPU s", "CPU µs a cycle, everything included"]
    s.tables.append((f"median (min–max) of {n_runs(args.repeats)}", header, rows))
    return s


def problem_section(args: argparse.Namespace) -> Section:
    opts = ["--repeat", str(args.problem_repeat), "--number", str(args.problem_number)]
    s = Section(
        "Building a cycle's problem",
        "The cost of building a `HierarchicalProblem` of the shape of `wipe_circle`'s wipe "
        "phase (24 rows, 8 variables, 6 levels; random rows, seeded) and of reading it, and "
        f"of a `hqp` solve of it: best of {args.problem_repeat} × {args.problem_number} calls.",
        command("problem_build", *opts),
    )
    data = script("problem_build", *opts)
    rows = [[f"`{call}`", f"{by['now']:.2f}"] for call, by in data.items()]
    s.tables.append(("µs a call", ["call", "µs"], rows))
    return s


def solver_section(args: argparse.Namespace) -> Section:
    from forcectl.api import SHIPPED_TASKS, bench

    opts = [
        "--max-problems",
        str(args.bench_problems),
        "--repeats",
        str(args.bench_repeats),
    ]
    s = Section(
        "Solver backends",
        "Every installed backend on the same problems, interleaved, each answer checked "
        f"against the reference: {args.bench_problems} problems recorded by each of "
        f"{', '.join(f'`{t}`' for t in SHIPPED_TASKS)} (full runs), and the scaling studies' "
        f"generated stacks, {args.bench_repeats} per point (what `forcectl bench` runs).",
        shlex.join(["forcectl", "bench", *opts]),
    )
    with tempfile.TemporaryDirectory() as tmp:
        result = bench(results=tmp, max_problems=args.bench_problems, repeats=args.bench_repeats)
    for title, (header, rows) in result.tables.items():
        s.tables.append((title, list(header), [[str(c) for c in row] for row in rows]))
    s.notes.extend(result.notes)
    return s


def plant_section(args: argparse.Namespace) -> Section:
    opts = [
        "--turns",
        f"{args.turns:g}",
        "--repeats",
        str(args.repeats),
        "--drives",
        "ideal,computed_torque,servo",
    ]
    s = Section(
        "Plants: kinematic and MuJoCo",
        "What a plant costs: the world's `apply` and `observe` timed inside the unchanged run "
        "loop (the physics a 4 ms cycle), the loop's real-time factor (simulated s per wall "
        "s, the log in the same process) and the whole run's with its log process; "
        f"`wipe_circle`, {turns_text(args.turns)}, {n_runs(args.repeats)} a plant, interleaved; "
        "MuJoCo at a 1 ms step with each drive.",
        command("plant_time", *opts),
    )
    if package_version("mujoco") == "not installed":
        s.notes.append("Not measured: MuJoCo is not installed (`pip install -e '.[mujoco]'`).")
        return s
    data = script("plant_time", *opts)
    rows = [
        [
            p["plant"],
            f"{p['physics_median_us']:.1f}",
            f"{p['physics_p99_us']:.0f}",
            f"{p['loop_rtf']:.1f}×",
            f"{p['run_wall']:.2f}",
            f"{p['run_rtf']:.1f}×",
        ]
        for p in data["plants"]
    ]
    header = ["plant", "physics µs a cycle, median", "p99", "loop RTF", "run wall s", "run RTF"]
    s.tables.append((f"medians of {n_runs(args.repeats)}", header, rows))
    engine = data["engine"]
    if engine is not None:
        calls = [[f"`{name}`", f"{us:.1f}"] for name, us in engine["calls"].items()]
        calls.append([f"a cycle ({engine['steps']} steps)", f"{engine['cycle_us']:.1f}"])
        s.tables.append(
            (
                "MuJoCo's calls, timed alone at the last run's state (best of 5 × 2000) [µs]",
                ["call", "µs"],
                calls,
            )
        )
        s.notes.append(
            "The rest of MuJoCo's physics a cycle is Python: the reference's integration, "
            "the drive, the contact's readout and the checks."
        )
    return s


SECTIONS: tuple[Callable[[argparse.Namespace], Section], ...] = (
    cycle_section,
    recording_section,
    run_section,
    solver_section,
    problem_section,
    plant_section,
)


# --- the page ----------------------------------------------------------------------------


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    def line(cells: Sequence[str]) -> str:
        return "| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |"

    return [line(header), "|" + "|".join("---" for _ in header) + "|", *map(line, rows)]


def page(
    machine: Machine,
    sections: Sequence[Section],
    invoked: str,
    load: tuple[float, float],
    wall: float,
) -> str:
    versions = ", ".join(f"{name} {v}" for name, v in machine.versions.items())
    out = [
        "# Benchmarks",
        "",
        f"<!-- Generated by `{invoked}`: do not edit by hand; run it again. -->",
        "",
        f"Generated by `{invoked}` on {machine.date}, in {wall / 60:.1f} min. Every figure "
        "below is the project's own benchmark scripts' (`benchmarks/`), run on short "
        "settings; each table says how it was made and the command that reproduces it "
        "alone. `benchmarks/NOTES.md` keeps dated A/B comparisons of past changes.",
        "",
        "| what | this page's |",
        "|---|---|",
        f"| date | {machine.date} |",
        f"| CPU | {machine.cpu} |",
        f"| cores | {machine.cores} |",
        f"| OS | {machine.os} |",
        f"| Python | {machine.python} |",
        f"| packages | {versions} |",
        f"| forcectl commit | `{machine.commit}` |",
        f"| command | `{invoked}` |",
        f"| load average (1 min) | {load[0]:.2f} at the start, {load[1]:.2f} at the end |",
        "",
        "**Noise.** This machine's cores are virtual and shared with other work: a figure "
        "moves by ±25 % from run to run and by up to 2× from day to day, and a load average "
        f"above about 1 on {machine.cores} cores means other processes competed with these "
        "runs (each table gives the load before and after it). Compare figures taken in "
        "one sitting, alternating, rather than against this page.",
    ]
    for s in sections:
        out += ["", f"## {s.title}", "", s.what, ""]
        for caption, header, rows in s.tables:
            out += [f"*{caption}*", "", *markdown_table(header, rows), ""]
        out += [
            f"Measured {s.start}, in {s.wall:.0f} s; load average {s.load[0]:.2f} → "
            f"{s.load[1]:.2f}; {machine.short()}. Alone: `{s.command}`.",
        ]
        for note in s.notes:
            out += ["", note]
    return "\n".join(out) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "benchmarks.md")
    parser.add_argument("--long", action="store_true", help="longer runs (about 4x the time)")
    parser.add_argument("--turns", type=float, help="circle turns of a cycle/recording/plant run")
    parser.add_argument("--run-turns", type=float, help="circle turns of the whole run")
    parser.add_argument("--repeats", type=int, help="runs per figure (whole run, recording, plant)")
    parser.add_argument("--bench-problems", type=int, help="recorded problems per task (solvers)")
    parser.add_argument("--bench-repeats", type=int, help="generated stacks per point (solvers)")
    args = parser.parse_args()
    short = {
        "turns": 0.25,
        "run_turns": 1.0,
        "repeats": 3,
        "bench_problems": 150,
        "bench_repeats": 10,
    }
    long = {
        "turns": 1.0,
        "run_turns": 1.0,
        "repeats": 5,
        "bench_problems": 300,
        "bench_repeats": 20,
    }
    for key, value in (long if args.long else short).items():
        if getattr(args, key) is None:
            setattr(args, key, value)
    args.problem_repeat, args.problem_number = (9, 20000)
    invoked = shlex.join(["python", "benchmarks/page.py", *sys.argv[1:]])

    machine = Machine.now()
    started, load_start = time.perf_counter(), os.getloadavg()[0]
    sections = []
    for k, make in enumerate(SECTIONS, 1):
        print(
            f"[{k}/{len(SECTIONS)}] {make.__name__.removesuffix('_section')} …",
            file=sys.stderr,
            flush=True,
        )
        start = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
        load, t = os.getloadavg()[0], time.perf_counter()
        section = make(args)
        section.start, section.wall = start, time.perf_counter() - t
        section.load = (load, os.getloadavg()[0])
        print(f"      {section.wall:.0f} s", file=sys.stderr, flush=True)
        sections.append(section)
    wall, load_end = time.perf_counter() - started, os.getloadavg()[0]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(page(machine, sections, invoked, (load_start, load_end), wall))
    print(f"wrote {args.out} in {wall:.0f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
