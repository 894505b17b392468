"""A log cut by SIGKILL or a power loss is read up to its last complete chunk."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from forcectl.api import load, rebuild_report, run
from forcectl.recording.reader import LogError, read_log
from tests.locations import TASKS


@pytest.fixture(scope="module")
def whole(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("whole")
    task = load(TASKS / "wipe_circle.yaml", ["phases.wipe.path.circle.turns=0.02"])
    return run(task, results=out).out_dir / "log.mcap"


def cut(log: Path, fraction: float, where: Path) -> Path:
    data = log.read_bytes()
    where.mkdir(parents=True, exist_ok=True)
    (where / "log.mcap").write_bytes(data[: int(len(data) * fraction)])
    return where / "log.mcap"


def test_a_cut_log_is_read_up_to_its_last_complete_chunk(whole: Path, tmp_path: Path) -> None:
    full = read_log(whole)
    assert full.truncated is None
    part = read_log(cut(whole, 0.6, tmp_path))
    t_full, t_part = full.column("/force", "t"), part.column("/force", "t")
    assert 0 < t_part.size < t_full.size
    # what was read is exactly the beginning of the run, message for message
    np.testing.assert_array_equal(t_part, t_full[: t_part.size])
    np.testing.assert_array_equal(
        part.column("/force", "measured"), full.column("/force", "measured")[: t_part.size]
    )
    last = max(m["t"] for messages in part.messages.values() for m in messages)
    assert part.truncated is not None and f"t = {last:.3f} s" in part.truncated
    assert {"task", "config", "robot"} <= set(part.metadata)


def test_the_report_of_a_cut_log_says_where_and_why_it_ends(whole: Path, tmp_path: Path) -> None:
    log = cut(whole, 0.5, tmp_path / "run")
    metrics = rebuild_report(log.parent)
    assert metrics["outcome"]["status"] == "truncated"
    report = (log.parent / "report.md").read_text()
    assert "did not complete" in report and "last complete chunk" in report


def test_a_log_cut_before_any_message_is_not_readable(whole: Path, tmp_path: Path) -> None:
    with pytest.raises(LogError, match="not a readable MCAP log"):
        read_log(cut(whole, 0.001, tmp_path))
