"""The payloads of a finished MCAP log, channel by channel, read chunk by chunk.

The ``mcap`` package reads the summary (channels, chunk index), finds each chunk and
decompresses it (checking its CRC); the message records inside a decompressed chunk are
then split here with ``struct``, without one Python object per record: the per-record
objects of the package's own iterator were most of a log's reading time
(``benchmarks/NOTES.md``).

The record layout is MCAP's (https://mcap.dev/spec): each record is an opcode (1 byte)
and a length (8 bytes, little-endian); a Message record (opcode 0x05) is the channel id
(2), the sequence (4), the log and publish times (8 + 8) and then the payload.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from typing import BinaryIO

import zstandard
from mcap.data_stream import ReadDataStream
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Chunk
from mcap.stream_reader import get_chunk_data_stream
from mcap.summary import Summary

_MESSAGE = 0x05
_CHUNK = 0x06
_RECORD = struct.Struct("<BQ")
_CHANNEL_ID = struct.Struct("<H")
_MESSAGE_HEADER = 2 + 4 + 8 + 8

UNREADABLE = (
    McapError, ValueError, OSError, EOFError, struct.error, zstandard.ZstdError, IndexError,
    KeyError, TypeError, OverflowError, MemoryError, RuntimeError,
)  # fmt: skip
"""What a damaged file makes the readers raise (a cut or flipped length, a failed CRC or
decompression; lz4's errors are RuntimeErrors): each is a damaged record, to say in one
line, never a traceback."""


@dataclass(frozen=True)
class Damage:
    """A chunk that could not be read (its CRC, its decompression or its records), whose
    messages are left out."""

    offset: int
    """Where the chunk starts in the file [bytes]."""
    start: float
    end: float
    """The log times of its first and last messages [s], from the chunk index."""
    why: str


def payloads(
    f: BinaryIO, summary: Summary, channel_ids: set[int]
) -> tuple[dict[int, list[bytes]], list[Damage]]:
    """Every message payload of the channels ``channel_ids``, in file order per channel
    (the order each channel's messages were written in), and the chunks that could not be
    read: a damaged chunk is left out whole, the others are read around it."""
    out: dict[int, list[bytes]] = {cid: [] for cid in channel_ids}
    damaged: list[Damage] = []
    if not summary.chunk_indexes:  # messages outside chunks (not a forcectl writer's)
        f.seek(0)
        for _, channel, message in make_reader(f).iter_messages(log_time_order=False):
            if channel.id in out:
                out[channel.id].append(message.data)
        return out, damaged
    for index in sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset):
        mine: dict[int, list[bytes]] = {cid: [] for cid in channel_ids}
        try:
            f.seek(index.chunk_start_offset)
            opcode, _ = _RECORD.unpack(f.read(_RECORD.size))
            if opcode != _CHUNK:
                raise McapError(f"no chunk at offset {index.chunk_start_offset} (opcode {opcode})")
            chunk = Chunk.read(ReadDataStream(f))
            stream, size = get_chunk_data_stream(chunk, validate_crc=True)
            _split(stream.read(size), mine)
        except UNREADABLE as exc:
            start, end = index.message_start_time * 1e-9, index.message_end_time * 1e-9
            damaged.append(Damage(index.chunk_start_offset, start, end, describe(exc)))
            continue
        for cid, data in mine.items():
            out[cid].extend(data)
    return out, damaged


def describe(exc: BaseException) -> str:
    """A reading error in one line: its kind and message, never a traceback."""
    text = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def _split(data: bytes, out: dict[int, list[bytes]]) -> None:
    """The message records of one decompressed chunk into ``out`` (other records, and
    channels not in ``out``, are skipped)."""
    view = memoryview(data)
    end, at = len(data), 0
    unpack_record, unpack_channel = _RECORD.unpack_from, _CHANNEL_ID.unpack_from
    while at < end:
        opcode, length = unpack_record(data, at)
        at += _RECORD.size
        if opcode == _MESSAGE:
            (channel,) = unpack_channel(data, at)
            sink = out.get(channel)
            if sink is not None:
                sink.append(view[at + _MESSAGE_HEADER : at + length].tobytes())
        at += length
    if at != end:
        raise McapError(f"a chunk's last record runs {at - end} bytes past its end")
