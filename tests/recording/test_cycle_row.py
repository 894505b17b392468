"""A cycle's row (``recording.cycle_row``): the messages made from it are those the
schemas describe, with what the cycle lacks as null; written by ``LogWriter`` or through a
log process, the file's messages are the same bytes; a run gives the same log either way."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import orjson
import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from forcectl import api
from forcectl.recording import cycle_row as rows
from forcectl.recording.cycle_row import CycleRow, RowLayout
from forcectl.recording.process import LogProcess
from forcectl.recording.writer import LogWriter
from tests.e2e.test_faults import FailingAfter

JOINTS = ("j1", "j2", "j3")
LEVELS = ("limits", "force", "path")


class _Messages:
    """A ``MessageSink`` that keeps what it is given, decoded."""

    def __init__(self) -> None:
        self.json: list[tuple[str, float, Any]] = []
        self.raw: list[tuple[str, float, bytes]] = []

    def write(self, topic: str, t: float, message: dict[str, Any]) -> None:
        self.json.append(
            (topic, t, orjson.loads(orjson.dumps(message, option=orjson.OPT_SERIALIZE_NUMPY)))
        )

    def write_raw(self, topic: str, t: float, data: bytes) -> None:
        self.raw.append((topic, t, data))


def _joint_states(tmp_path: Path, row: CycleRow) -> Any:
    """The row's ``/joint_states`` as ``mcap_ros2`` decodes it from a written log."""
    path = tmp_path / "row.mcap"
    log = LogWriter(path)
    log.write_cycle(row)
    log.close()
    with path.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        ((_, _, _, decoded),) = reader.iter_decoded_messages(topics=["/joint_states"])
    return decoded


def _filled(layout: RowLayout, flags: int, k: int = 0) -> CycleRow:
    """A row whose every double is its index plus ``k`` (flags and status aside)."""
    row = CycleRow(layout)
    row.data[:] = np.arange(row.data.size, dtype=float) + k
    row.data[rows.HEAD] = (0.004 * k, flags, 1)  # status 1: hierarchy_not_honoured
    return row


def test_a_full_rows_messages_carry_every_value_at_its_place(tmp_path: Path) -> None:
    layout = RowLayout(0, "wipe", JOINTS, LEVELS)
    every = (
        rows.PATH | rows.EFFORT | rows.TANGENTIAL | rows.POSITION_REF | rows.PATH_ERROR
        | rows.REFERENCE | rows.LOWER | rows.UPPER | rows.TRUTH | rows.TRACKING
    )  # fmt: skip
    row = _filled(layout, every)
    n_scalars = len(rows.SCALARS)
    scalar = {name: float(k) for k, name in enumerate(rows.SCALARS)}
    start = n_scalars

    def take(size: int) -> list[float]:
        nonlocal start
        values = [float(x) for x in range(start, start + size)]
        start += size
        return values

    q, qd, qdd, effort, torque = (take(3) for _ in range(5))
    position, xzx, ref, tangential, residuals = take(3), take(3), take(3), take(2), take(3)
    take(3)  # the contact force, whence τ: in no message of its own
    tracking = take(3)
    assert start == row.data.size

    sink = _Messages()
    row.write_messages(sink)
    topics = [topic for topic, _, _ in sink.json]
    assert topics == ["/joint_state", "/path", "/tool", "/force", "/tracking", "/solver"]
    messages = {topic: message for topic, _, message in sink.json}
    assert messages["/joint_state"] == {
        "t": 0.0, "phase": "wipe", "name": list(JOINTS), "position": q, "velocity": qd,
        "acceleration": qdd, "effort": effort, "torque": torque,
    }  # fmt: skip
    assert messages["/path"] == {
        "t": 0.0, "phase": "wipe",
        **{k: scalar[k] for k in ("s", "sd", "sdd", "s_ref", "sd_ref", "sd_max", "s_end")},
    }  # fmt: skip
    assert messages["/tool"] == {
        "t": 0.0, "phase": "wipe", "position": position, "orientation_xzx": xzx,
        "position_ref": ref, "path_error": scalar["path_error"],
    }  # fmt: skip
    assert messages["/force"] == {
        "t": 0.0, "phase": "wipe",
        **{k: scalar[k] for k in ("measured", "true", "reference", "lower", "upper", "depth")},
        "penetration": scalar["penetration"], "surface_height": scalar["height"],
        "tangential": tangential,
    }  # fmt: skip
    assert messages["/tracking"] == {
        "t": 0.0, "phase": "wipe", "error": tracking, "peak": max(tracking),
    }  # fmt: skip
    assert messages["/solver"] == {
        "t": 0.0, "phase": "wipe", "status": "hierarchy_not_honoured", "levels": list(LEVELS),
        "residuals": residuals,
        **{k: scalar[k] for k in ("model_time", "constraints_time", "solve_time", "cycle_time")},
        "qp_solves": scalar["qp_solves"],
    }  # fmt: skip

    ((topic, t, _),) = sink.raw
    assert topic == "/joint_states" and t == 0.0
    decoded = _joint_states(tmp_path, row)
    assert list(decoded.name) == list(JOINTS)
    assert list(decoded.position) == q and list(decoded.velocity) == qd
    assert list(decoded.effort) == effort


def test_what_a_cycle_lacks_is_null_and_a_joint_move_has_no_path_message(
    tmp_path: Path,
) -> None:
    layout = RowLayout(3, "approach", JOINTS, LEVELS[:2])
    row = _filled(layout, flags=0)
    row.residuals[:] = (math.inf, math.nan)
    sink = _Messages()
    row.write_messages(sink)
    messages = {topic: message for topic, _, message in sink.json}
    assert "/path" not in messages
    assert messages["/joint_state"]["effort"] is None
    assert messages["/tool"]["position_ref"] is None and messages["/tool"]["path_error"] is None
    force = messages["/force"]
    assert (force["reference"], force["lower"], force["upper"], force["tangential"]) == (None,) * 4
    assert force["penetration"] is None and force["surface_height"] is None  # a robot
    assert "/tracking" not in messages
    assert messages["/solver"]["residuals"] == [-1.0, -1.0]  # a level not solved
    assert len(_joint_states(tmp_path, row).effort) == 0


def test_a_row_of_another_layout_is_refused() -> None:
    with pytest.raises(ValueError, match="phase 'wipe' has"):
        CycleRow(RowLayout(0, "wipe", JOINTS, LEVELS), np.zeros(5))


def _messages(path: Path) -> list[tuple[str, int, bytes]]:
    with path.open("rb") as f:
        return [
            (channel.topic, message.log_time, message.data)
            for _, channel, message in make_reader(f).iter_messages(log_time_order=False)
        ]


def test_rows_through_a_log_process_are_the_bytes_a_log_writer_writes(tmp_path: Path) -> None:
    layouts = [RowLayout(0, "approach", JOINTS, LEVELS[:1]), RowLayout(1, "wipe", JOINTS, LEVELS)]
    logs = (
        LogWriter(tmp_path / "writer.mcap"),
        LogProcess(tmp_path / "process.mcap", "forcectl.run.log_process"),
    )
    for log in logs:
        for k in range(3000):  # several flushes; rows of both layouts, interleaved with events
            layout = layouts[k // 1000 % 2]
            log.write_cycle(_filled(layout, flags=(k * 37) % 256, k=k))
            if k % 500 == 0:
                log.write(
                    "/events",
                    0.004 * k,
                    {"t": 0.004 * k, "phase": layout.phase, "kind": "warning", "message": f"n°{k}"},
                )
        log.close()
    written, through = (_messages(tmp_path / name) for name in ("writer.mcap", "process.mcap"))
    assert (
        len(written) == 3000 * 6 - sum(1 for k in range(3000) if not (k * 37) % 256 & rows.PATH) + 6
    )
    assert through == written


def _same_but_times(one: list[tuple[str, int, bytes]], two: list[tuple[str, int, bytes]]) -> None:
    """The same messages, in the same order, but for the measured compute times."""
    assert [m[:2] for m in one] == [m[:2] for m in two]
    timed = ("model_time", "constraints_time", "solve_time", "cycle_time")
    for (topic, _, a), (_, _, b) in zip(one, two, strict=True):
        if topic == "/solver":
            x, y = orjson.loads(a), orjson.loads(b)
            for key in timed:
                x.pop(key), y.pop(key)
            assert x == y
        else:
            assert a == b, topic


def test_a_run_logs_the_same_messages_with_or_without_a_log_process(tmp_path: Path) -> None:
    task = api.load(api.shipped_task("wipe_circle"), ["phases.wipe.path.circle.turns=0.05"])
    logs = []
    for on in (False, True):
        result = api.run(task, results=tmp_path / str(on), log_process=on)
        assert result.outcome.status == "completed"
        logs.append(_messages(result.out_dir / "log.mcap"))
    _same_but_times(*logs)


def test_a_failed_run_with_its_problems_logs_the_same_with_or_without_a_log_process(
    tmp_path: Path,
) -> None:
    """The failed cycle's row, the stop's braking, the events and the recorded problems."""
    task = api.load(api.shipped_task("wipe_circle"), ["phases.wipe.path.circle.turns=0.02"])
    logs = []
    for on in (False, True):
        result = api.run(
            task, results=tmp_path / str(on), solver=FailingAfter(1200), record_problems=True,
            log_process=on,
        )  # fmt: skip
        assert result.outcome.status == "failed"
        logs.append(_messages(result.out_dir / "log.mcap"))
    statuses = [orjson.loads(m[2])["status"] for m in logs[0] if m[0] == "/solver"]
    assert statuses[-1] == "failed" and statuses.count("failed") == 1
    assert sum(1 for m in logs[0] if m[0] == "/problem") == len(statuses)
    _same_but_times(*logs)
