"""The messages a log's writer keeps, as it writes them, for the report that follows the
run: nothing is read back from the file. A cycle's messages are kept as they were made
(``LogWriter.write_cycle``); the others' JSON payloads are parsed a batch at a time (or all
at the end), into what ``forcectl.recording.reader`` makes of a file's."""

from __future__ import annotations

from typing import Any

from forcectl.recording.reader import messages_from_payloads
from forcectl.recording.schemas import TOPICS

KEPT = frozenset(TOPICS) - {"/problem"}
"""The channels whose payloads are kept (the report reads no problems; a run that records
them would keep tens of MB more)."""


class KeptMessages:
    """The kept channels' messages. With ``batch``, parsed that many at a time while the
    run goes (a log process, which mostly waits for the run): at the end only the last
    batch is left to parse. Without, all at the end (in the run's own process, the parsing
    costs the same either way, and the run's cycles stay as they were)."""

    def __init__(self, batch: int | None = None) -> None:
        self.batch = batch
        self._parsed: dict[str, list[dict[str, Any]]] = {topic: [] for topic in KEPT}
        self._pending: dict[str, list[bytes]] = {topic: [] for topic in KEPT}

    def add(self, topic: str, data: bytes) -> None:
        """An encoded message, parsed later."""
        pending = self._pending.get(topic)
        if pending is not None:
            pending.append(data)
            if self.batch is not None and len(pending) >= self.batch:
                self._parse(topic)

    def add_message(self, topic: str, message: dict[str, Any]) -> None:
        """A message as it was made (its values: what ``encode`` takes, never written
        again), after the topic's earlier ones."""
        parsed = self._parsed.get(topic)
        if parsed is not None:
            if self._pending[topic]:
                self._parse(topic)
            parsed.append(message)

    def messages(self) -> dict[str, list[dict[str, Any]]]:
        for topic in KEPT:
            self._parse(topic)
        return {**messages_from_payloads({}), **self._parsed}

    def _parse(self, topic: str) -> None:
        pending = self._pending[topic]
        self._parsed[topic] += messages_from_payloads({topic: pending})[topic]
        pending.clear()
