"""The log written by a process of its own beside the run (``forcectl run``'s default).

A control cycle's messages reach the log's process as one row of doubles
(``forcectl.recording.cycle_row``, about a third of the size of its JSON messages);
the others (events, a stop's braking, recorded problems, metadata) as encoded JSON. Both
are framed into a buffer that goes down the pipe every 64 KiB, as much as the pipe takes:
the run never waits for a log process that is behind (``BACKLOG_BYTES``). The log's
process fills each row's motor torques (``forcectl.run.motor_torques``), makes the cycle's
messages from the row, writes the MCAP file with ``LogWriter`` (Foxglove's SDK, its chunks
compressed with zstd) and keeps the messages, so that what comes after the run (the
report) needs no reading back. Its cores are virtual: when the host is busy, the second
process' work stalls the first (the cycle's p99 grows several-fold), so the API's
``run_task`` (sweeps, which use every core already) keeps one process. The README's
Performance section and ``benchmarks/NOTES.md`` have the figures.

The log is as before, record for record: the same channels, schemas, metadata and bytes.
If the run's process dies (SIGKILL, a crash of Python itself), the log's process sees the
pipe close without the run's last word, writes an ``outcome`` of status ``crashed`` that
says so, and finalises the file: such a log has its summary and index. The log's process
runs in a session of its own, so that Ctrl-C at the terminal reaches the run alone, which
then ends its log as it ends any run.

A process that has ended a run starts the next run's log process at once, so that runs
one after the other in one process (``run_task(..., log_process=True)`` in a loop) find
it started and its imports done (matplotlib's second among them); one that gets no run
exits when its parent does.

Frames (little-endian): kind (1 byte), channel (2), log time [ns] (8), payload length (4),
payload. Kinds: the log's path (UTF-8; the first frame); a message on
``CHANNELS[channel]``; metadata (``[name, {key: value}]`` in JSON); a row layout (JSON,
its key in the channel field, before its first row); a cycle's row (float64, its layout's
key in the channel field, its time in the row); the recipe of the rows' motor torques
(``serve``'s ``torques``: the log's process fills each later row's τ); the end (a pickled
request for ``finish``, whose pickled answer comes back on the log process' standard
output).
"""

from __future__ import annotations

import collections
import contextlib
import fcntl
import os
import pickle
import select
import struct
import subprocess
import sys
import tempfile
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np
import orjson

from forcectl.errors import ForcectlError
from forcectl.recording.cycle_row import CycleRow, RowLayout
from forcectl.recording.kept import KeptMessages
from forcectl.recording.reader import RunLog
from forcectl.recording.schemas import TOPICS
from forcectl.recording.writer import ROS_JOINT_STATES, LogWriter, encode

CHANNELS: tuple[str, ...] = (*TOPICS, ROS_JOINT_STATES)
"""Every channel of a log, in the order of its frames' channel numbers."""

HEADER = struct.Struct("<BHQI")
MESSAGE, METADATA, END, OPEN, LAYOUT, ROW, TORQUES = 0, 1, 2, 3, 4, 5, 6
FLUSH_BYTES = 64 * 1024
PIPE_BYTES = 1024 * 1024
"""The pipe's capacity (the system's limit for an unprivileged process)."""
BACKLOG_BYTES = 64 * 1024 * 1024
"""What the run keeps for a log process that is behind before it waits for it: at a run's
start the log's process is still importing (the robot model for the torques, matplotlib)
while the run's rows fill the pipe in a tenth of a second; it catches up later."""
BATCH = 256
"""A channel's encoded messages (events, a stop's braking) parsed at a time while the run
goes (what is left at its end); a cycle's messages are kept as they are made."""

Finish = Callable[[RunLog, Any], Any]
"""What the log's process does once the log is closed: the run's log (its JSON messages
and metadata) and the run's request, to an answer (both pickled across the pipe)."""
Torques = Callable[[bytes], Callable[[CycleRow], None]]
"""From a torques frame's recipe, what fills each later row's motor torques before its
messages are made (the program's: ``forcectl.run.log_process``)."""


class LogProcessError(ForcectlError):
    """The log's process stopped, or its last step failed."""


class _Started:
    """A log process, started: ``python -m <program>`` (a program that calls ``serve``),
    its pipes, and a file for what it says on stderr."""

    def __init__(self, program: str) -> None:
        self.program = program
        self.errors = tempfile.TemporaryFile()  # noqa: SIM115 (read when it fails)
        self.process = subprocess.Popen(
            [sys.executable, "-m", program],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=self.errors,
            start_new_session=True,
        )
        assert self.process.stdin is not None and self.process.stdout is not None
        self.pipe, self.answer = self.process.stdin, self.process.stdout
        # over the system's limit for an unprivileged process, the pipe keeps its default
        with contextlib.suppress(OSError):
            fcntl.fcntl(self.pipe.fileno(), fcntl.F_SETPIPE_SZ, PIPE_BYTES)
        os.set_blocking(self.pipe.fileno(), False)  # written by LogProcess._flush alone


_spare: _Started | None = None
"""The next run's log process, started when the last run of this process ended."""


def start_spare(program: str) -> None:
    """Start the next run's log process now, so that its imports overlap the caller's
    (``forcectl run`` calls it first thing); a run that never comes leaves it to exit with
    this process."""
    global _spare
    if _spare is None or _spare.program != program or _spare.process.poll() is not None:
        _spare = _Started(program)


def _take(program: str) -> _Started:
    global _spare
    spare, _spare = _spare, None
    if spare is not None and spare.program == program and spare.process.poll() is None:
        return spare
    return _Started(program)


class LogProcess:
    """``LogWriter``'s interface (``write``, ``write_raw``, ``metadata``, ``close``) for a
    log written by ``python -m <program>``, a program that calls ``serve``."""

    def __init__(self, path: Path, program: str) -> None:
        self.path = path
        started = _take(program)
        self._program = program
        self._process, self._errors = started.process, started.errors
        self._pipe, self._answer = started.pipe, started.answer
        self._channel = {topic: k for k, topic in enumerate(CHANNELS)}
        self._pending = bytearray()
        """The frames since the last flush."""
        self._queue: collections.deque[memoryview] = collections.deque()
        """Flushed batches the pipe has not taken yet (what is left of the first)."""
        self._queued = 0
        self._layouts: set[int] = set()
        self._closed = False
        self._frame(OPEN, str(path).encode())

    def write(self, topic: str, t: float, message: dict[str, Any]) -> None:
        self.write_raw(topic, t, encode(message))

    def write_raw(self, topic: str, t: float, data: bytes) -> None:
        pending = self._pending
        pending += HEADER.pack(MESSAGE, self._channel[topic], round(t * 1e9), len(data))
        pending += data
        if len(pending) >= FLUSH_BYTES:
            self._flush()

    def write_cycle(self, row: CycleRow) -> None:
        """The row's bytes; its layout once, before its first row."""
        layout = row.layout
        if layout.key not in self._layouts:
            self._layouts.add(layout.key)
            encoded = orjson.dumps(layout.encode())
            self._pending += HEADER.pack(LAYOUT, layout.key, 0, len(encoded))
            self._pending += encoded
        pending = self._pending
        data = row.data
        pending += HEADER.pack(ROW, layout.key, 0, data.nbytes)  # its time: in the row
        pending += data.data
        if len(pending) >= FLUSH_BYTES:
            self._flush()

    def fills_torques(self, recipe: Callable[[], bytes]) -> bool:
        """Hands the recipe to the log's process, which fills every later row's τ."""
        self._frame(TORQUES, recipe())
        return True

    def metadata(self, name: str, data: dict[str, str]) -> None:
        self._frame(METADATA, orjson.dumps([name, data]))

    def close(self, request: Any = None) -> Any:
        """Close the log (idempotent) and end its process; with a ``request``, the log's
        process answers it (``finish``) once the file is closed, and this returns the
        answer."""
        if self._closed:
            return None
        self._closed = True
        try:
            self._frame(END, pickle.dumps(request))
            self._flush(wait=True)
            self._pipe.close()
        except LogProcessError:
            self._process.wait()
            raise
        answer = self._answer.read()
        self._answer.close()
        if self._process.wait() != 0 or not answer:
            raise LogProcessError(f"the log's process failed: {self._stderr()}")
        self._errors.close()
        if request is not None:  # a run that ended: the next one may follow
            global _spare
            _spare = _Started(self._program)
        ok, value = pickle.loads(answer)
        if not ok:
            raise LogProcessError(f"the log's process failed after the run:\n{value}")
        return value

    def _frame(self, kind: int, data: bytes) -> None:
        self._pending += HEADER.pack(kind, 0, 0, len(data))
        self._pending += data
        self._flush()

    def _flush(self, wait: bool = False) -> None:
        """The pending frames after the batches not yet taken, and into the pipe what it
        takes now (it never blocks: ``_Started``); all of it with ``wait`` or beyond
        ``BACKLOG_BYTES``. A batch the pipe took in part stays as the view of its rest, so
        a backlog is never moved."""
        if self._pending:
            self._queue.append(memoryview(self._pending))
            self._queued += len(self._pending)
            self._pending = bytearray()
        wait = wait or self._queued > BACKLOG_BYTES
        queue, fd = self._queue, self._pipe.fileno()
        try:
            while queue:
                try:
                    done = os.write(fd, queue[0])
                except BlockingIOError:
                    if not wait:
                        return
                    select.select([], [fd], [])
                    continue
                self._queued -= done
                if done == len(queue[0]):
                    queue.popleft()
                else:
                    queue[0] = queue[0][done:]
        except (BrokenPipeError, ValueError, OSError):
            raise LogProcessError(f"the log's process stopped: {self._stderr()}") from None

    def _stderr(self) -> str:
        """The last line the log's process wrote on stderr (a traceback's: the error)."""
        self._errors.seek(0)
        lines = self._errors.read().decode(errors="replace").strip().splitlines()
        return lines[-1] if lines else f"exit code {self._process.poll()}, nothing said"


def serve(
    source: BinaryIO, answer: BinaryIO, finish: Finish, torques: Torques | None = None
) -> RunLog | None:
    """The log's process: write every frame of ``source`` into the log that its first
    frame names, then answer the run's request with ``finish`` on ``answer``. After a
    torques frame, each row's τ is filled by what ``torques`` makes of its recipe. Without the
    run's end frame (the run's process died), the log gets an ``outcome`` of status
    ``crashed`` and is closed; nothing is answered. Without any frame (a spare that no run
    took), nothing is written.

    Returns the log it answered from: a program that exits next can leave it unfreed
    (freeing a run's messages is time the run would wait for)."""
    head = source.read(HEADER.size)
    if len(head) < HEADER.size:
        return None
    kind, _, _, size = HEADER.unpack(head)
    if kind != OPEN:
        raise ValueError(f"a log process' first frame names the log (kind {OPEN}), not {kind}")
    # the messages kept are parsed while the run goes, on this process' core
    writer = LogWriter(Path(source.read(size).decode()), KeptMessages(BATCH))
    layouts: dict[int, RowLayout] = {}
    fill: Callable[[CycleRow], None] | None = None
    request: Any = None
    ended = False
    read = source.read
    try:
        while True:
            head = read(HEADER.size)
            if len(head) < HEADER.size:
                break
            kind, channel, log_time, size = HEADER.unpack(head)
            data = read(size)
            if len(data) < size:  # cut by the run's death: left out
                break
            if kind == ROW:
                # the frame's own values: the kept messages take its views
                values = np.frombuffer(data)
                if fill is None:
                    row = CycleRow(layouts[channel], values)
                else:  # a copy: the frame's bytes are read-only
                    row = CycleRow(layouts[channel], values.copy())
                    fill(row)
                writer.write_cycle(row, copy=False)
            elif kind == MESSAGE:
                writer.write_at(CHANNELS[channel], log_time, data)
            elif kind == LAYOUT:
                layouts[channel] = RowLayout.decode(orjson.loads(data))
            elif kind == METADATA:
                writer.metadata(*orjson.loads(data))
            elif kind == TORQUES:
                if torques is None:
                    raise ValueError("a torques frame, but this log process cannot fill them")
                fill = torques(data)
            else:
                request, ended = pickle.loads(data), True
                break
    finally:
        if not ended and "outcome" not in writer.metadata_written:
            writer.metadata(
                "outcome",
                {
                    "status": "crashed",
                    "exit_code": "",
                    "message": "the run's process ended without closing its log (killed?)",
                },
            )
        writer.close()
    if not ended:
        return None
    log = writer.run_log()
    try:
        reply: tuple[bool, Any] = (True, finish(log, request))
    except Exception:  # the run's process raises it, with this traceback
        reply = (False, traceback.format_exc())
    answer.write(pickle.dumps(reply))
    answer.flush()
    return log
