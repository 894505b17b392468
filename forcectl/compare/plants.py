"""``forcectl compare plants``: one task on the kinematic plant and on MuJoCo with each drive.

The plants a comparison runs (``PlantChoice``), each compiled from the same task file and
``--set`` overrides before anything is written (``compile_plants``: a task the MuJoCo plant
refuses is one line saying so); then one run each into a hidden folder, which becomes
``results/compare-plants-<UTC time>/`` (or ``--out``) in one rename once it is whole
(``staged_output``), so that a failure or Ctrl-C leaves nothing. ``plant_document`` writes
its report; ``plant_figures`` its overlays.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import time
import uuid
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from forcectl.errors import ForcectlError, SpecError
from forcectl.run.outcome import EXIT_INTERRUPTED, EXIT_TERMINATED, RunProgress
from forcectl.run.session import RunResult, new_run_dir, run_task
from forcectl.spec.plant import DRIVES, MujocoPlant, Plant, plant_kind
from forcectl.stack import CompiledTask
from forcectl.types import StageProgress

if TYPE_CHECKING:
    from forcectl.compare.plant_document import PlantComparison

FOLDER = "compare-plants"
"""The output folder's name before its UTC time."""
WRITING = "the figures and the report"
"""What a comparison does after its runs, for a progress line (then 1.0: every run done)."""


@dataclass(frozen=True)
class PlantChoice:
    """One plant a comparison runs the task on: the kinematic plant (``drive`` None), or
    MuJoCo with one of its drives (``spec.plant.DRIVES``)."""

    kind: str
    drive: str | None = None

    @property
    def label(self) -> str:
        """``kinematic``, ``mujoco/servo``: the row's name in tables, figures and JSON."""
        return self.kind if self.drive is None else f"{self.kind}/{self.drive}"

    @property
    def folder(self) -> str:
        """The run's folder under ``runs/``: the label as a file name."""
        return self.label.replace("/", "-")

    def overrides(self, plant: Plant) -> list[str]:
        """The ``--set`` assignments that put a task whose plant is ``plant`` on this one:
        on MuJoCo, the options the task sets itself with this drive; the kinematic plant
        where the task is on another (``run --plant``'s rule)."""
        if self.drive is None:
            return [] if plant_kind(plant) == self.kind else [f"plant={self.kind}"]
        own = (
            plant.mujoco.model_dump(mode="json", exclude_unset=True)
            if isinstance(plant, MujocoPlant)
            else {}
        )
        return [f"plant={json.dumps({'mujoco': {**own, 'drive': self.drive}})}"]


KINEMATIC = PlantChoice("kinematic")


def choose_plants(drives: Sequence[str] | None) -> list[PlantChoice]:
    """The kinematic plant, then MuJoCo with each of ``drives`` (default every one, in
    ``DRIVES``' order); an unknown drive is a ``ForcectlError`` naming the known ones."""
    asked = list(dict.fromkeys(drives)) if drives else list(DRIVES)
    unknown = [d for d in asked if d not in DRIVES]
    if unknown:
        raise ForcectlError(f"--drives {','.join(unknown)}: a drive is one of {', '.join(DRIVES)}")
    return [KINEMATIC, *(PlantChoice("mujoco", d) for d in asked)]


def compile_plants(
    path: Path, overrides: Sequence[str], choices: Sequence[PlantChoice]
) -> dict[PlantChoice, CompiledTask]:
    """Every choice's task compiled, so that nothing runs before all are known good: bad
    input is the loader's one located line; a task only MuJoCo refuses (``sensing:
    observer``, waviness) says so, with the drives that refuse it if not all do."""
    from forcectl.spec.load import load_task
    from forcectl.stack import compile_task
    from forcectl.world import mujoco

    if not path.is_file():
        raise ForcectlError(f"{path}: no such task file")
    plant = load_task(path, overrides).spec.plant  # bad input says so here

    def compiled(choice: PlantChoice) -> CompiledTask:
        return compile_task(load_task(path, [*overrides, *choice.overrides(plant)]))

    tasks = {KINEMATIC: compiled(KINEMATIC)}
    on_mujoco = [c for c in choices if c.kind == "mujoco"]
    if on_mujoco and not mujoco.available():
        raise ForcectlError(f"compare plants needs MuJoCo, not installed: {mujoco.INSTALL}")
    refused: dict[str, SpecError] = {}
    for choice in on_mujoco:
        try:
            tasks[choice] = compiled(choice)
        except SpecError as exc:
            refused[str(choice.drive)] = exc
    if refused:
        which = "the MuJoCo plant"
        if len(refused) < len(on_mujoco):
            drives = "drive" if len(refused) == 1 else "drives"
            which += f" with {drives} {', '.join(refused)}"
        first = next(iter(refused.values()))
        raise ForcectlError(f"{which} refuses the task (the kinematic plant runs it): {first}")
    return {c: tasks[c] for c in choices}


@dataclass
class PlantRun:
    """One plant's run of the task, and how long it took on the wall clock."""

    choice: PlantChoice
    result: RunResult
    wall_time: float
    """[s], the run and its report."""

    @property
    def label(self) -> str:
        return self.choice.label

    @property
    def kind(self) -> str:
        return self.choice.kind

    @property
    def drive(self) -> str | None:
        return self.choice.drive


class ComparisonStopped(KeyboardInterrupt):
    """Ctrl-C or SIGTERM during a run: the comparison ends, its folder removed."""

    def __init__(self, exit_code: int) -> None:
        super().__init__(exit_code)
        self.exit_code = exit_code


STOPPED = {"interrupted": EXIT_INTERRUPTED, "terminated": EXIT_TERMINATED}


def run_plants(
    tasks: dict[PlantChoice, CompiledTask],
    runs_dir: Path,
    progress: StageProgress | None = None,
    finished: Callable[[PlantRun], None] | None = None,
) -> list[PlantRun]:
    """Run each plant's task into ``runs_dir/<folder>/``, one after the other; a run that
    was stopped (Ctrl-C, SIGTERM) stops the comparison (``ComparisonStopped``), one that
    faulted is kept as it ended."""
    runs = []
    for k, (choice, task) in enumerate(tasks.items(), start=1):
        what = f"{choice.label} ({k}/{len(tasks)})"

        def step(where: RunProgress, what: str = what) -> None:
            if progress is not None:
                late = "" if where.stage == "simulating" else f", {where.stage}"
                progress(what + late, where.t)

        started = time.perf_counter()
        result = run_task(task, out_dir=runs_dir / choice.folder, progress=step)
        run = PlantRun(choice, result, time.perf_counter() - started)
        if result.outcome.status in STOPPED:
            raise ComparisonStopped(STOPPED[result.outcome.status])
        runs.append(run)
        if finished is not None:
            finished(run)
    return runs


def file_sha256(path: Path) -> str:
    """The task file's SHA-256, as its report cites it."""
    return hashlib.sha256(path.read_bytes()).hexdigest()


def check_out(out: Path | None) -> None:
    """``--out`` names a folder still to make, in one that exists."""
    if out is None:
        return
    if out.exists():
        raise ForcectlError(f"--out {out}: already exists; name a new folder")
    if not out.parent.is_dir():
        raise ForcectlError(f"--out {out}: the folder {out.parent} does not exist")


@contextmanager
def staged_output(results: Path, out: Path | None) -> Iterator[tuple[Path, Callable[[], Path]]]:
    """A hidden folder to fill beside where the output goes, and ``publish()``, which
    renames it to ``out`` or ``results/compare-plants-<UTC time>/`` in one step and
    returns that. Left unpublished (a failure, Ctrl-C), it is removed: nothing is
    written. An ``OSError`` becomes a ``ForcectlError`` saying the results were not."""
    parent = out.parent if out is not None else results
    made_parent = not parent.exists()
    try:
        parent.mkdir(parents=True, exist_ok=True)
        staging = parent / f".{FOLDER}-{uuid.uuid4().hex[:12]}.partial"
        staging.mkdir()
    except OSError as exc:
        raise ForcectlError(f"cannot write the results in {parent}: {exc.strerror}") from None
    published: list[Path] = []

    def publish() -> Path:
        final = out if out is not None else new_run_dir(results, FOLDER)
        staging.replace(final)  # over new_run_dir's empty folder: one rename
        published.append(final)
        return final

    try:
        yield staging, publish
    except OSError as exc:
        raise ForcectlError(f"cannot write the results: {exc}") from exc
    finally:
        if not published:
            shutil.rmtree(staging, ignore_errors=True)
            if made_parent and not any(parent.iterdir()):
                parent.rmdir()


def command_line(
    task: Path, overrides: Sequence[str], drives: Sequence[str] | None, out: Path | None
) -> str:
    """The ``forcectl compare plants`` command that makes this comparison again."""
    import shlex

    parts = ["forcectl", "compare", "plants", str(task)]
    for assignment in overrides:
        parts += ["--set", assignment]
    if drives:
        parts += ["--drives", ",".join(drives)]
    if out is not None:
        parts += ["--out", str(out)]
    return shlex.join(parts)


def compare_plants(
    task: str | Path,
    drives: Sequence[str] | None = None,
    overrides: Sequence[str] = (),
    results: str | Path = "results",
    out: str | Path | None = None,
    progress: StageProgress | None = None,
    finished: Callable[[PlantRun], None] | None = None,
) -> PlantComparison:
    """Run ``task`` (with ``overrides``) on the kinematic plant and on MuJoCo with each of
    ``drives`` (default every one), and write them side by side into ``out`` or
    ``results/compare-plants-<UTC time>/``, whole or not at all. Every plant's task is
    compiled first: bad input raises ``ForcectlError`` before anything is written.
    ``progress``: (which run, its simulated time [s]), then (``WRITING``, 1.0);
    ``finished``: each run as it ends.
    Ctrl-C or SIGTERM raises ``ComparisonStopped`` and leaves nothing."""
    from forcectl.compare.plant_document import write_comparison

    path, out_path = Path(task), None if out is None else Path(out)
    choices = choose_plants(drives)
    check_out(out_path)
    tasks = compile_plants(path, overrides, choices)
    task_hash = file_sha256(path)
    command = command_line(path, overrides, drives, out_path)
    with staged_output(Path(results), out_path) as (staging, publish):
        runs = run_plants(tasks, staging / "runs", progress, finished)
        if progress is not None:
            progress(WRITING, 1.0)
        comparison = write_comparison(runs, staging, path, task_hash, overrides, command)
        comparison.out_dir = publish()
    return comparison
