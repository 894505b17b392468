"""The log written by a process of its own (``recording.process``): what the run hands to
``LogProcess`` is in the file, message for message; a run that dies leaves a finalised log
that says it crashed; a log process that dies is a ``LogProcessError``; ``serve`` answers
the run's request with ``finish`` (its value, or its traceback); and a run's metrics are
those of its log read back."""

from __future__ import annotations

import io
import math
import os
import pickle
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import orjson
import pytest
from mcap.reader import make_reader

from forcectl import api
from forcectl.errors import ForcectlError
from forcectl.recording import process
from forcectl.recording.cycle_row import RowLayout
from forcectl.recording.process import (
    CHANNELS,
    END,
    FLUSH_BYTES,
    HEADER,
    MESSAGE,
    METADATA,
    OPEN,
    PIPE_BYTES,
    Finish,
    LogProcess,
    LogProcessError,
)
from forcectl.recording.reader import LogError, RunLog, read_log
from forcectl.recording.schemas import TOPICS
from forcectl.recording.writer import CHUNK_SIZE
from forcectl.report.run_report import write_report
from tests.recording.test_cycle_row import JOINTS, LEVELS, _filled

PROGRAM = "forcectl.run.log_process"


def _json(value: Any) -> Any:
    """What a message value reads back as, derived without the writer: arrays as lists of
    floats, NaN and infinity (which JSON lacks) as None."""
    if isinstance(value, np.ndarray):
        return [_json(float(x)) for x in value]
    if isinstance(value, dict):
        return {k: _json(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_json(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _force(k: int, rng: np.random.Generator) -> dict[str, Any]:
    t = 0.004 * k
    tangential = rng.normal(size=2)
    if k % 5 == 0:
        tangential[1] = math.nan
    return {
        "t": t,
        "phase": "wipe",
        "measured": math.nan if k % 7 == 3 else float(rng.normal(10.0, 1.0)),
        "true": float(rng.normal(10.0, 1.0)),
        "reference": None if k % 2 else 10.0,
        "lower": None,
        "upper": None,
        "depth": math.inf if k % 11 == 0 else 1e-3 * k,
        "tangential": tangential if k % 3 else None,
    }


def _tool(k: int, rng: np.random.Generator) -> dict[str, Any]:
    return {
        "t": 0.004 * k,
        "phase": "wipe",
        "position": rng.normal(size=3),
        "orientation_xzx": rng.normal(size=9)[::3],  # not contiguous
        "position_ref": None if k % 4 == 0 else rng.normal(size=3),
        "path_error": math.nan if k % 6 == 0 else float(rng.random()),
    }


def _event(k: int) -> dict[str, Any]:
    return {"t": 0.004 * k, "phase": "wipe", "kind": "warning", "message": f"ε n°{k} ✓"}


def _joint_states(k: int) -> bytes:
    return bytes((k + j) % 256 for j in range(16 + k % 9))


def _mcap_messages(path: Path) -> list[tuple[str, int, bytes]]:
    """Every message as the ``mcap`` package's own reader sees it: (topic, log time, data)."""
    with path.open("rb") as f:
        return [
            (channel.topic, message.log_time, message.data)
            for _, channel, message in make_reader(f).iter_messages(log_time_order=False)
        ]


def _wait_until_finalised(path: Path, timeout: float = 20.0) -> RunLog:
    """The log once its writer has closed it (read through its summary), waiting for it."""
    deadline = time.monotonic() + timeout
    while True:
        try:
            log = read_log(path)
        except LogError:
            log = None
        if log is not None and log.truncated is None:
            return log
        if time.monotonic() > deadline:
            raise AssertionError(f"{path} was not finalised within {timeout} s")
        time.sleep(0.1)


def test_messages_and_metadata_are_read_back_as_written(tmp_path: Path) -> None:
    """JSON messages (numpy arrays, NaN as null), raw /joint_states and metadata go through
    the log's process into the file: ``read_log`` gives them in order per topic, and the
    ``mcap`` package's reader sees each on its channel at log time round(t·1e9)."""
    path = tmp_path / "log.mcap"
    rng = np.random.default_rng(7)
    written: list[tuple[str, float, Any]] = []
    log = LogProcess(path, PROGRAM)
    log.metadata("task", {"name": "probe", "yaml": "a: 1\n"})
    for k in range(300):
        t = 0.004 * k + 1e-7  # not a whole number of ns apart
        force, tool = _force(k, rng), _tool(k, rng)
        log.write("/force", t, force)
        log.write("/tool", t, tool)
        written += [("/force", t, force), ("/tool", t, tool)]
        if k % 50 == 0:
            log.write("/events", t, _event(k))
            written.append(("/events", t, _event(k)))
        log.write_raw("/joint_states", t, _joint_states(k))
        written.append(("/joint_states", t, _joint_states(k)))
    log.metadata("outcome", {"status": "completed", "exit_code": "0", "message": "done"})
    assert log.close() is None

    back = read_log(path)
    assert back.truncated is None
    for topic in ("/force", "/tool", "/events"):
        expected = [_json(m) for top, _, m in written if top == topic]
        assert back.messages[topic] == expected, topic
    assert back.messages["/force"][3]["measured"] is None  # NaN: null
    assert back.messages["/force"][5]["tangential"][1] is None
    assert back.messages["/force"][0]["depth"] is None  # infinity: null
    assert all(back.messages[topic] == [] for topic in ("/joint_state", "/path", "/solver"))
    assert back.metadata == {
        "task": {"name": "probe", "yaml": "a: 1\n"},
        "outcome": {"status": "completed", "exit_code": "0", "message": "done"},
    }

    seen = _mcap_messages(path)
    assert len(seen) == len(written)
    for topic in (*TOPICS, "/joint_states"):
        got = [(t_ns, data) for top, t_ns, data in seen if top == topic]
        want = [(round(t * 1e9), m) for top, t, m in written if top == topic]
        assert [t_ns for t_ns, _ in got] == [t_ns for t_ns, _ in want], topic
        if topic == "/joint_states":
            assert [data for _, data in got] == [m for _, m in want]
        else:
            assert [orjson.loads(data) for _, data in got] == [_json(m) for _, m in want]


def test_many_messages_over_several_flushes_and_chunks_all_arrive(tmp_path: Path) -> None:
    """Megabytes of messages (dozens of 64 KiB flushes down the pipe, many MCAP chunks):
    every one is in the file, counted per channel and by ``read_log``."""
    path = tmp_path / "log.mcap"
    rng = np.random.default_rng(11)
    n = 12_000
    sent = 0
    log = LogProcess(path, PROGRAM)
    for k in range(n):
        message = _tool(k, rng)
        log.write("/tool", 0.004 * k, message)
        sent += HEADER.size + len(orjson.dumps(_json(message)))
        log.write_raw("/joint_states", 0.004 * k, _joint_states(k))
        sent += HEADER.size + len(_joint_states(k))
    assert log.close() is None
    assert sent > 20 * FLUSH_BYTES and sent > 4 * CHUNK_SIZE  # what the test is about

    with path.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and summary.statistics is not None
    assert len(summary.chunk_indexes) >= 4
    counts = {
        summary.channels[cid].topic: count
        for cid, count in summary.statistics.channel_message_counts.items()
    }
    assert counts.get("/tool") == n and counts.get("/joint_states") == n
    back = read_log(path)
    assert [m["t"] for m in back.messages["/tool"]] == [0.004 * k for k in range(n)]
    seen = _mcap_messages(path)
    assert sum(topic == "/joint_states" for topic, _, _ in seen) == n


def test_close_is_idempotent(tmp_path: Path) -> None:
    """A second ``close`` does nothing and returns None; the log stays as the first left it."""
    path = tmp_path / "log.mcap"
    log = LogProcess(path, PROGRAM)
    log.write("/events", 0.5, _event(1))
    assert log.close() is None
    size = path.stat().st_size
    assert log.close() is None
    assert log.close(tmp_path) is None  # not answered: the process is gone
    assert path.stat().st_size == size
    assert read_log(path).messages["/events"] == [_event(1)]


_DYING_RUN = """
import math, os, signal, sys
from pathlib import Path
from forcectl.recording.process import LogProcess

log = LogProcess(Path(sys.argv[1]), "forcectl.run.log_process")
log.metadata("task", {"name": "dying"})
for k in range(int(sys.argv[2])):
    t = 0.004 * k
    log.write("/path", t, {"t": t, "phase": "p", "s": float(k), "sd": math.nan, "pad": "x" * 40})
if sys.argv[3] == "exit":
    os._exit(0)
os.kill(os.getpid(), signal.SIGKILL)
"""


@pytest.mark.parametrize("death", ["exit", "sigkill"])
def test_a_run_that_dies_without_closing_leaves_a_finalised_crashed_log(
    tmp_path: Path, death: str
) -> None:
    """The run's process ends without closing its log (``os._exit``, SIGKILL): the log's
    process finalises the file (summary and index) with every message that reached it, in
    order, and an ``outcome`` of status ``crashed``."""
    path = tmp_path / "log.mcap"
    n = 5000

    def message(k: int) -> dict[str, Any]:
        t = 0.004 * k
        return {"t": t, "phase": "p", "s": float(k), "sd": None, "pad": "x" * 40}

    sizes = np.cumsum([HEADER.size + len(orjson.dumps(message(k))) for k in range(n)])
    assert sizes[-1] > 5 * FLUSH_BYTES
    first_batch = int(np.searchsorted(sizes, FLUSH_BYTES)) + 1  # sent by the first flush

    run = subprocess.run(
        [sys.executable, "-c", _DYING_RUN, str(path), str(n), death],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert run.returncode == (0 if death == "exit" else -signal.SIGKILL), run.stderr

    back = _wait_until_finalised(path)
    got = back.messages["/path"]
    assert first_batch <= len(got) <= n
    assert got == [message(k) for k in range(len(got))]  # the first ones, in order
    assert back.metadata["task"] == {"name": "dying"}
    assert back.metadata["outcome"]["status"] == "crashed"
    assert "without closing" in back.metadata["outcome"]["message"]
    assert back.truncated is None


def test_a_dead_log_process_is_a_log_process_error(tmp_path: Path) -> None:
    """The log's process killed, the run's next flush and its close raise
    ``LogProcessError`` (a ``ForcectlError``, one line for the user), not BrokenPipeError."""
    log = LogProcess(tmp_path / "log.mcap", PROGRAM)
    log.write("/events", 0.0, _event(0))
    os.kill(log._process.pid, signal.SIGKILL)
    log._process.wait()
    with pytest.raises(LogProcessError, match="stopped") as raised:
        for k in range(10):  # over 64 KiB: a flush
            log.write_raw("/joint_states", 0.004 * k, bytes(FLUSH_BYTES // 4))
    assert isinstance(raised.value, ForcectlError)
    with pytest.raises(LogProcessError):
        log.metadata("outcome", {"status": "completed", "exit_code": "0", "message": ""})
    with pytest.raises(LogProcessError):
        log.close(tmp_path)


def _frame(kind: int, data: bytes, topic: str | None = None, log_time: int = 0) -> bytes:
    channel = 0 if topic is None else CHANNELS.index(topic)
    return HEADER.pack(kind, channel, log_time, len(data)) + data


def _frames(messages: list[tuple[str, int, bytes]], metadata: dict[str, dict[str, str]]) -> bytes:
    out = [_frame(METADATA, orjson.dumps([name, values])) for name, values in metadata.items()]
    out += [_frame(MESSAGE, data, topic, log_time) for topic, log_time, data in messages]
    return b"".join(out)


def _serve(path: Path, frames: bytes, finish: Finish) -> bytes:
    """``serve``, in this process, of ``frames`` into the log at ``path`` (named by the
    first frame, as a run does): its answer."""
    answer = io.BytesIO()
    process.serve(io.BytesIO(_frame(OPEN, str(path).encode()) + frames), answer, finish)
    return answer.getvalue()


def test_a_failing_finish_is_answered_with_its_traceback(tmp_path: Path) -> None:
    """``finish`` raises: the answer is (False, its traceback), which names the error, and
    the log was finalised before (every message, its metadata)."""
    path = tmp_path / "log.mcap"
    events = [_event(k) for k in range(20)]
    source = _frames(
        [("/events", 4_000_000 * k, orjson.dumps(e)) for k, e in enumerate(events)],
        {"task": {"name": "failing"}},
    ) + _frame(END, pickle.dumps({"run_dir": "x"}))
    requests: list[Any] = []

    def finish(log: RunLog, request: Any) -> Any:
        requests.append(request)
        raise RuntimeError("the report broke at phase 3")

    ok, text = pickle.loads(_serve(path, source, finish))
    assert ok is False
    assert "RuntimeError: the report broke at phase 3" in text and "Traceback" in text
    assert requests == [{"run_dir": "x"}]
    back = read_log(path)
    assert back.truncated is None
    assert back.messages["/events"] == events
    assert back.metadata == {"task": {"name": "failing"}}  # ended: no crashed outcome


def test_finish_gets_every_kept_message_in_order_and_the_metadata(tmp_path: Path) -> None:
    """``finish`` gets the run's log as the file has it, parsed (more than one batch of a
    topic, interleaved with others), without /problem (not kept), and the request; its value
    is the answer (True, value)."""
    path = tmp_path / "log.mcap"
    rng = np.random.default_rng(5)
    n = 2 * process.BATCH + 77
    by_topic: dict[str, list[dict[str, Any]]] = {"/force": [], "/path": [], "/events": []}
    stream: list[tuple[str, int, bytes]] = []
    for k in range(n):
        force = _json(_force(k, rng))
        by_topic["/force"].append(force)
        stream.append(("/force", 4_000_000 * k, orjson.dumps(force)))
        if k % 3 == 0:
            path_message = {"t": 0.004 * k, "phase": "p", "s": float(k)}
            by_topic["/path"].append(path_message)
            stream.append(("/path", 4_000_000 * k, orjson.dumps(path_message)))
        if k % 500 == 0:
            by_topic["/events"].append(_event(k))
            stream.append(("/events", 4_000_000 * k, orjson.dumps(_event(k))))
            problem = {"t": 0.004 * k, "phase": "p", "n_variables": 1, "levels": []}
            stream.append(("/problem", 4_000_000 * k, orjson.dumps(problem)))
        stream.append(("/joint_states", 4_000_000 * k, _joint_states(k)))
    metadata = {"task": {"name": "kept", "path": "t.yaml"}, "robot": {"name": "r"}}
    request = {"run_dir": str(tmp_path), "n": 3}
    source = _frames(stream, metadata) + _frame(END, pickle.dumps(request))
    got: list[tuple[RunLog, Any]] = []

    def finish(log: RunLog, req: Any) -> Any:
        got.append((log, req))
        return {"forces": len(log.messages["/force"]), "first": log.messages["/force"][0]}

    expected = {"forces": n, "first": by_topic["/force"][0]}
    assert pickle.loads(_serve(path, source, finish)) == (True, expected)
    ((log, req),) = got
    assert req == request
    for topic, messages in by_topic.items():
        assert log.messages[topic] == messages, topic
    assert log.messages["/problem"] == []  # not kept for the report
    assert set(log.messages) == set(TOPICS)
    assert log.metadata == metadata
    back = read_log(path)  # the file has what finish had, and the problems
    for topic in by_topic:
        assert back.messages[topic] == log.messages[topic], topic
    assert len(back.messages["/problem"]) == len(by_topic["/events"])
    assert back.metadata == metadata


def test_a_frame_cut_by_the_runs_death_is_left_out(tmp_path: Path) -> None:
    """The run's process killed in the middle of a flush (its write blocked on a full pipe)
    leaves a last frame cut short: the log keeps every whole message before it, readable,
    with an ``outcome`` of status ``crashed``."""
    path = tmp_path / "log.mcap"
    events = [_event(k) for k in range(10)]
    whole = _frames([("/events", 4_000_000 * k, orjson.dumps(e)) for k, e in enumerate(events)], {})
    cut = _frame(MESSAGE, orjson.dumps(_event(10)), "/events", 40_000_000)[:-5]
    assert _serve(path, whole + cut, lambda log, request: None) == b""  # no answer: no run
    back = read_log(path)
    assert back.messages["/events"] == events
    assert back.metadata["outcome"]["status"] == "crashed"


def _differences(a: Any, b: Any, where: str = "") -> Iterator[str]:
    """Where two JSON-like values differ, NaN equal to NaN."""
    if isinstance(a, dict) and isinstance(b, dict):
        for key in a.keys() | b.keys():
            if key not in a or key not in b:
                yield f"{where}.{key}: only in one"
            else:
                yield from _differences(a[key], b[key], f"{where}.{key}")
    elif isinstance(a, list | tuple) and isinstance(b, list | tuple):
        if len(a) != len(b):
            yield f"{where}: {len(a)} against {len(b)} items"
        for k, (x, y) in enumerate(zip(a, b, strict=False)):
            yield from _differences(x, y, f"{where}[{k}]")
    elif isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return
    elif type(a) is not type(b) or a != b:
        yield f"{where}: {a!r} against {b!r}"


@pytest.mark.parametrize("log_process", [True, False])
def test_a_runs_metrics_are_those_of_its_log_read_back(tmp_path: Path, log_process: bool) -> None:
    """A run's report is made from the messages it wrote (by its log's process, or by its
    writer, which kept them): the metrics ``run`` returns are those ``write_report``
    computes afresh from the log read back, and ``RunResult.log`` (read on first use) has
    the log's messages."""
    task = api.load(api.shipped_task("wipe_circle"), ["phases.wipe.path.circle.turns=0.05"])
    result = api.run(task, results=tmp_path / "results", log_process=log_process)
    assert result.outcome.status == "completed"
    assert (result.out_dir / "summary.json").is_file() and (result.out_dir / "report.md").is_file()

    again = tmp_path / "again"
    again.mkdir()
    shutil.copy(result.out_dir / "log.mcap", again / "log.mcap")
    read_back = read_log(again / "log.mcap")
    assert read_back.truncated is None and len(read_back.messages["/force"]) > 100
    metrics = write_report(again, read_back)
    assert metrics["outcome"]["status"] == "completed"
    assert list(_differences(result.metrics, metrics)) == []

    assert "log" not in vars(result)  # not read until asked for
    assert result.log.messages == read_back.messages
    assert result.log.metadata == read_back.metadata


def test_the_next_run_finds_its_log_process_started(tmp_path: Path) -> None:
    """A log closed with a request (a run that ended) leaves the next run's log process
    started: the next log is written by that process, and says nothing of the first."""
    first = LogProcess(tmp_path / "first.mcap", "forcectl.run.log_process")
    first.write("/events", 0.0, _event(0))
    first.close(None)  # no request: no run followed, nothing started
    assert process._spare is None
    second = LogProcess(tmp_path / "second.mcap", "forcectl.run.log_process")
    second.write("/events", 0.0, _event(1))
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    second.close(run_dir)  # a run's end: its report
    assert (run_dir / "summary.json").is_file()
    spare = process._spare
    assert spare is not None and spare.process.poll() is None
    third = LogProcess(tmp_path / "third.mcap", "forcectl.run.log_process")
    assert third._process is spare.process
    third.write("/events", 0.0, _event(2))
    third.close()
    assert read_log(tmp_path / "third.mcap").messages["/events"] == [_event(2)]
    assert read_log(tmp_path / "second.mcap").messages["/events"] == [_event(1)]


def test_a_log_process_started_early_is_the_runs(tmp_path: Path) -> None:
    """``forcectl run`` starts its log process before its own imports: the run's log is
    written by that one, and starting it twice starts one."""
    process.start_spare(PROGRAM)
    early = process._spare
    assert early is not None
    process.start_spare(PROGRAM)
    assert process._spare is early
    log = LogProcess(tmp_path / "early.mcap", PROGRAM)
    assert log._process is early.process and process._spare is None
    log.write("/events", 0.0, _event(3))
    log.close()
    assert read_log(tmp_path / "early.mcap").messages["/events"] == [_event(3)]


def test_a_log_process_that_no_run_takes_writes_nothing(tmp_path: Path) -> None:
    """A started log process whose parent goes away before any run: it exits, writing
    no file."""
    started = process._Started("forcectl.run.log_process")
    started.pipe.close()
    assert started.process.wait(timeout=30) == 0
    assert started.answer.read() == b""
    assert list(tmp_path.iterdir()) == []


def test_a_log_process_that_reads_late_gets_every_row_and_the_run_does_not_wait(
    tmp_path: Path,
) -> None:
    """Megabytes of rows for a log process that sleeps a second first: what the pipe
    (1 MiB) does not take is kept by the run, which goes on, and all of it arrives."""
    path = tmp_path / "late.mcap"
    log = LogProcess(path, "tests.recording.late_log_process")
    layout = RowLayout(0, "wipe", JOINTS, LEVELS)
    n = 6000
    for k in range(n):
        row = _filled(layout, 0, k)
        log.write_cycle(row)
    assert n * row.data.nbytes > 2 * PIPE_BYTES
    assert log._queued > PIPE_BYTES // 2  # kept, not waited for
    assert log.close() is None
    back = read_log(path)
    assert [m["t"] for m in back.messages["/solver"]] == [0.004 * k for k in range(n)]
