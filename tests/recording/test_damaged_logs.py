"""Cut and damaged copies of a real log: read as far as they can be, never a traceback.

A seeded corpus: cuts anywhere (inside chunks, inside the summary section) and single-bit
flips anywhere. ``read_log`` returns what it can read or raises ``LogError``; a cut after
the first complete chunk reads every complete message before it, the run's beginning
message for message, and says where the log ends; a flipped chunk is read around (its CRC
names it) and nothing read is garbage. ``forcectl report`` and ``identify-friction`` on a
sample of them end with an exit code and one line, never a traceback.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest
from mcap.reader import make_reader

from forcectl.api import load, run
from forcectl.recording.reader import LogError, RunLog, read_log
from tests.clirun import forcectl
from tests.locations import TASKS

CUTS = FLIPS = 100


@pytest.fixture(scope="module")
def original(tmp_path_factory: pytest.TempPathFactory) -> tuple[bytes, RunLog, int, int]:
    """The log of a short sensorless wipe (joint torques too), the end of its first chunk
    and the start of its summary section [bytes]."""
    task = load(TASKS / "wipe_circle_sensorless.yaml", ["phases.wipe.path.circle.turns=0.02"])
    path = run(task, results=tmp_path_factory.mktemp("run")).out_dir / "log.mcap"
    with path.open("rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None and len(summary.chunk_indexes) > 3
        first = min(summary.chunk_indexes, key=lambda c: c.chunk_start_offset)
        ends = [c.chunk_start_offset + c.chunk_length for c in summary.chunk_indexes]
    data = path.read_bytes()
    return data, read_log(path), first.chunk_start_offset + first.chunk_length, max(ends)


def _is_prefix(part: list[dict], whole: list[dict]) -> bool:
    return part == whole[: len(part)]


def _is_subsequence(part: list[dict], whole: list[dict]) -> bool:
    it = iter(whole)
    return all(any(m == w for w in it) for m in part)


def _read(path: Path) -> RunLog | None:
    try:
        return read_log(path)
    except LogError as exc:
        assert "\n" not in str(exc)
        return None


def test_every_cut_reads_its_complete_messages(original, tmp_path: Path) -> None:
    data, whole, first_chunk_end, summary_start = original
    rng = random.Random(24)
    cuts = [rng.randrange(1, len(data)) for _ in range(CUTS)]
    cuts += [first_chunk_end - 1, first_chunk_end + 1, summary_start + 5, len(data) - 3]
    path = tmp_path / "log.mcap"
    for cut in cuts:
        path.write_bytes(data[:cut])
        log = _read(path)
        if cut < first_chunk_end:
            continue  # nothing complete yet: a one-line refusal, or the records before
        assert log is not None, cut
        assert log.truncated is not None and "the log ends" in log.truncated, cut
        for topic, messages in log.messages.items():
            assert _is_prefix(messages, whole.messages[topic]), (cut, topic)
        if cut >= summary_start:  # every chunk whole: every message
            assert log.messages["/force"] == whole.messages["/force"], cut


def test_a_flipped_bit_is_read_around_or_refused(original, tmp_path: Path) -> None:
    data, whole, _, _ = original
    rng = random.Random(26)
    path = tmp_path / "log.mcap"
    read_around = 0
    for _ in range(FLIPS):
        damaged = bytearray(data)
        at = rng.randrange(len(data))
        damaged[at] ^= 1 << rng.randrange(8)
        path.write_bytes(bytes(damaged))
        log = _read(path)
        if log is None:
            continue
        for topic, messages in log.messages.items():
            if topic != "/events":  # the reader's own warning is added there
                assert _is_subsequence(messages, whole.messages[topic]), (at, topic)
        assert isinstance(log.task, dict)  # the metadata that is kept parses
        read_around += log.damaged is not None
    assert read_around > 0  # the corpus reaches chunks: some were read around


@pytest.mark.parametrize("kind", ["cut", "flip"])
def test_the_commands_end_in_one_line(original, tmp_path: Path, kind: str) -> None:
    data, _, first_chunk_end, _ = original
    rng = random.Random(kind)
    for k in range(2):
        damaged = bytearray(data[: rng.randrange(1, len(data))] if kind == "cut" else data)
        if kind == "flip":
            damaged[rng.randrange(first_chunk_end, len(data))] ^= 0x10
        folder = tmp_path / f"{kind}{k}"
        folder.mkdir()
        (folder / "log.mcap").write_bytes(bytes(damaged))
        for args in (("report", str(folder)), ("identify-friction", str(folder / "log.mcap"),
                                                 "--results", str(tmp_path / "id"))):  # fmt: skip
            proc = forcectl(*args, timeout=120)
            assert "Traceback" not in proc.stderr + proc.stdout, (args, proc.stderr[-2000:])
            assert proc.returncode in (0, 2, 3), (args, proc.returncode, proc.stderr[-500:])
            if kind == "cut" and args[0] == "identify-friction" and proc.returncode == 0:
                assert "fitted to part of the log only: the log ends at" in proc.stdout
