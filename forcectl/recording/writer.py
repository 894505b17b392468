"""MCAP log writer: JSON-encoded channels with JSON Schemas, written incrementally, and a
standard ROS 2 ``/joint_states`` channel (CDR).

The file is written by Foxglove's own SDK (``foxglove-sdk``: the Rust ``mcap`` crate behind
a Python binding, no further dependencies), a fraction of the pure-Python ``mcap``
writer's cost a message, which the recording of every 4 ms cycle (six messages) felt
(``benchmarks/NOTES.md``). Reading uses the ``mcap`` package for the summary, the index
and the chunks, and splits the chunks' message records itself
(``forcectl.recording.chunks``); both follow the same specification, and the tests read
logs back with the package's own iterator too.

Messages are encoded with orjson, an order of magnitude faster than the standard library's
``json`` on a cycle's five JSON messages (``benchmarks/NOTES.md``). JSON has no NaN or
infinity: orjson writes them as null, which the reader reads back as NaN (the standard
library, with ``allow_nan=False``, raised instead and crashed the run)."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any, Protocol

import foxglove
import numpy as np
import orjson
from foxglove.mcap import MCAPWriteOptions

from forcectl.recording.cycle_row import CycleRow
from forcectl.recording.kept import KeptMessages
from forcectl.recording.reader import RunLog
from forcectl.recording.ros2 import JOINT_STATE, JOINT_STATE_MSGDEF
from forcectl.recording.schemas import TOPICS
from forcectl.recording.sink import ROS_JOINT_STATES, MessageSink

PROFILE = "forcectl"

CHUNK_SIZE = 256 * 1024
"""Uncompressed bytes of a chunk (zstd-compressed, indexed): about 3 s of a run's messages."""


def _plain(value: Any) -> Any:
    """What orjson's numpy path does not take (a non-contiguous or integer array, a numpy
    scalar) as plain Python values."""
    if isinstance(value, np.ndarray):
        return value.astype(float).tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"cannot write a {type(value).__name__} to the log")


class MessageLog(MessageSink, Protocol):
    """Where a run's messages go: a ``LogWriter``, or a ``LogProcess`` that hands them to
    one in a process of its own (``forcectl.recording.process``)."""

    def write_cycle(self, row: CycleRow) -> None:
        """A control cycle's messages, from its row (``forcectl.recording.cycle_row``)."""
        ...

    def fills_torques(self, recipe: Callable[[], bytes]) -> bool:
        """Offered the means of the rows' motor torques (``MotorTorques.recipe``, called
        only by a log that takes it): True if the log fills each row's τ itself (a log
        process, on its own core), False if the run must."""
        ...

    def metadata(self, name: str, data: dict[str, str]) -> None: ...


def encode(message: dict[str, Any]) -> bytes:
    """A JSON message; its values: JSON types, or float64 numpy arrays and scalars as they
    are (orjson writes them without a ``tolist()``)."""
    return orjson.dumps(message, default=_plain, option=orjson.OPT_SERIALIZE_NUMPY)


class LogWriter:
    """Writes messages as they come; ``close()`` (idempotent) finalises the file's index.
    With ``kept``, it also keeps them there for ``run_log`` (the run's report), so that
    nothing need be read back from the file (parsing what was kept costs about half as much:
    ``benchmarks/NOTES.md``).

    Each writer has its own SDK context, so that several logs can be open in one process
    (a series runs many) without sharing channels."""

    def __init__(self, path: Path, kept: KeptMessages | None = None) -> None:
        self.path = path
        self._kept = kept
        self.metadata_written: dict[str, dict[str, str]] = {}
        self._context = foxglove.Context()
        self._writer = foxglove.open_mcap(
            path,
            allow_overwrite=True,
            context=self._context,
            writer_options=MCAPWriteOptions(
                profile=PROFILE, chunk_size=CHUNK_SIZE, compression_threads=0
            ),
        )
        self._channels: dict[str, foxglove.Channel] = {}
        for topic, schema in TOPICS.items():
            self._channels[topic] = foxglove.Channel(
                topic,
                schema=foxglove.Schema(
                    name=str(schema["title"]),
                    encoding="jsonschema",
                    data=json.dumps(schema).encode(),
                ),
                message_encoding="json",
                context=self._context,
            )
        self._channels[ROS_JOINT_STATES] = foxglove.Channel(
            ROS_JOINT_STATES,
            schema=foxglove.Schema(
                name=JOINT_STATE, encoding="ros2msg", data=JOINT_STATE_MSGDEF.encode()
            ),
            message_encoding="cdr",
            context=self._context,
        )
        self._log: dict[str, Callable[[bytes, int], None]] = {
            topic: channel.base.log for topic, channel in self._channels.items()
        }
        """Each channel's native ``log`` (encoded bytes, log time [ns]): what
        ``Channel.log`` calls after checking the message's type, which was most of the time
        a message took (a log process writes six a cycle; ``benchmarks/NOTES.md``)."""
        self._keeping = None if kept is None else _Keeping(self, kept)
        self._closed = False

    def write(self, topic: str, t: float, message: dict[str, Any]) -> None:
        """``message``: as ``encode`` takes it."""
        self.write_at(topic, round(t * 1e9), encode(message))

    def write_raw(self, topic: str, t: float, data: bytes) -> None:
        """An already encoded message (the CDR ``/joint_states``)."""
        self.write_at(topic, round(t * 1e9), data)

    def write_cycle(self, row: CycleRow, copy: bool = True) -> None:
        """The cycle's messages; kept as they are made (nothing to parse back), of a copy
        of the row unless ``copy`` is False (a row of the writer's own: the kept messages
        hold views of its vectors, and the run writes its next cycle into the same row)."""
        if self._keeping is None:
            row.write_messages(self)
            return
        if copy:
            row = row.copy()
        row.write_messages(self._keeping)

    def fills_torques(self, recipe: Callable[[], bytes]) -> bool:
        return False  # the run fills them: it has the cycle's kinematics at hand

    def write_at(self, topic: str, log_time: int, data: bytes) -> None:
        """An encoded message at ``log_time`` [ns]."""
        self._log[topic](data, log_time)
        if self._kept is not None:
            self._kept.add(topic, data)

    def metadata(self, name: str, data: dict[str, str]) -> None:
        self._writer.write_metadata(name, data)
        self.metadata_written[name] = data

    def run_log(self) -> RunLog:
        """What was written, as ``read_log`` reads it back (a writer made with ``kept``)."""
        if self._kept is None:
            raise ValueError(f"the writer of {self.path} kept nothing (no kept messages)")
        return RunLog(self._kept.messages(), dict(self.metadata_written))

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self._writer.close()


class _Keeping:
    """A cycle's messages into ``writer``, each kept as the dictionary it was made (its
    vectors views of a row that nothing writes again): a run's messages are not parsed
    back from their JSON, work on a log process' core that the run needs."""

    def __init__(self, writer: LogWriter, kept: KeptMessages) -> None:
        self._log, self._kept = writer._log, kept
        self.write_raw = writer.write_raw

    def write(self, topic: str, t: float, message: dict[str, Any]) -> None:
        self._log[topic](encode(message), round(t * 1e9))
        self._kept.add_message(topic, message)
