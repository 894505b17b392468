"""A disk that fills under a run: a fault said in one line (exit 3), the log closed
readable, an earlier run in the same folder intact."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

from forcectl.recording.reader import read_log
from forcectl.recording.room import RESERVE, DiskFull, DiskRoom, is_no_space
from tests.clirun import forcectl
from tests.locations import TASKS


def test_the_room_is_looked_at_every_so_many_cycles(tmp_path: Path) -> None:
    room = DiskRoom(tmp_path, reserve=2**62, every=250)  # more than any disk has
    assert isinstance(room.short(0), DiskFull) and isinstance(room.short(500), DiskFull)
    assert room.short(1) is None and room.short(249) is None  # no look between
    assert DiskRoom(tmp_path, reserve=0).short(0) is None
    message = str(room.short(0))
    assert message.startswith(f"no space left on the device of {tmp_path}")


def test_enospc_is_known_however_it_comes() -> None:
    assert is_no_space(OSError(28, "No space left on device"))
    assert is_no_space("thread panicked: Os { code: 28, kind: StorageFull } (os error 28)")
    assert not is_no_space(OSError(13, "Permission denied"))


@pytest.fixture
def tiny_disk(tmp_path: Path):
    """A 7 MiB tmpfs (root only, where the machine lets a test mount one)."""
    where = tmp_path / "tiny"
    where.mkdir()
    if os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root")
    mounted = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=7m", "tmpfs", str(where)], capture_output=True
    )
    if mounted.returncode != 0:
        pytest.skip(f"this machine does not let a test mount a tmpfs: {mounted.stderr!r}")
    yield where
    subprocess.run(["umount", str(where)], check=False)


def test_a_full_disk_stops_the_run_as_a_fault(tiny_disk: Path) -> None:
    task = str(TASKS / "wipe_circle.yaml")
    first = forcectl("run", task, "--set", "phases.wipe.path.circle.turns=0.02",
                     "--results", str(tiny_disk), "-q", timeout=120)  # fmt: skip
    assert first.returncode == 0, first.stderr
    (earlier,) = tiny_disk.iterdir()
    before = (earlier / "summary.json").read_text()
    second = forcectl("run", task, "--set", "phases.wipe.path.circle.turns=0.25",
                      "--results", str(tiny_disk), "-q", timeout=120)  # fmt: skip
    assert second.returncode == 3, second.stderr
    out = second.stdout + second.stderr
    assert "no space left on the device of" in out and "Traceback" not in out
    assert out.count("error logging message") == 0
    (later,) = [d for d in tiny_disk.iterdir() if d != earlier]
    log = read_log(later / "log.mcap")
    assert log.truncated is None and log.messages["/joint_state"]  # closed, readable
    summary = json.loads((later / "summary.json").read_text())
    assert summary["outcome"]["status"] == "failed" and summary["outcome"]["exit_code"] == 3
    assert (earlier / "summary.json").read_text() == before  # the earlier run intact
    assert RESERVE > 0
