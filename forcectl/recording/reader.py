"""Read a forcectl MCAP log back into columns (numpy arrays per field)."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from mcap.exceptions import McapError
from mcap.reader import make_reader

from forcectl.errors import ForcectlError
from forcectl.recording.problems import decode_problem
from forcectl.recording.schemas import TOPICS
from forcectl.solvers import HierarchicalProblem


class LogError(ForcectlError):
    """A log cannot be read or lacks what is needed."""


@dataclass
class RunLog:
    """All messages of a run, per topic, plus the file's metadata."""

    messages: dict[str, list[dict[str, Any]]]
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)

    def column(self, topic: str, key: str) -> np.ndarray:
        """One field over time; None becomes NaN."""
        values = [m[key] for m in self.messages.get(topic, [])]
        return np.array([np.nan if v is None else v for v in values], dtype=float)

    def matrix(self, topic: str, key: str, full_rows_only: bool = False) -> np.ndarray:
        """An array field over time (rows: messages, as wide as the widest); a missing or
        null value becomes a NaN row. A shorter row is padded with NaN, or, with
        ``full_rows_only`` (where a column means one joint), is all NaN."""
        rows = [m.get(key) for m in self.messages.get(topic, [])]
        width = max((len(r) for r in rows if r is not None), default=0)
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
    if not path.is_file():
        raise LogError(f"{path}: no such log")
    messages: dict[str, list[dict[str, Any]]] = {topic: [] for topic in TOPICS}
    metadata: dict[str, dict[str, str]] = {}
    try:
        with path.open("rb") as f:
            reader = make_reader(f)
            for _schema, channel, message in reader.iter_messages(log_time_order=False):
                if channel.message_encoding != "json":
                    continue
                messages.setdefault(channel.topic, []).append(json.loads(message.data))
            f.seek(0)
            reader = make_reader(f)
            for record in reader.iter_metadata():
                metadata[record.name] = dict(record.metadata)
    except (McapError, ValueError, OSError, json.JSONDecodeError) as exc:
        raise LogError(f"{path}: not a readable MCAP log ({exc})") from None
    return RunLog(messages, metadata)
