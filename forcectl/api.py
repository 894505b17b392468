"""The Python API the CLI is a thin layer over: load, override, run, read back (open_run).

from forcectl.api import load, run
task = load("tasks/wipe_circle.yaml", overrides=["phases.wipe.force.reference=2"])
result = run(task)                      # writes results/<task>-<UTC time>/
result.metrics["phases"]["wipe"]["force"]["error_rms"]
result.log.column("/force", "measured")
"""

from __future__ import annotations

import shutil
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from forcectl.compare.plants import compare_plants
from forcectl.errors import ForcectlError
from forcectl.report.run_report import write_report
from forcectl.run.session import RunResult, new_run_dir, open_run
from forcectl.run.session import run_task as run
from forcectl.series.plant import load_on_plant
from forcectl.solvers import Backend, get_solver
from forcectl.stack import CompiledTask, compile_task
from forcectl.types import StageProgress

if TYPE_CHECKING:
    from forcectl.analyze.document import StabilityResult
    from forcectl.bench.document import Table
    from forcectl.check.workflow import CheckProgress, CheckResult
    from forcectl.compare.solvers import Comparison
    from forcectl.identify.workflow import Identification
    from forcectl.model.inspect import RobotCheck
    from forcectl.reproduce.workflow import Reproduction
    from forcectl.series.progress import SweepProgress
    from forcectl.series.sweep import SweepResult


__all__ = [
    "SHIPPED_TASKS",
    "RunResult",
    "analyze_stability",
    "backend",
    "bench",
    "check",
    "check_robot",
    "compare_plants",
    "compare_solvers",
    "force_loops",
    "identify_friction",
    "load",
    "new_run_dir",
    "open_run",
    "reach",
    "rebuild_report",
    "reproduce",
    "run",
    "shipped_task",
    "sweep",
    "sweep_schema",
    "task_schema",
]


def load(path: str | Path, overrides: Sequence[str] = (), plant: str | None = None) -> CompiledTask:
    """Load, override, validate and compile a task file (raises ``SpecError``). ``plant``
    (``kinematic``, ``mujoco``: ``--plant``) is set as ``plant=NAME`` after the overrides,
    unless the task's plant is of that kind already (its options kept: ``series.plant``)."""
    return compile_task(load_on_plant(Path(path), overrides, plant))


def reach(task: CompiledTask) -> str | None:
    """``file:line: why`` if a path of the task leaves its arm's reach within the joint
    limits (inverse kinematics along each path, ``run.reach``), else None."""
    from forcectl.run.reach import reach_warning

    return reach_warning(task)


def force_loops(task: CompiledTask) -> list[str]:
    """One line per force constraint: its poles (4.27), F's bandwidth (4.29) and the δ1, K
    that stay stable with real poles for K_amb from ×0.5 to ×2 (``analyze_stability``)."""
    from forcectl.analyze.workflow import loop_lines

    return loop_lines(task)


def check_robot(path: str | Path) -> RobotCheck:
    """A robot file's joints, limits and tool frames, and what its URDF lacks
    (``SpecError`` if it does not load)."""
    from forcectl.model.inspect import check_robot as inspect_robot
    from forcectl.model.robot import RobotModel
    from forcectl.spec.load import load_robot

    robot_path = Path(path)
    spec, doc = load_robot(robot_path)
    try:
        model = RobotModel(spec, robot_path.resolve())
    except ForcectlError as exc:
        loc = getattr(exc, "loc", None) or ()
        raise ForcectlError(f"{robot_path}:{doc.line_of(loc)}: {exc}") from None
    return inspect_robot(model, robot_path)


def backend(name: str) -> Backend:
    """A backend by name (``SolverUnavailable``, with the install command, if it cannot run)."""
    return get_solver(name)


def task_schema() -> dict[str, Any]:
    """The JSON Schema of task files as written (bare or one-key stack items, ``sensing:
    ideal``), with a description and unit per field (for editors and ``jsonschema``)."""
    from forcectl.spec.schema import task_file_schema

    return task_file_schema()


def rebuild_report(run_dir: str | Path) -> dict[str, Any]:
    """Recompute summary.json, report.md and figures from ``run_dir/log.mcap``."""
    return write_report(Path(run_dir))


SHIPPED_TASKS = ("wipe_circle", "force_bounds_circle", "wipe_circle_panda")
"""The example tasks in ``tasks/`` that ``forcectl bench`` records by default."""


def shipped_task(name: str) -> Path:
    """``tasks/<name>.yaml`` here, else in the checkout this forcectl was installed from."""
    here = Path("tasks") / f"{name}.yaml"
    checkout = Path(__file__).resolve().parents[1] / "tasks" / f"{name}.yaml"
    return here if here.exists() or not checkout.exists() else checkout


@contextmanager
def _output_dir(results: str | Path, name: str) -> Iterator[Path]:
    """A new ``results/<name>-<UTC time>/``, removed again when filling it fails or is
    interrupted (no half-written results); an ``OSError`` becomes a ``ForcectlError``."""
    out_dir = new_run_dir(Path(results), name)
    try:
        yield out_dir
    except (Exception, KeyboardInterrupt) as exc:
        shutil.rmtree(out_dir, ignore_errors=True)
        if isinstance(exc, OSError):
            raise ForcectlError(f"cannot write the results: {exc}") from exc
        raise


def compare_solvers(
    target: str | Path,
    backends: Sequence[str] | None = None,
    results: str | Path = "results",
    stride: int | None = None,
    overrides: Sequence[str] = (),
    progress: StageProgress | None = None,
    plant: str | None = None,
) -> Comparison:
    """Compare backends on a run folder (or its ``log.mcap``) recorded with
    ``record_problems`` (open loop: every ``stride``-th problem, default 1, through every
    backend), or on a task file (closed loop, with ``overrides``, on ``plant`` as ``load``
    takes it: one run per backend). ``backends``: default every installed one. Every input
    is checked before ``results/compare-<UTC time>/`` is made. A run interrupted by Ctrl-C
    ends the closed loop early and is reported (``Comparison.interrupted``)."""
    from forcectl.compare import document
    from forcectl.compare import solvers as compare

    target = Path(target)
    if plant is not None and compare.is_recorded_run(target):
        raise ForcectlError("--plant applies to a task file, not to a recorded run")
    if not target.exists():
        raise ForcectlError(f"{target}: no such run folder or task file")
    names = compare.resolve_backends(backends)
    notes = compare.unavailable_notes(backends)
    if compare.is_recorded_run(target):
        if overrides:
            raise ForcectlError("--set applies to a task file, not to a recorded run")
        if stride is not None and stride < 1:
            raise ForcectlError(f"--stride must be >= 1, got {stride}")
        summary, stacks = compare.replay_recorded(target, names, stride or 1, progress)
        with _output_dir(results, "compare") as out_dir:
            return document.open_loop_document(summary, stacks, out_dir, notes)
    if stride is not None:
        raise ForcectlError("--stride applies to a recorded run, not to a task file")
    task = load(target, overrides, plant)
    return document.closed_loop_comparison(target, task, names, notes, Path(results), progress)


def sweep(
    target: str | Path | None = None,
    grid: Sequence[str] = (),
    zip_axes: bool = False,
    overrides: Sequence[str] = (),
    workers: int | None = None,
    executor: str = "local",
    address: str | None = None,
    name: str | None = None,
    resume: str | Path | None = None,
    results: str | Path = "results",
    progress: SweepProgress | None = None,
    run_unreachable: bool = False,
    plant: str | None = None,
) -> SweepResult:
    """Run a task over a grid of parameters into ``results/sweep-<name>-<UTC time>/``.

    ``target``: a task file with ``grid`` axes (``"KEY=v1,v2"``, ``KEY`` any ``--set``
    key, values read as YAML; the product of the axes, or with ``zip_axes`` their i-th
    values together) and fixed ``overrides``; or a sweep file (``sweep_schema()``).
    ``plant``: every point on it, as ``load`` takes it. ``resume``: continue the sweep in
    that folder instead (its plan and plant are stored there). Every point is loaded and
    compiled and the executor (``local`` processes, ``workers`` of them, default the
    number of cores; or ``ray`` at ``address``, default a local instance) is ready before
    anything is written: bad input raises ``ForcectlError``. Ctrl-C or SIGTERM stops the
    series and the tables of what ran are written (``SweepResult.status``). A point whose
    path leaves the arm's reach (``reach``) is listed as ``unreachable`` and not run,
    unless ``run_unreachable``. Local workers are spawned processes: a script that calls
    this needs ``if __name__ == "__main__":``, as with ``multiprocessing``."""
    from forcectl.series.executors import ExecutorChoice
    from forcectl.series.sweep import choose_plan, run_sweep

    paths = [None if p is None else Path(p) for p in (target, resume)]
    plan, state = choose_plan(paths[0], grid, zip_axes, overrides, name, paths[1], plant)
    where = ExecutorChoice(executor, workers, address)
    return run_sweep(plan, where, Path(results), state, progress, run_unreachable)


def sweep_schema() -> dict[str, Any]:
    """The JSON Schema of sweep files (for editors)."""
    from forcectl.series.spec import SweepSpec

    return SweepSpec.model_json_schema()


@dataclass
class BenchResult:
    out_dir: Path
    tables: dict[str, Table]
    """``{title: (header, rows)}``, in report order."""
    notes: list[str]
    """Lines for the terminal under the tables (backends not available here)."""


def bench(
    tasks: Sequence[str | Path] = (),
    backends: Sequence[str] | None = None,
    results: str | Path = "results",
    max_problems: int = 300,
    repeats: int = 20,
    scaling_only: bool = False,
    progress: StageProgress | None = None,
) -> BenchResult:
    """Time every backend side by side on the problems recorded by ``tasks`` (default: the
    shipped tasks; none with ``scaling_only``), ``max_problems`` of each, and on the
    scaling studies' generated stacks, ``repeats`` per point. Every task file is checked
    before ``results/bench-<UTC time>/`` is made; a failed or interrupted bench leaves none."""
    from forcectl.bench import document, study
    from forcectl.compare.solvers import resolve_backends, unavailable_notes

    if max_problems < 1 or repeats < 1:
        raise ForcectlError("--max-problems and --repeats must be >= 1")
    if tasks and scaling_only:
        raise ForcectlError("--scaling-only records no task: drop the task files or the option")
    paths = list(tasks) or [shipped_task(name) for name in SHIPPED_TASKS]
    names = resolve_backends(backends)
    compiled = [] if scaling_only else [load(path) for path in paths]  # all checked, once
    notes = unavailable_notes(backends)
    with _output_dir(results, "bench") as out_dir:
        runs = study.recorded(compiled, names, out_dir, max_problems, progress)
        levels = study.scaling_levels(names, repeats, progress=progress)
        variables = study.scaling_variables(names, repeats, progress=progress)
        tables = document.write_bench(
            out_dir, runs, levels, study.LEVELS, variables, study.VARIABLES, notes
        )
    return BenchResult(out_dir, tables, notes)


@dataclass
class IdentifyResult:
    out_dir: Path
    identification: Identification
    header: list[str]
    rows: list[list[str]]
    """The friction table (6.11) in the layout of Table 7.1."""
    friction_file: Path | None
    """Where the friction file was also written (``out``), if anywhere."""


def identify_friction(
    log: str | Path,
    robot: str | Path | None = None,
    out: str | Path | None = None,
    topic: str | None = None,
    results: str | Path = "results",
) -> IdentifyResult:
    """Fit the friction model (6.11–6.12) per joint to the logged motions in ``log`` (a
    forcectl log, its run folder, a ROS 2 bag or a rosbag2 folder with one ``.mcap``);
    writes ``results/identify-<UTC time>/`` with the friction file and a report, and the
    friction file to ``out`` too, last. ``robot``: default the one the log's task names;
    ``topic``: the ``JointState`` topic of a bag."""
    from forcectl.identify.document import TABLE_HEADER, write_identification
    from forcectl.identify.workflow import identify_log

    path = Path(log)
    if path.is_dir():  # a forcectl run folder, or a rosbag2 folder with one .mcap file
        found = sorted(path.glob("*.mcap"))
        if (path / "log.mcap").is_file():
            found = [path / "log.mcap"]
        if len(found) != 1:
            raise ForcectlError(f"{log}: expected one .mcap file in the folder, found {len(found)}")
        path = found[0]
    friction_file = Path(out) if out is not None else None
    if friction_file is not None and not friction_file.parent.is_dir():
        raise ForcectlError(
            f"--out {friction_file}: the folder {friction_file.parent} does not exist"
        )
    ident = identify_log(path, Path(robot) if robot is not None else None, topic)
    with _output_dir(results, "identify") as out_dir:
        rows = write_identification(ident, out_dir, friction_file)
    return IdentifyResult(out_dir, ident, TABLE_HEADER, rows, friction_file)


def analyze_stability(
    task: str | Path | None = None,
    G: float | None = None,
    R: float | None = None,
    Ts: float = 0.004,
    K_amb: float = 1000.0,
    K_amb_range: tuple[float, float] | None = None,
    overrides: Sequence[str] = (),
    results: str | Path = "results",
) -> StabilityResult:
    """The force loop (4.27–4.30) of every force constraint of ``task``, or of ``G`` and
    ``R`` (with ``Ts`` [s] and ``K_amb`` [N/m]); recommends δ1 and K for a contact stiffness
    in ``K_amb_range`` [N/m] (default ×0.5 to ×2 of the declared one). Writes
    ``results/stability-<UTC time>/`` with ``stability.json``, ``report.md`` and figures."""
    from forcectl.analyze.document import write_stability
    from forcectl.analyze.workflow import choose_loops, judge

    compiled = load(task, overrides) if task is not None else None
    loops, source = choose_loops(compiled, G, R, Ts, K_amb)
    verdicts = [judge(loop, K_amb_range) for loop in loops]
    with _output_dir(results, "stability") as out_dir:
        return write_stability(verdicts, out_dir, source)


def reproduce(
    quick: bool = False,
    only: Sequence[str] = (),
    workers: int | None = None,
    executor: str = "local",
    address: str | None = None,
    results: str | Path = "results",
    progress: SweepProgress | None = None,
    plant: str | None = None,
) -> Reproduction:
    """Run the thesis' findings (``only`` some, by name) as sweeps and judge each into
    ``results/reproduction-<UTC time>/``; ``quick`` is the CI-sized version. ``plant``:
    every study on it; a finding it cannot run yet is not run and not judged, saying why."""
    from forcectl.reproduce.workflow import reproduce as run_findings
    from forcectl.reproduce.workflow import select
    from forcectl.series.executors import ExecutorChoice

    where = ExecutorChoice(executor, workers, address)
    return run_findings(select(only), quick, where, Path(results), progress, plant)


def check(
    baselines: Sequence[str | Path] = (),
    update: bool = False,
    junit: str | Path | None = None,
    markdown: str | Path | None = None,
    workers: int | None = None,
    results: str | Path = "results",
    progress: CheckProgress | None = None,
    strict: bool = False,
    plant: str | None = None,
) -> CheckResult:
    """Rerun the baselines (files, or folders of them; default: the default set of
    ``results/baselines/``; ``plant``: only those on it, a file named on another is an
    error) and test their metrics; ``CheckResult.exit_code`` is 0 when everything holds,
    1 on a regression, 4 with ``strict`` when no metric regressed but a run broke a
    declared limit (one row each). Writes ``results/check-<UTC time>/`` (the runs,
    ``check.json``, ``report.md``), JUnit XML to ``junit`` and the Markdown summary to
    ``markdown``. ``update`` stores this run's values in the baseline files, keeping their
    tolerances and comments. Bad input raises ``ForcectlError`` before anything runs (a
    metric the summary lacks: after). The runs are local worker processes (``workers``,
    default the number of cores): a script needs ``if __name__ == "__main__":``."""
    from forcectl.check.document import check_outputs, write_check
    from forcectl.check.workflow import run_check, select_baselines

    if workers is not None and workers < 1:
        raise ForcectlError(f"--workers must be >= 1, got {workers}")
    junit_path, markdown_path = (None if p is None else Path(p) for p in (junit, markdown))
    check_outputs(junit_path, markdown_path)
    chosen, skipped = select_baselines([Path(p) for p in baselines], plant)
    result = run_check(chosen, skipped, Path(results), workers, update, progress, strict, plant)
    write_check(result, markdown_path, junit_path)
    return result
