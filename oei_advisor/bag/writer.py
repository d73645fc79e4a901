"""Bag writer: MCAP the way rosbag2 writes it, plus rosbag2's ``metadata.yaml``.

A bag is a directory ``NAME/`` holding ``NAME_0.mcap``, ``NAME_1.mcap``, ... and
``metadata.yaml``. Each file: profile ``ros2``, message encoding ``cdr``, schemas ``ros2msg``
named ``pkg/msg/Type`` with the full definition text, channel metadata
``offered_qos_profiles``, a ``rosbag2`` metadata record, zstd chunks. Log time = receive time,
publish time = source timestamp. Files split by size or duration; the latest message of every
transient-local (latched) topic is repeated at the start of each new file.

Crash safety: the open chunk is closed and the stream flushed to the OS every
``flush_period_s`` of log time as messages are written, and by :meth:`BagWriter.flush`, which
the recorder calls on a steady-clock timer, so a kill -9 loses at most the last period even
when the topics go quiet. ``oei-bag check`` / ``recover`` read back every complete chunk.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import yaml
from mcap.writer import CompressionType, Writer

from oei_advisor.bag.msgdefs import full_definition
from oei_advisor.bag.offered_qos import OfferedQos, dump_profiles

ROSBAG2_VERSION = 9
ROS_DISTRO = "jazzy"
DEFAULT_CHUNK_BYTES = 256 * 1024


@dataclass
class TopicInfo:
    name: str
    type_name: str                       # pkg/msg/Type
    qos: list[OfferedQos]
    count: int = 0
    last: tuple[bytes, int, int] | None = None    # latest (data, log ns, publish ns)

    @property
    def latched(self) -> bool:
        return bool(self.qos) and all(q.latched for q in self.qos)


@dataclass
class FileInfo:
    path: str
    start_ns: int = 0
    end_ns: int = 0
    count: int = 0


@dataclass
class SplitPolicy:
    max_bytes: int = 0                   # 0 = no size split
    max_duration_s: float = 0.0          # 0 = no duration split


class BagWriter:
    def __init__(self, directory: str | Path, split: SplitPolicy | None = None,
                 chunk_bytes: int = DEFAULT_CHUNK_BYTES, flush_period_s: float = 1.0,
                 compression: str = "zstd") -> None:
        self.dir = Path(directory)
        if self.dir.exists() and any(self.dir.iterdir()):
            raise FileExistsError(f"bag directory {self.dir} exists and is not empty")
        self.dir.mkdir(parents=True, exist_ok=True)
        self.split = split or SplitPolicy()
        self.chunk_bytes = chunk_bytes
        self.flush_period_ns = int(flush_period_s * 1e9)
        self.compression = CompressionType.ZSTD if compression == "zstd" else \
            CompressionType.NONE
        self.topics: dict[str, TopicInfo] = {}
        self.files: list[FileInfo] = []
        self._writer: Writer | None = None
        self._stream = None
        self._schema_ids: dict[str, int] = {}
        self._channel_ids: dict[str, int] = {}
        self._file_start_ns = 0
        self._last_flush_ns = 0
        self._unflushed = 0
        self.custom_data: dict[str, str] = {}     # rosbag2 metadata custom_data (strings)
        self.closed = False
        self._open_file()

    # -- files ---------------------------------------------------------------------------
    @property
    def name(self) -> str:
        return self.dir.name

    def _open_file(self) -> None:
        path = self.dir / f"{self.name}_{len(self.files)}.mcap"
        self._stream = open(path, "xb")    # noqa: SIM115 - closed in _finish_file()
        self._writer = Writer(self._stream, chunk_size=self.chunk_bytes,
                              compression=self.compression)
        self._writer.start(profile="ros2", library="oei_advisor")
        self._schema_ids.clear()
        self._channel_ids.clear()
        self.files.append(FileInfo(path.name))
        self._file_start_ns = 0

    def _finish_file(self) -> None:
        assert self._writer is not None and self._stream is not None
        self._writer.add_metadata("rosbag2", {"serialized_metadata": self._metadata_yaml()})
        self._writer.finish()
        self._stream.flush()
        os.fsync(self._stream.fileno())
        self._stream.close()
        self._writer = None

    def _channel(self, topic: TopicInfo) -> int:
        assert self._writer is not None
        if topic.name not in self._channel_ids:
            if topic.type_name not in self._schema_ids:
                self._schema_ids[topic.type_name] = self._writer.register_schema(
                    topic.type_name, "ros2msg", full_definition(topic.type_name).encode())
            self._channel_ids[topic.name] = self._writer.register_channel(
                topic.name, "cdr", self._schema_ids[topic.type_name],
                {"offered_qos_profiles": dump_profiles(topic.qos), "topic_type_hash": ""})
        return self._channel_ids[topic.name]

    def _maybe_split(self, log_ns: int) -> None:
        f = self.files[-1]
        size = self._stream.tell() if self._stream else 0
        too_big = self.split.max_bytes and size >= self.split.max_bytes
        too_long = self.split.max_duration_s and f.count and \
            (log_ns - f.start_ns) >= self.split.max_duration_s * 1e9
        if not (too_big or too_long):
            return
        self._finish_file()
        self._open_file()
        for topic in self.topics.values():            # repeat latched topics
            if topic.latched and topic.last is not None:
                data, _, pub_ns = topic.last
                self._write(topic, data, log_ns, pub_ns, count=False)

    # -- public API ----------------------------------------------------------------------
    def add_topic(self, name: str, type_name: str, qos: list[OfferedQos]) -> None:
        if name in self.topics:
            return
        if type_name.count("/") != 2:
            raise ValueError(f"type name must be pkg/msg/Type, not {type_name!r}")
        full_definition(type_name)          # fail early if the definition is unknown
        self.topics[name] = TopicInfo(name, type_name, list(qos))

    def write(self, topic_name: str, data: bytes, log_time_ns: int,
              publish_time_ns: int | None = None) -> None:
        if self.closed:
            raise RuntimeError("bag is closed")
        topic = self.topics[topic_name]
        self._maybe_split(log_time_ns)
        self._write(topic, data, log_time_ns,
                    log_time_ns if publish_time_ns is None else publish_time_ns)

    def _write(self, topic: TopicInfo, data: bytes, log_ns: int, pub_ns: int,
               count: bool = True) -> None:
        assert self._writer is not None
        channel = self._channel(topic)
        self._writer.add_message(channel, log_time=log_ns, data=data, publish_time=pub_ns,
                                 sequence=topic.count)
        f = self.files[-1]
        if f.count == 0:
            f.start_ns = log_ns
        f.start_ns = min(f.start_ns, log_ns)
        f.end_ns = max(f.end_ns, log_ns)
        f.count += 1
        if count:
            topic.count += 1
        if topic.latched:
            topic.last = (data, log_ns, pub_ns)
        self._unflushed += 1
        if self.flush_period_ns and log_ns - self._last_flush_ns >= self.flush_period_ns:
            self._writer.flush()            # close the chunk: it survives a kill -9
            self._last_flush_ns = log_ns
            self._unflushed = 0

    def flush(self) -> int:
        """Close the open chunk and hand it to the OS now (what a kill -9 cannot take back);
        returns the number of messages it held (0: nothing to do)."""
        if self.closed or self._writer is None or not self._unflushed:
            return 0
        n, self._unflushed = self._unflushed, 0
        self._writer.flush()
        return n

    def close(self) -> None:
        if self.closed:
            return
        self._finish_file()
        (self.dir / "metadata.yaml").write_text(self._metadata_yaml())
        self.closed = True

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- rosbag2 metadata ----------------------------------------------------------------
    def _metadata_yaml(self) -> str:
        files = [f for f in self.files if f.count] or self.files[:1]
        start = min((f.start_ns for f in files if f.count), default=0)
        end = max((f.end_ns for f in files), default=0)
        info = {
            "version": ROSBAG2_VERSION,
            "storage_identifier": "mcap",
            "duration": {"nanoseconds": max(end - start, 0)},
            "starting_time": {"nanoseconds_since_epoch": start},
            "message_count": sum(t.count for t in self.topics.values()),
            "topics_with_message_count": [
                {"topic_metadata": {"name": t.name, "type": t.type_name,
                                    "serialization_format": "cdr",
                                    "offered_qos_profiles": [q.as_dict() for q in t.qos],
                                    "type_description_hash": ""},
                 "message_count": t.count}
                for t in self.topics.values()],
            "compression_format": "",
            "compression_mode": "",
            "relative_file_paths": [f.path for f in self.files],
            "files": [{"path": f.path,
                       "starting_time": {"nanoseconds_since_epoch": f.start_ns},
                       "duration": {"nanoseconds": max(f.end_ns - f.start_ns, 0)},
                       "message_count": f.count} for f in self.files],
            "custom_data": {str(k): str(v) for k, v in self.custom_data.items()},
            "ros_distro": ROS_DISTRO,
        }
        return yaml.safe_dump({"rosbag2_bagfile_information": info}, sort_keys=False)

