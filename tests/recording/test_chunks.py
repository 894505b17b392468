"""The log read chunk by chunk (``recording.chunks``) against the ``mcap`` package's own
message iterator: the same messages, in the same order, on every channel."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import orjson
import pytest
from mcap.reader import make_reader

from forcectl.recording.chunks import payloads
from forcectl.recording.reader import read_log
from forcectl.recording.writer import CHUNK_SIZE, LogWriter


def _write(path: Path, cycles: int) -> None:
    """Interleaved channels over many chunks, a payload of varying length each."""
    log = LogWriter(path)
    rng = np.random.default_rng(3)
    for k in range(cycles):
        t = 0.004 * k
        log.write("/path", t, {"t": t, "phase": "p", "s": float(k), "sd": 0.5})
        n = int(rng.integers(1, 40))
        log.write("/tool", t, {"t": t, "phase": "p", "position": rng.normal(size=n)})
        if k % 97 == 0:
            log.write("/events", t, {"t": t, "phase": "p", "kind": "warning", "message": "m" * n})
        log.write_raw("/joint_states", t, bytes(rng.integers(0, 255, n, dtype=np.uint8)))
    log.close()


def _reference(path: Path) -> dict[int, list[bytes]]:
    out: dict[int, list[bytes]] = {}
    with path.open("rb") as f:
        for _, channel, message in make_reader(f).iter_messages(log_time_order=False):
            out.setdefault(channel.id, []).append(message.data)
    return out


@pytest.mark.parametrize("cycles", [1, 3000])
def test_payloads_are_those_of_the_mcap_reader(tmp_path: Path, cycles: int) -> None:
    path = tmp_path / "log.mcap"
    _write(path, cycles)
    expected = _reference(path)
    with path.open("rb") as f:
        summary = make_reader(f).get_summary()
        assert summary is not None
        if cycles > 1:
            assert len(summary.chunk_indexes) > 2, f"chunks of {CHUNK_SIZE} B: test needs several"
        got, damaged = payloads(f, summary, set(summary.channels))
    assert {cid: data for cid, data in got.items() if data} == expected
    assert damaged == []


def test_read_log_gives_the_messages_as_written(tmp_path: Path) -> None:
    path = tmp_path / "log.mcap"
    _write(path, 2000)
    log = read_log(path)
    expected: dict[str, list[object]] = {}
    with path.open("rb") as f:
        for _, channel, message in make_reader(f).iter_messages(log_time_order=False):
            if channel.message_encoding == "json":
                expected.setdefault(channel.topic, []).append(orjson.loads(message.data))
    for topic, messages in expected.items():
        assert log.messages[topic] == messages, topic
    assert len(log.messages["/path"]) == 2000


def test_a_corrupted_chunk_is_read_around_and_named(tmp_path: Path) -> None:
    """A flipped byte inside a compressed chunk fails its CRC (or its decompression): that
    chunk is left out whole, never read as garbage; every other chunk is read, and the log
    says which chunk (its byte, its time span) and why, among its warnings too."""
    path = tmp_path / "log.mcap"
    _write(path, 3000)
    intact = read_log(path)
    with path.open("rb") as f:
        summary = make_reader(f).get_summary()
        assert summary is not None
        second = sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset)[1]
    data = bytearray(path.read_bytes())
    data[second.chunk_start_offset + 200] ^= 0xFF
    path.write_bytes(bytes(data))
    log = read_log(path)
    assert log.damaged is not None and f"at byte {second.chunk_start_offset}" in log.damaged
    t0, t1 = second.message_start_time * 1e-9, second.message_end_time * 1e-9
    before, after = (
        [m["t"] for m in intact.messages["/path"]],
        [m["t"] for m in log.messages["/path"]],
    )
    lost = sorted(set(before) - set(after))
    assert lost and t0 <= lost[0] and lost[-1] <= t1  # only the chunk's span is lost
    assert [t for t in before if t not in set(lost)] == after  # the rest in order, whole
    assert len(lost) >= len(before) // len(summary.chunk_indexes) // 2
    assert log.events[-1]["message"] == log.damaged


def test_an_unchunked_log_is_read_too(tmp_path: Path) -> None:
    """Messages outside chunks (a writer that does not chunk): read through the package."""
    from mcap.writer import Writer

    path = tmp_path / "log.mcap"
    with path.open("wb") as f:
        writer = Writer(f, use_chunking=False)
        writer.start(profile="forcectl")
        schema = writer.register_schema("forcectl.PathState", "jsonschema", b"{}")
        channel = writer.register_channel("/path", "json", schema)
        for k in range(5):
            data = orjson.dumps({"t": 0.004 * k, "phase": "p", "s": float(k)})
            writer.add_message(channel, 4_000_000 * k, data, 4_000_000 * k)
        writer.finish()
    assert [m["s"] for m in read_log(path).messages["/path"]] == [0.0, 1.0, 2.0, 3.0, 4.0]
