"""Issue 24 item 9: the bag tools read what mcap reads. One flipped byte in the first chunk's
header (its CRC, its opcode, its compression string, a length of 2^64-1) stopped our linear
scan at the first chunk: `check` reported 0 readable messages and `recover` refused, where
mcap's indexed reader reads every message. The reference count is mcap's own indexed reader
(an independent reader), on the damaged file itself."""

from __future__ import annotations

import io
import struct
import subprocess
from pathlib import Path

import pytest
from mcap.reader import make_reader
from ros_harness import VENV_BIN

from oei_advisor.bag.reader import read_bag

SAMPLE = Path(__file__).resolve().parents[1] / "bags" / "oei_loiter" / "oei_loiter_0.mcap"
# the chunk record: opcode (1), length (8), then start, end, uncompressed size (8 each), the
# uncompressed CRC (4), the compression string (4-byte length, then the text) - MCAP spec
CONTENT = 9


def _flip(at: int, mask: int):
    def damage(data: bytearray, off: int) -> None:
        data[off + at] ^= mask
    return damage


def _huge_length(data: bytearray, off: int) -> None:
    data[off + 1:off + 9] = struct.pack("<Q", 2**64 - 1)      # the chunk's record length


FLIPS = {
    "crc": _flip(CONTENT + 24, 0x01),
    "opcode": _flip(0, 0x79),
    "compression": _flip(CONTENT + 32, 0x02),     # "zstd" -> "xstd"
    "length 2^64-1": _huge_length,
}


def _mcap_indexed_count(path: Path) -> int:
    n = 0
    with open(path, "rb") as f:
        for _ in make_reader(f).iter_messages():
            n += 1
    return n


@pytest.fixture(scope="module")
def first_chunk_offset() -> int:
    with open(SAMPLE, "rb") as f:
        return make_reader(f).get_summary().chunk_indexes[0].chunk_start_offset


@pytest.mark.parametrize("what", list(FLIPS))
def test_a_flipped_chunk_header_loses_nothing_mcap_reads(what, first_chunk_offset,
                                                         tmp_path) -> None:
    data = bytearray(SAMPLE.read_bytes())
    FLIPS[what](data, first_chunk_offset)
    damaged = tmp_path / "damaged.mcap"
    damaged.write_bytes(bytes(data))
    reference = _mcap_indexed_count(damaged)
    assert reference > 40_000                      # mcap reads (nearly) all of it
    bag = read_bag(damaged)
    assert len(bag.messages) >= reference
    assert not bag.intact and "chunk index" in bag.files[0].error
    check = subprocess.run([str(VENV_BIN / "oei-bag"), "check", str(damaged)],
                           capture_output=True, text=True, timeout=120)
    assert check.returncode == 1 and "DAMAGED" in check.stdout, check.stdout + check.stderr
    out = tmp_path / "recovered"
    rec = subprocess.run([str(VENV_BIN / "oei-bag"), "recover", str(damaged), str(out)],
                         capture_output=True, text=True, timeout=120)
    assert rec.returncode == 0, rec.stdout + rec.stderr
    recovered = sum(_mcap_indexed_count(p) for p in out.glob("*.mcap"))
    assert recovered >= 0.99 * reference, (recovered, reference)


def test_a_flipped_summary_offset_is_damage(tmp_path) -> None:
    """One bit of the footer's summary_start: every record still scans, but mcap's seeking
    reader refuses the file (the reference: mcap itself). `check` said "intact"; now it says
    DAMAGED and exits 1, and `recover` writes a file mcap reads whole."""
    data = bytearray(SAMPLE.read_bytes())
    footer = len(data) - 8 - (1 + 8 + 8 + 8 + 4)        # opcode, length, 2 offsets, CRC
    data[footer + 9 + 2] ^= 0x01
    damaged = tmp_path / "damaged.mcap"
    damaged.write_bytes(bytes(data))
    with pytest.raises(Exception), open(damaged, "rb") as f:   # noqa: B017
        make_reader(f).get_summary()
    check = subprocess.run([str(VENV_BIN / "oei-bag"), "check", str(damaged)],
                           capture_output=True, text=True, timeout=120)
    assert check.returncode == 1 and "summary" in check.stdout, check.stdout
    out = tmp_path / "recovered"
    rec = subprocess.run([str(VENV_BIN / "oei-bag"), "recover", str(damaged), str(out)],
                         capture_output=True, text=True, timeout=120)
    assert rec.returncode == 0, rec.stdout + rec.stderr
    original = _mcap_indexed_count(SAMPLE)
    assert sum(_mcap_indexed_count(p) for p in out.glob("*.mcap")) == original


def test_zero_bytes_between_records_are_skipped_and_all_else_is_read(tmp_path) -> None:
    """4 MB of zero bytes between two chunks (pre-allocated or wiped space). The record-by-record
    scan read them as 466,033 empty records of opcode 0 (some 0.3-1 s per MB, 2 GB: many
    minutes), lost its alignment at the end and read 76 messages; mcap's readers refuse the
    file. Now the run is skipped in one step, said, and every message after it is read: the
    reference count is mcap's indexed reader on the undamaged sample."""
    data = SAMPLE.read_bytes()
    with open(SAMPLE, "rb") as f:
        at = make_reader(f).get_summary().chunk_indexes[3].chunk_start_offset
    padded = tmp_path / "padded.mcap"
    padded.write_bytes(data[:at] + bytes(4 * 2**20) + data[at:])
    bag = read_bag(padded)
    assert len(bag.messages) == _mcap_indexed_count(SAMPLE)
    assert not bag.intact and f"{4 * 2**20} zero byte(s)" in bag.files[0].error
    check = subprocess.run([str(VENV_BIN / "oei-bag"), "check", str(padded)],
                           capture_output=True, text=True, timeout=120)
    assert check.returncode == 1 and "zero byte" in check.stdout, check.stdout


@pytest.fixture(scope="module")
def flips_mcap_refuses() -> list[tuple[int, str]]:
    """Single bit flips inside chunks' compressed data that mcap's own indexed reader fails on
    (the independent judge that the flip is damage), one per exception type it raises."""
    data = SAMPLE.read_bytes()
    with open(SAMPLE, "rb") as f:
        chunks = make_reader(f).get_summary().chunk_indexes
    found: dict[str, int] = {}
    for k in range(len(chunks) // 8, len(chunks), len(chunks) // 8):
        for back in (1, 5, 50):
            at = chunks[k].chunk_start_offset + chunks[k].chunk_length - back
            damaged = bytearray(data)
            damaged[at] ^= 0x10
            try:
                for _ in make_reader(io.BytesIO(bytes(damaged))).iter_messages(
                        log_time_order=True):
                    pass
            except Exception as exc:   # whatever mcap raises marks the flip as damage
                found.setdefault(type(exc).__name__, at)
    return [(at, name) for name, at in sorted(found.items())]


@pytest.mark.parametrize("which", range(2))
def test_a_chunk_damaged_inside_its_data_is_reported_not_raised(which, flips_mcap_refuses,
                                                                 tmp_path) -> None:
    """mcap's reader raises midway through such a bag (ZstdError, KeyError, OverflowError,
    found by a sweep of flipped bits): `oei-report` printed a traceback. Now the report reads
    the rest by the tolerant scan, titles the page DAMAGED BAG and exits 1; `check` exits 1."""
    assert len(flips_mcap_refuses) >= 2, flips_mcap_refuses
    at, raised = flips_mcap_refuses[which]
    data = bytearray(SAMPLE.read_bytes())
    data[at] ^= 0x10
    damaged = tmp_path / "damaged.mcap"
    damaged.write_bytes(bytes(data))
    rep = subprocess.run([str(VENV_BIN / "oei-report"), str(damaged), "-o", str(tmp_path / "r")],
                         capture_output=True, text=True, timeout=120)
    assert "Traceback" not in rep.stdout + rep.stderr, (raised, rep.stderr[-1500:])
    assert rep.returncode == 1, (raised, rep.stdout + rep.stderr)
    assert "DAMAGED BAG" in (tmp_path / "r" / "report.md").read_text()
    check = subprocess.run([str(VENV_BIN / "oei-bag"), "check", str(damaged)],
                           capture_output=True, text=True, timeout=120)
    assert check.returncode == 1 and "Traceback" not in check.stdout + check.stderr
