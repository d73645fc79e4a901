"""Bag reading that survives damage: a linear scan of every MCAP file that keeps whatever
complete records it finds, and says where and why it stopped."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from mcap.exceptions import McapError
from mcap.records import Channel, Chunk, DataEnd, Footer, Message, Metadata, Schema
from mcap.stream_reader import StreamReader, breakup_chunk

from oei_advisor.bag.qos import OfferedQos, parse_profiles


class BagError(ValueError):
    """A bag that cannot be read, with the reason."""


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
    if p.is_file():
        return [p]
    if not p.is_dir():
        raise BagError(f"{p}: no such bag file or directory")
    files = sorted(p.glob("*.mcap"), key=lambda f: (len(f.stem), f.stem))
    if not files:
        raise BagError(f"{p}: no .mcap files in the bag directory")
    return files


def scan_file(path: Path, messages: list[BagMessage] | None = None) -> FileReport:
    """Scan one MCAP file record by record; collect messages into ``messages``."""
    report = FileReport(str(path))
    try:
        with open(path, "rb") as f:
            reader = StreamReader(f, emit_chunks=True, validate_crcs=True)
            for record in reader.records:
                if isinstance(record, Chunk):
                    inner = breakup_chunk(record, validate_crc=True)   # raises on damage
                    report.chunks += 1
                    for r in inner:
                        _take(r, report, messages)
                else:
                    _take(record, report, messages)
                if isinstance(record, Footer):
                    report.complete = True
    except (McapError, EOFError, ValueError, OSError, KeyError) as exc:
        report.error = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
    except Exception as exc:
        report.error = f"{type(exc).__name__}: {exc}"
    if not report.complete and not report.error:
        report.error = "file ends without a footer (truncated)"
    return report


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
    elif isinstance(record, DataEnd):
        pass


@dataclass
class Bag:
    """Everything readable in a bag, in log-time order."""

    path: str
    files: list[FileReport]
    messages: list[BagMessage]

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
        return [m for m in self.messages if m.topic == topic]

    @property
    def duration_s(self) -> float:
        if not self.messages:
            return 0.0
        return (self.messages[-1].log_time_ns - self.messages[0].log_time_ns) * 1e-9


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

