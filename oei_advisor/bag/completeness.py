"""How complete a recording is: the recorder's own loss figures (metadata.yaml custom_data)
and the gaps in an input topic's header stamps, so a run can say what it lost."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

GAP_FACTOR = 2.5           # a stamp step this many nominal periods long is a gap


@dataclass(frozen=True)
class Completeness:
    topic: str
    samples: int
    nominal_period_s: float
    gaps: int                      # stamp steps longer than GAP_FACTOR nominal periods
    missing_s: float               # the time those gaps cover beyond one period each
    span_s: float
    recorder_lost: int             # what the recorder counted (DDS sequence numbers), -1: n/a
    bag_damaged: bool = False      # only the readable part of a damaged bag was counted

    @property
    def complete(self) -> bool:
        return self.gaps == 0 and self.recorder_lost <= 0 and not self.bag_damaged

    def describe(self) -> str:
        lost = "" if self.recorder_lost < 0 else f"; the recorder counted {self.recorder_lost} " \
            "lost sample(s)"
        if self.bag_damaged:
            return (f"{self.topic}: {self.samples} samples over {self.span_s:.0f} s in the "
                    f"readable part, {self.gaps} gap(s) in it; the bag is damaged: what it "
                    f"held besides is lost{lost}")
        if self.gaps == 0:
            return f"{self.topic}: complete, {self.samples} samples over {self.span_s:.0f} s{lost}"
        return (f"{self.topic}: {self.gaps} gap(s), {self.missing_s:.1f} s of {self.span_s:.0f} s "
                f"missing{lost}")


def stamp_gaps(stamps_s: np.ndarray, nominal_period_s: float | None = None
               ) -> tuple[int, float, float]:
    """(gaps, missing seconds, nominal period) of a series of header stamps."""
    t = np.sort(np.asarray(stamps_s, dtype=float))
    if t.size < 3:
        return 0, 0.0, float("nan")
    steps = np.diff(t)
    period = float(np.median(steps)) if nominal_period_s is None else nominal_period_s
    if not period > 0:
        return 0, 0.0, period
    long = steps[steps > GAP_FACTOR * period]
    return int(long.size), float(np.sum(long - period)), period


def recorder_lost(bag_dir: str | Path) -> int:
    """The recorder's lost-sample count from metadata.yaml, or -1 when it is not there."""
    meta = Path(bag_dir) / "metadata.yaml"
    if not meta.is_file():
        return -1
    try:
        info = yaml.safe_load(meta.read_text())["rosbag2_bagfile_information"]
        return int(info.get("custom_data", {}).get("lost_samples", -1))
    except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError):
        return -1


def completeness(bag_dir: str | Path, topic: str, stamps_s: np.ndarray,
                 bag_damaged: bool = False) -> Completeness:
    gaps, missing, period = stamp_gaps(stamps_s)
    t = np.asarray(stamps_s, dtype=float)
    span = float(t.max() - t.min()) if t.size else 0.0
    return Completeness(topic, int(t.size), period, gaps, missing, span,
                        recorder_lost(bag_dir), bag_damaged)
