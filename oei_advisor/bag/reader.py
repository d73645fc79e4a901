"""Bag reading that survives damage: a linear scan of every MCAP file that keeps whatever
complete records it finds, and says where and why it stopped."""

from __future__ import annotations

import io
import struct
from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path

import yaml
from mcap.data_stream import ReadDataStream
from mcap.reader import make_reader
from mcap.records import Channel, Chunk, Footer, Message, Metadata, Opcode, Schema
from mcap.stream_reader import (
    CRCValidationError,
    breakup_chunk,
    get_chunk_data_stream,
)

from oei_advisor.bag.mcap_records import (
    MCAP_DAMAGE,
    ZeroRuns,
    seeking_summary,
    summary_start_problem,
)
from oei_advisor.bag.mcap_records import records as mcap_records
from oei_advisor.bag.offered_qos import OfferedQos, parse_profiles


class BagError(ValueError):
    """A bag that cannot be read, with the reason."""


MCAP_MAGIC = b"\x89MCAP0\r\n"


def check_mcap_file(path: Path) -> None:
    """Refuse what is not a regular file starting with the MCAP magic (a FIFO, a device, an
    empty or a non-MCAP file), before anything reads it."""
    if not path.exists():
        raise BagError(f"{path}: no such file")
    if not path.is_file():
        raise BagError(f"{path}: not a regular file")
    with open(path, "rb") as f:
        head = f.read(len(MCAP_MAGIC))
    if not head:
        raise BagError(f"{path}: empty file")
    if head != MCAP_MAGIC:
        raise BagError(f"{path}: not an MCAP file (no MCAP magic at the start)")


@dataclass(frozen=True)
class BagMessage:
    topic: str
    type_name: str
    data: bytes
    log_time_ns: int
    publish_time_ns: int


@dataclass
class ChannelInfo:
    topic: str
    type_name: str
    schema_text: str
    qos: list[OfferedQos]
    metadata: dict[str, str]


@dataclass
class FileReport:
    path: str
    chunks: int = 0
    messages: int = 0
    complete: bool = False           # footer reached: the file was closed properly
    error: str = ""                  # why the scan stopped early ("" when complete)
    profile: str = ""
    channels: dict[int, ChannelInfo] = field(default_factory=dict)
    schemas: dict[int, Schema] = field(default_factory=dict)
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)


def bag_files(path: str | Path) -> list[Path]:
    """The MCAP files of a bag directory (in split order) or a single file."""
    p = Path(path)
    if not p.exists():
        raise BagError(f"{p}: no such bag file or directory")
    if not p.is_dir():
        check_mcap_file(p)
        return [p]
    files = sorted(p.glob("*.mcap"), key=lambda f: (len(f.stem), f.stem))
    if not files:
        raise BagError(f"{p}: no .mcap files in the bag directory")
    for f in files:
        check_mcap_file(f)
    return files


def scan_file(path: Path, messages: list[BagMessage] | None = None) -> FileReport:
    """Scan one MCAP file record by record; collect messages into ``messages``. Where the
    scan stops on damage and the file's summary is readable, the chunks are read again one by
    one through the summary's chunk index (what mcap's indexed reader does), each on its own:
    a damaged chunk costs only its own messages; the more complete reading is kept, and the
    report says which, and why."""
    got: list[BagMessage] = []
    report = _scan_linear(path, got)
    if not report.error:
        report.error = _summary_problem(path)
    if report.error:
        indexed: list[BagMessage] = []
        alt = _scan_indexed(path, indexed)
        if alt is not None and alt.messages > report.messages:
            alt.error = (f"{report.error}; read through the summary's chunk index instead"
                         + (f" ({alt.error})" if alt.error else ""))
            report, got = alt, indexed
    if messages is not None:
        messages.extend(got)
    return report


def _scan_linear(path: Path, messages: list[BagMessage] | None) -> FileReport:
    report = FileReport(str(path))
    zeros = ZeroRuns()
    try:
        with open(path, "rb") as f:
            for record in mcap_records(f, zeros):
                if isinstance(record, Chunk):
                    inner = breakup_chunk(record, validate_crc=True)   # raises on damage
                    report.chunks += 1
                    for r in inner:
                        _take(r, report, messages)
                else:
                    _take(record, report, messages)
                if isinstance(record, Footer):
                    report.complete = True
    except struct.error:
        report.error = "truncated or corrupt record (a record is cut short)"
    except MCAP_DAMAGE as exc:
        report.error = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
    if not report.complete and not report.error:
        report.error = "file ends without a footer (truncated)"
    report.error = "; ".join(e for e in (zeros.describe(), report.error) if e)
    return report


def _summary_problem(path: Path) -> str:
    """Why the summary section of a file that scans clean cannot be read by a reader that
    seeks (mcap's, rosbags'), e.g. a footer whose offsets point elsewhere; "" when it can."""
    try:
        with open(path, "rb") as f:
            problem = summary_start_problem(f)
            if not problem:
                make_reader(f).get_summary()
    except MCAP_DAMAGE as exc:
        problem = f"({type(exc).__name__})"
    if not problem:
        return ""
    return (f"the end of the file (footer, summary) cannot be read: {problem}: truncated, or "
            f"damaged; readers that seek (mcap, rosbags) refuse it; recover rewrites it")


def footer_problems(path: str | Path) -> list[str]:
    """Per file of the bag, why its end cannot be read (no footer: truncated, or a summary a
    seeking reader refuses), without scanning it: a quick check for the tools that stream."""
    out = []
    for file in bag_files(path):
        problem = _summary_problem(file)
        if problem:
            out.append(f"{file.name}: {problem}")
    return out


def _scan_indexed(path: Path, messages: list[BagMessage]) -> FileReport | None:
    """Every chunk the summary indexes, read at its offset with the index's length and
    compression (so a flipped length, opcode or compression string in the chunk's own header
    does not matter); a chunk whose CRC disagrees is kept when it decompresses and parses
    (said in the report); records are kept up to a damaged one. None without a summary."""
    with open(path, "rb") as f:
        _, summary = seeking_summary(f)
    if summary is None or not summary.chunk_indexes:
        return None
    report = FileReport(str(path), complete=True)
    for schema in summary.schemas.values():
        _take(schema, report, None)
    for channel in summary.channels.values():
        _take(channel, report, None)
    lost, unverified = 0, 0
    with open(path, "rb") as f:
        for index in summary.chunk_indexes:
            try:
                records, crc_ok = _chunk_records(f, index)
            except (*MCAP_DAMAGE, BagError):
                lost += 1
                continue
            unverified += not crc_ok
            report.chunks += 1
            for record in records:
                try:
                    _take(record, report, messages)
                except BagError:
                    continue
    notes = [f"{lost} of {len(summary.chunk_indexes)} chunk(s) unreadable"] if lost else []
    if unverified:
        notes.append(f"{unverified} chunk(s) kept whose CRC disagrees")
    report.error = "; ".join(notes)
    return report


def _chunk_records(f, index) -> tuple[list[object], bool]:
    """The records of the chunk at ``index``, and whether its CRC agrees."""
    f.seek(index.chunk_start_offset + 9)                  # past the opcode and length
    body = f.read(index.chunk_length - 9)
    if len(body) < index.chunk_length - 9:
        raise BagError("chunk cut short")
    chunk = Chunk.read(ReadDataStream(io.BytesIO(body)))
    if chunk.compression != index.compression:
        chunk = replace(chunk, compression=index.compression)
    crc_ok = True
    try:
        get_chunk_data_stream(chunk, validate_crc=True)
    except CRCValidationError:
        crc_ok = False
    stream, length = get_chunk_data_stream(chunk, validate_crc=False)
    records: list[object] = []
    try:
        while stream.count < length:
            opcode, size = stream.read1(), stream.read8()
            if size > length - stream.count:
                break                                      # a record length past the chunk
            if opcode == Opcode.MESSAGE:
                records.append(Message.read(stream, size))
            elif opcode == Opcode.CHANNEL:
                records.append(Channel.read(stream))
            elif opcode == Opcode.SCHEMA:
                records.append(Schema.read(stream))
            else:
                stream.read(size)
    except MCAP_DAMAGE:
        pass                                               # the records before it stand
    return records, crc_ok


def _take(record: object, report: FileReport, messages: list[BagMessage] | None) -> None:
    if isinstance(record, Schema):
        report.schemas[record.id] = record
    elif isinstance(record, Channel):
        schema = report.schemas.get(record.schema_id)
        type_name = schema.name if schema else ""
        text = schema.data.decode(errors="replace") if schema else ""
        report.channels[record.id] = ChannelInfo(
            record.topic, type_name, text,
            parse_profiles(record.metadata.get("offered_qos_profiles", "")),
            dict(record.metadata))
    elif isinstance(record, Message):
        channel = report.channels.get(record.channel_id)
        if channel is None:
            raise BagError(f"message on unknown channel {record.channel_id}")
        report.messages += 1
        if messages is not None:
            messages.append(BagMessage(channel.topic, channel.type_name, record.data,
                                       record.log_time, record.publish_time))
    elif isinstance(record, Metadata):
        report.metadata[record.name] = dict(record.metadata)


@dataclass
class Bag:
    """Everything readable in a bag, in log-time order."""

    path: str
    files: list[FileReport]
    messages: list[BagMessage]
    _by_topic: dict[str, list[BagMessage]] | None = field(default=None, repr=False)

    @property
    def intact(self) -> bool:
        return all(f.complete and not f.error for f in self.files)

    @property
    def channels(self) -> dict[str, ChannelInfo]:
        out: dict[str, ChannelInfo] = {}
        for f in self.files:
            for c in f.channels.values():
                out.setdefault(c.topic, c)
        return out

    def topic_messages(self, topic: str) -> list[BagMessage]:
        """One topic's messages in log-time order (indexed once, not rescanned per call)."""
        if self._by_topic is None:
            self._by_topic = {}
            for m in self.messages:
                self._by_topic.setdefault(m.topic, []).append(m)
        return self._by_topic.get(topic, [])

    @property
    def duration_s(self) -> float:
        if not self.messages:
            return 0.0
        return (self.messages[-1].log_time_ns - self.messages[0].log_time_ns) * 1e-9


def stream_topics(path: str | Path, topics: list[str],
                  damage: list[str] | None = None) -> Iterator[BagMessage]:
    """The messages of ``topics`` only, file by file in log-time order, without loading the
    bag: through the MCAP index (``mcap``'s reader) where a file has one, else by the
    damage-tolerant scan. ``damage`` collects what was found damaged on the way."""
    wanted = set(topics)
    for file in bag_files(path):
        yield from _stream_file(file, wanted, damage if damage is not None else [])


def _stream_file(file: Path, topics: set[str], damage: list[str]) -> Iterator[BagMessage]:
    """Through mcap's index; where a chunk turns out damaged midway (a bit flipped inside its
    compressed data: the index cannot know), the rest comes from the damage-tolerant scan,
    from the last log time already given on (the damaged chunk's messages are lost there)."""
    last_ns = None
    with open(file, "rb") as f:
        reader, summary = seeking_summary(f)
        if reader is not None and summary is not None and summary.chunk_indexes:
            try:
                for schema, channel, message in reader.iter_messages(topics=list(topics),
                                                                     log_time_order=True):
                    last_ns = message.log_time
                    yield BagMessage(channel.topic, schema.name if schema else "",
                                     message.data, message.log_time, message.publish_time)
                return
            except MCAP_DAMAGE as exc:
                damage.append(f"{file.name}: a chunk the index names does not read "
                              f"({type(exc).__name__}); the rest read by the tolerant scan")
    for m in _scanned(file, topics):
        if last_ns is None or m.log_time_ns > last_ns:
            yield m


def _scanned(file: Path, topics: set[str]) -> Iterator[BagMessage]:
    got: list[BagMessage] = []
    scan_file(file, got)
    yield from sorted((m for m in got if m.topic in topics), key=lambda m: m.log_time_ns)


def metadata_problems(bag: Bag) -> list[str]:
    """Cross-check a bag directory's ``metadata.yaml`` (read with ``safe_load``) against the
    MCAP files: the message count per topic and the file list. Empty when they agree, or when
    there is no metadata.yaml (a single file, or a bag killed before it was written)."""
    path = Path(bag.path)
    meta_path = path / "metadata.yaml"
    if not path.is_dir() or not meta_path.exists():
        return []
    if not meta_path.is_file():
        return [f"{meta_path}: not a regular file"]
    try:
        meta = yaml.safe_load(meta_path.read_text())
        info = meta["rosbag2_bagfile_information"]
        counts = {t["topic_metadata"]["name"]: int(t["message_count"])
                  for t in info["topics_with_message_count"]}
        files = [str(f) for f in info.get("relative_file_paths", [])]
    except (OSError, UnicodeDecodeError, yaml.YAMLError, KeyError, TypeError,
            ValueError) as exc:
        return [f"{meta_path}: unreadable ({type(exc).__name__})"]
    problems = []
    actual: dict[str, int] = {}
    for m in bag.messages:
        actual[m.topic] = actual.get(m.topic, 0) + 1
    for topic in sorted(set(counts) | set(actual)):
        want, have = counts.get(topic, 0), actual.get(topic, 0)
        # latched topics are repeated at the start of each split file: the MCAP may hold more
        if have < want or (have > want and len(bag.files) == 1):
            problems.append(f"metadata.yaml says {want} message(s) on {topic}, the MCAP holds "
                            f"{have}")
    names = sorted(Path(f.path).name for f in bag.files)
    if files and sorted(files) != names:
        problems.append(f"metadata.yaml lists files {sorted(files)}, the bag has {names}")
    return problems


def read_bag(path: str | Path, *, strict: bool = False) -> Bag:
    """Read every message of a bag. ``strict``: a damaged file raises :class:`BagError`
    (what the player needs); otherwise what can be read is returned with the reports."""
    reports: list[FileReport] = []
    messages: list[BagMessage] = []
    for file in bag_files(path):
        got: list[BagMessage] = []
        report = scan_file(file, got)
        reports.append(report)
        if strict and (report.error or not report.complete):
            raise BagError(f"{file}: {report.error or 'incomplete'} after {report.chunks} "
                           f"complete chunk(s), {report.messages} message(s)")
        got.sort(key=lambda m: m.log_time_ns)
        messages.extend(got)
    messages.sort(key=lambda m: m.log_time_ns)
    return Bag(str(path), reports, messages)


def custom_data(path: str | Path) -> dict[str, str]:
    """A bag directory's metadata.yaml custom_data (the recorder's tail, software version and
    loss figures); empty without one, or when it does not read."""
    meta = Path(path) / "metadata.yaml"
    if not meta.is_file():
        return {}
    try:
        data = yaml.safe_load(meta.read_text())["rosbag2_bagfile_information"]
        return {str(k): str(v) for k, v in (data.get("custom_data") or {}).items()}
    except (OSError, yaml.YAMLError, KeyError, TypeError, AttributeError):
        return {}
