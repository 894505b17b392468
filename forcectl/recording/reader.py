"""Read a forcectl MCAP log back into columns (numpy arrays per field)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import orjson
from mcap.exceptions import EndOfFile, McapError
from mcap.reader import make_reader
from mcap.records import Channel, Message, Metadata
from mcap.stream_reader import StreamReader

from forcectl.errors import ForcectlError
from forcectl.recording.chunks import UNREADABLE, Damage, describe, payloads
from forcectl.recording.problems import decode_problem
from forcectl.recording.schemas import TOPICS
from forcectl.solvers import HierarchicalProblem

UNFINISHED = str(2**64 - 1)
"""The record length of a chunk still being written (a streaming MCAP writer fills it in
when the chunk is done)."""


class LogError(ForcectlError):
    """A log cannot be read or lacks what is needed."""


@dataclass
class RunLog:
    """All messages of a run, per topic, plus the file's metadata."""

    messages: dict[str, list[dict[str, Any]]]
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)
    truncated: str | None = None
    """Why and where the log ends early (a run killed or cut by a power loss), else None;
    such a log's ``outcome`` metadata, which a run writes as it ends, is then status
    ``truncated`` with this message."""
    damaged: str | None = None
    """The chunks of a finished log that could not be read and were left out (where, and
    why), else None; also a warning among the log's events, so the summary says it."""

    def column(self, topic: str, key: str) -> np.ndarray:
        """One field over time; None, or a field a message lacks (a log older than the
        field), becomes NaN."""
        values = [m.get(key) for m in self.messages.get(topic, [])]
        return np.array([math.nan if v is None else v for v in values], dtype=float)

    def matrix(self, topic: str, key: str, full_rows_only: bool = False) -> np.ndarray:
        """An array field over time (rows: messages, as wide as the widest); a missing or
        null value becomes a NaN row. A shorter row is padded with NaN, or, with
        ``full_rows_only`` (where a column means one joint), is all NaN."""
        rows = [m.get(key) for m in self.messages.get(topic, [])]
        widths = {len(r) for r in rows if r is not None}
        width = max(widths, default=0)
        if rows and len(widths) == 1:  # the usual case, rows as wide: one conversion
            missing = [math.nan] * width  # (a null value inside a row converts to NaN)
            whole = np.array([missing if r is None else r for r in rows], dtype=float)
            if whole.ndim == 2:
                return whole
        out = np.full((len(rows), width), np.nan)
        for i, r in enumerate(rows):
            if r is not None and (len(r) == width or not full_rows_only):
                out[i, : len(r)] = r
        return out

    def strings(self, topic: str, key: str) -> list[str]:
        return [str(m[key]) for m in self.messages.get(topic, [])]

    @property
    def events(self) -> list[dict[str, Any]]:
        return self.messages.get("/events", [])

    def problems(self) -> list[tuple[float, str, HierarchicalProblem]]:
        """The recorded ``/problem`` messages as ``(t, phase, problem)``."""
        out = []
        for m in self.messages.get("/problem", []):
            try:
                out.append((float(m["t"]), str(m["phase"]), decode_problem(m)))
            except (KeyError, TypeError, ValueError) as exc:
                raise LogError(
                    f"a /problem message at t = {m.get('t')} is malformed ({exc})"
                ) from None
        return out

    @property
    def task(self) -> dict[str, Any]:
        return json.loads(self.metadata.get("config", {}).get("resolved", "{}"))


def read_log(path: Path) -> RunLog:
    """Every JSON message and the metadata of a forcectl log. A log whose writer never
    finished (SIGKILL, power loss, a full disk) is read record by record up to where it
    is cut, and says so in ``RunLog.truncated``; a damaged chunk of a finished log (its CRC
    fails) is read around, and said in ``RunLog.damaged``. What cannot be read at all is
    a ``LogError`` in one line."""
    if not path.is_file():
        raise LogError(f"{path}: no such log")
    try:
        return _read_indexed(path)
    except (*UNREADABLE, json.JSONDecodeError) as exc:
        indexed_error = describe(exc)
    try:
        log = _read_stream(path)
    except OSError as exc:
        raise LogError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    if not any(log.messages.values()):
        raise LogError(f"{path}: not a readable MCAP log ({indexed_error})") from None
    return log


def messages_from_payloads(by_topic: dict[str, list[bytes]]) -> dict[str, list[dict[str, Any]]]:
    """The JSON payloads of each topic as its messages: one parse per topic, of its
    messages as one JSON array (a third of the time of one parse per message)."""
    messages = _empty()
    for topic, data in by_topic.items():
        if data:
            messages[topic] = orjson.loads(b"[" + b",".join(data) + b"]")
    return messages


def _empty() -> dict[str, list[dict[str, Any]]]:
    return {topic: [] for topic in TOPICS}


def _read_indexed(path: Path) -> RunLog:
    """A finished log, through its summary and index; a chunk that cannot be read is left
    out and said."""
    messages = _empty()
    metadata: dict[str, dict[str, str]] = {}
    with path.open("rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        if summary is None:
            raise McapError("the log has no summary")
        json_channels = {
            cid: channel.topic
            for cid, channel in summary.channels.items()
            if channel.message_encoding == "json"
        }
        by_channel, damage = payloads(f, summary, set(json_channels))
        if damage and len(damage) == len(summary.chunk_indexes):
            raise McapError(f"no chunk can be read ({damage[0].why})")
        by_topic: dict[str, list[bytes]] = {}
        for cid, data in by_channel.items():
            by_topic.setdefault(json_channels[cid], []).extend(data)
        messages.update(messages_from_payloads(by_topic))
        f.seek(0)
        reader = make_reader(f)
        for record in reader.iter_metadata():
            metadata[record.name] = dict(record.metadata)
    notes = [n for n in (_damage_note(damage, len(summary.chunk_indexes)),) if n]
    notes += _drop_unreadable_metadata(metadata)
    damaged = "; ".join(notes) or None
    if damaged is not None:  # said among the run's warnings, where a summary reads them
        t = damage[0].start if damage else 0.0
        messages["/events"].append({"t": t, "phase": "", "kind": "warning", "message": damaged})
    return RunLog(messages, metadata, damaged=damaged)


def _drop_unreadable_metadata(metadata: dict[str, dict[str, str]]) -> list[str]:
    """Metadata records (which carry no CRC) whose JSON values no longer parse: left out,
    each said, so that a reader finds them missing rather than fails on them."""
    notes = []
    for name in list(metadata):
        for key, value in metadata[name].items():
            if value[:1] in ("{", "["):
                try:
                    json.loads(value)
                except ValueError:
                    del metadata[name]
                    notes.append(f"the log's metadata {name!r} is damaged ({key}) and left out")
                    break
    return notes


def _damage_note(damage: list[Damage], chunks: int) -> str | None:
    if not damage:
        return None
    spans = ", ".join(f"t = {d.start:.3f}–{d.end:.3f} s" for d in damage[:3])
    more = f" and {len(damage) - 3} more" if len(damage) > 3 else ""
    return (
        f"the log is damaged: {len(damage)} of its {chunks} chunks could not be read "
        f"({damage[0].why}, at byte {damage[0].offset}); their messages ({spans}{more}) "
        "are left out"
    )


def _read_stream(path: Path) -> RunLog:
    """A log without its summary, record by record up to where it is cut: whole chunks only
    (a chunk is written whole, so a cut one is left out)."""
    messages = _empty()
    metadata: dict[str, dict[str, str]] = {}
    topics: dict[int, tuple[str, str]] = {}
    last_t: float | None = None
    cause = "the run was cut before it finished (killed, the machine stopped, or its disk full)"
    with path.open("rb") as f:
        size = path.stat().st_size
        try:
            for record in StreamReader(f, skip_magic=False, validate_crcs=True).records:
                if isinstance(record, Channel):
                    topics[record.id] = (record.topic, record.message_encoding)
                elif isinstance(record, Message):
                    topic, encoding = topics.get(record.channel_id, ("", ""))
                    if encoding == "json":
                        messages.setdefault(topic, []).append(orjson.loads(record.data))
                        last_t = record.log_time * 1e-9
                elif isinstance(record, Metadata):
                    metadata[record.name] = dict(record.metadata)
        except EndOfFile:
            pass
        except UNREADABLE as exc:  # a record cut short or damaged: what came before stands
            at = f.tell()
            if UNFINISHED in str(exc):  # the length a streaming writer leaves until it ends
                cause += "; its last chunk was being written"
            elif at < size:  # not at the end: damage, not a cut
                cause = f"a record at byte {at} of {size} cannot be read ({describe(exc)})"
    where = "before its first message" if last_t is None else f"at t = {last_t:.3f} s"
    why = f"the log ends {where} (its last complete chunk): {cause}, so it has no outcome"
    # the outcome is written when the run ends: a cut log says instead where it ends
    metadata.setdefault("outcome", {"status": "truncated", "exit_code": "", "message": why})
    damaged = "; ".join(_drop_unreadable_metadata(metadata)) or None
    return RunLog(messages, metadata, truncated=why, damaged=damaged)
