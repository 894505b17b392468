"""Room on the disk for a run's log: watched while the run goes, so that a disk that fills
stops the run as a fault while its log can still be closed readable (its index written)
and its report made, instead of every write failing after it filled."""

from __future__ import annotations

import errno
import shutil
from pathlib import Path

from forcectl.errors import RunFault
from forcectl.recording.writer import CHUNK_SIZE

RESERVE = 4 * 2**20
"""Bytes kept in hand [B]: the log's open chunk and index (a chunk is 256 kB), the
summary, the report and its figures (about 1 MB)."""

EVERY = 250
"""Cycles between two looks (1 s at 4 ms; a look is one ``statvfs``, a few µs)."""


class DiskFull(RunFault):
    """No space left where a run writes: a fault of the machine, exit 3."""


def no_space(folder: Path, free: int | None = None) -> DiskFull:
    """The one line a full disk is said in."""
    left = (
        ""
        if free is None
        else f" ({free / 2**20:.1f} MiB free, {RESERVE // 2**20} MiB kept in hand)"
    )
    return DiskFull(
        f"no space left on the device of {folder}{left}: the run stopped so that its log "
        "closes readable"
    )


def is_no_space(error: BaseException | str) -> bool:
    """Whether an error (or a log process' stderr) is the disk that filled (ENOSPC)."""
    if isinstance(error, OSError) and error.errno == errno.ENOSPC:
        return True
    text = str(error)
    return "No space left on device" in text or "os error 28" in text


def disk_filled(folder: Path) -> bool:
    """Whether the disk of ``folder`` is full to less than a log chunk (what an I/O error
    that does not say ENOSPC, the MCAP SDK's, is then taken for)."""
    try:
        return shutil.disk_usage(folder).free < CHUNK_SIZE
    except OSError:
        return False


class DiskRoom:
    """Looks at the free space of ``folder`` every ``EVERY`` cycles."""

    def __init__(self, folder: Path, reserve: int = RESERVE, every: int = EVERY) -> None:
        self.folder = folder
        self.reserve = reserve
        self.every = every

    def short(self, cycle: int) -> DiskFull | None:
        """The fault to stop on at ``cycle`` when less than the reserve is left, else None."""
        if cycle % self.every:
            return None
        free = shutil.disk_usage(self.folder).free
        return no_space(self.folder, free) if free < self.reserve else None
