"""The top-level records of an MCAP file, one at a time, in file order: what mcap's
``StreamReader`` yields, with two differences a damaged file needs. A run of zero bytes where a
record should start (opcode 0x00 is no record of the MCAP spec: pre-allocated or wiped space)
is skipped in one step and counted, where a record-by-record reader spends about 1 s per MB on
it and then loses its alignment; and the scan resumes at the first byte after the run. Records
are parsed by mcap's own record classes."""

from __future__ import annotations

import io
import struct
import zlib
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import BinaryIO

from mcap.data_stream import ReadDataStream
from mcap.exceptions import InvalidMagic, McapError, RecordLengthLimitExceeded
from mcap.reader import make_reader
from mcap.records import Channel, Chunk, DataEnd, Footer, Message, Metadata, Opcode, Schema
from zstandard import ZstdError

MAGIC = b"\x89MCAP0\r\n"
# what mcap's readers and zstandard raise on damaged bytes (found by flipping bits of a bag:
# a wrong length gives OverflowError or struct.error, a wrong id KeyError, a wrong frame
# ZstdError, a wrong string UnicodeDecodeError, a ValueError)
MCAP_DAMAGE = (McapError, EOFError, ValueError, OSError, struct.error, ZstdError, KeyError,
               OverflowError, IndexError, MemoryError)
RECORD_LIMIT_BYTES = 4 * 2**30         # mcap's own default limit on one record's length
_BLOCK = 2**20
# the records the bag tools use; the others are skipped by their length, as mcap skips them
_PARSERS = {Opcode.SCHEMA: Schema.read, Opcode.CHANNEL: Channel.read,
            Opcode.CHUNK: Chunk.read, Opcode.METADATA: Metadata.read,
            Opcode.DATA_END: DataEnd.read, Opcode.FOOTER: Footer.read}


class DataCrcError(ValueError):
    """The data section's CRC (in the DataEnd record) disagrees with the bytes read."""


@dataclass
class ZeroRuns:
    """Where runs of zero bytes stood in place of records: (offset, length) each."""

    runs: list[tuple[int, int]] = field(default_factory=list)

    @property
    def total_bytes(self) -> int:
        return sum(n for _, n in self.runs)

    def describe(self) -> str:
        if not self.runs:
            return ""
        at, n = self.runs[0]
        more = f" and {len(self.runs) - 1} more run(s)" if len(self.runs) > 1 else ""
        return (f"{self.total_bytes} zero byte(s) where records belong (first at offset {at}, "
                f"{n} bytes{more}): skipped")


def _skip_zeros(f: BinaryIO, start: int) -> int:
    """Seek past the run of zero bytes at ``start``; its length."""
    f.seek(start)
    pos = start
    while True:
        block = f.read(_BLOCK)
        if not block:
            return pos - start
        rest = block.lstrip(b"\0")
        if rest:
            pos += len(block) - len(rest)
            f.seek(pos)
            return pos - start
        pos += len(block)


def records(f: BinaryIO, zeros: ZeroRuns) -> Iterator[object]:
    """Each parsed record up to and including the footer. Raises what a damaged record
    raises: struct.error or EOFError for one cut short, InvalidMagic,
    RecordLengthLimitExceeded, DataCrcError, or the record class's own ValueError."""
    head = f.read(len(MAGIC))
    if head != MAGIC:
        raise InvalidMagic(tuple(head))
    crc = zlib.crc32(head)
    while True:
        at = f.tell()
        prefix = f.read(9)
        if len(prefix) < 9:
            raise EOFError("the file ends inside a record's opcode and length")
        opcode, length = struct.unpack("<BQ", prefix)
        if opcode == 0:
            zeros.runs.append((at, _skip_zeros(f, at)))
            continue
        if length > RECORD_LIMIT_BYTES:
            raise RecordLengthLimitExceeded(opcode, length, RECORD_LIMIT_BYTES)
        body = f.read(length)
        if len(body) < length:
            raise EOFError(f"the file ends inside a record (opcode {opcode:#04x})")
        parse = _PARSERS.get(opcode)
        if opcode == Opcode.MESSAGE:
            record = Message.read(ReadDataStream(io.BytesIO(body)), length)
        elif parse is not None:
            record = parse(ReadDataStream(io.BytesIO(body)))
        else:
            record = None
        if isinstance(record, DataEnd):
            if record.data_section_crc not in (0, crc) and not zeros.runs:
                raise DataCrcError(f"data section CRC {record.data_section_crc:#010x}, "
                                   f"the bytes give {crc:#010x}")
        else:
            crc = zlib.crc32(body, zlib.crc32(prefix, crc))
        if record is not None:
            yield record
        if isinstance(record, Footer):
            return


_SUMMARY_OPCODES = {Opcode.SCHEMA, Opcode.CHANNEL, Opcode.CHUNK_INDEX, Opcode.ATTACHMENT_INDEX,
                    Opcode.METADATA_INDEX, Opcode.STATISTICS, Opcode.SUMMARY_OFFSET}
_FOOTER_BYTES = 1 + 8 + 8 + 8 + 4           # opcode, length, summary start, offset start, CRC


def summary_start_problem(f: BinaryIO) -> str:
    """Why the footer's summary offset cannot be right, read in three seeks ("" when it can
    be): a seeking reader (mcap's) that follows a wrong offset walks the file from there record
    by record, which costs minutes on a file padded with zeros. Leaves ``f`` where it was."""
    where = f.tell()
    try:
        return _summary_start_problem(f)
    finally:
        f.seek(where)


def _summary_start_problem(f: BinaryIO) -> str:
    f.seek(0, io.SEEK_END)
    size = f.tell()
    if size < 2 * len(MAGIC) + _FOOTER_BYTES:
        return "the file is too short to hold a footer"
    f.seek(size - len(MAGIC) - _FOOTER_BYTES)
    footer = f.read(_FOOTER_BYTES + len(MAGIC))
    if footer[-len(MAGIC):] != MAGIC or footer[0] != Opcode.FOOTER:
        return "no footer at the end of the file"
    start = struct.unpack_from("<Q", footer, 9)[0]
    if start == 0:
        return ""                             # no summary section: nothing to seek
    if not len(MAGIC) <= start < size - _FOOTER_BYTES - len(MAGIC):
        return f"the footer's summary offset {start} is outside the file"
    f.seek(start)
    if f.read(1)[0] not in _SUMMARY_OPCODES:
        return f"the footer's summary offset {start} points at no summary record"
    return ""


def seeking_summary(f: BinaryIO):
    """mcap's summary of the file through its seeking reader, or None where the footer's offset
    cannot be right or the summary does not parse: (reader, summary) or (None, None)."""
    if summary_start_problem(f):
        return None, None
    try:
        reader = make_reader(f)
        return reader, reader.get_summary()
    except MCAP_DAMAGE:
        return None, None
