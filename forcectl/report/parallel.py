"""Figures drawn two at a time: some in a forked child of this process, the rest here.

Only for a process with no threads of its own at work, such as a run's log process
(``forcectl.run.log_process``): ``fork`` copies the run's messages and the imported
matplotlib for nothing, where a new process would import and read them again. A child that
fails has its figures drawn here instead, where the error (if any) is raised as usual.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path

from forcectl.recording.reader import RunLog

Draw = Callable[[RunLog, Path], bool]
"""Draws a figure into the path; whether the figure applied (False: nothing written)."""


def draw_all(
    log: RunLog,
    out_dir: Path,
    figures: Sequence[tuple[str, Draw]],
    fork: bool,
    meanwhile: Callable[[], None] | None = None,
) -> list[bool]:
    """Every ``(file name, draw)`` of ``figures``, in order: which were drawn. With
    ``fork``, the first half are drawn by a child while this process does ``meanwhile``
    (the report's metrics), then draws the rest; without, ``meanwhile`` comes first."""
    if not fork or len(figures) < 2:
        if meanwhile is not None:
            meanwhile()
        return [draw(log, out_dir / name) for name, draw in figures]
    half = len(figures) // 2
    theirs, ours = figures[:half], figures[half:]
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: its figures, one byte each (drawn or not), and out
        code = 1
        try:
            os.close(read)
            os.write(write, bytes(draw(log, out_dir / name) for name, draw in theirs))
            code = 0
        finally:
            os._exit(code)
    os.close(write)
    if meanwhile is not None:
        meanwhile()
    mine = [draw(log, out_dir / name) for name, draw in ours]
    with os.fdopen(read, "rb") as answer:
        said = answer.read()
    _, status = os.waitpid(pid, 0)
    if status != 0 or len(said) != len(theirs):
        return [draw(log, out_dir / name) for name, draw in theirs] + mine
    return [bool(b) for b in said] + mine
