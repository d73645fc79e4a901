"""Online perf factor: measured over modelled fuel flow, filtered and bounded.

Like the FMC's PERF FACTOR, but estimated in flight instead of typed in. At most one sample per
``min_interval_s`` of input time is used (plenty for a 30 s filter, and it keeps the model
evaluation off the 50 Hz input path). Only steady,
level, wings-level cruise samples update it (a climb, a turn or an acceleration burns fuel the
level-flight model does not predict). A first-order filter with time constant ``tau_s`` in the
input's own time base (so it works in accelerated sim time) smooths it; it stays within
[min_factor, max_factor]. Modes: ``estimate`` (default), ``frozen`` (hold the present value) and
``fixed`` (use ``fixed_value``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

STEADY_VERTICAL_SPEED_MPS = 2.5
STEADY_ROLL_RAD = math.radians(6.0)
STEADY_MACH_RATE_PER_S = 0.002
MODES = ("estimate", "frozen", "fixed")


@dataclass
class PerfFactorEstimator:
    mode: str = "estimate"
    fixed_value: float = 1.0
    tau_s: float = 30.0
    min_interval_s: float = 0.5      # at most one sample per 0.5 s of input time
    min_factor: float = 0.7
    max_factor: float = 1.6
    value: float = 1.0
    samples: int = 0
    last_stamp_s: float = float("nan")
    last_mach: float = float("nan")

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise ValueError(f"perf factor mode {self.mode!r} not in {MODES}")

    def wants(self, stamp_s: float) -> bool:
        """Whether a sample stamped ``stamp_s`` would be looked at (lets the caller skip the
        model evaluation for the ones that would not)."""
        if self.mode != "estimate" or stamp_s == self.last_stamp_s:
            return False
        return not (math.isfinite(self.last_stamp_s) and
                    0 <= stamp_s - self.last_stamp_s < self.min_interval_s)

    @property
    def factor(self) -> float:
        return self.fixed_value if self.mode == "fixed" else self.value

    def steady(self, stamp_s: float, mach: float, vertical_speed_mps: float,
               roll_rad: float) -> bool:
        dt = stamp_s - self.last_stamp_s
        mach_rate = abs(mach - self.last_mach) / dt if dt > 0 else 0.0
        return (abs(vertical_speed_mps) < STEADY_VERTICAL_SPEED_MPS
                and abs(roll_rad) < STEADY_ROLL_RAD and mach_rate < STEADY_MACH_RATE_PER_S)

    def update(self, stamp_s: float, measured_kgps: float, modelled_kgps: float, *,
               mach: float, vertical_speed_mps: float, roll_rad: float) -> bool:
        """Feed one sample (``stamp_s``: the air data's stamp); returns True when it was used.
        A sample with the same stamp as the previous one is a repeat and is ignored."""
        if not self.wants(stamp_s) and self.mode == "estimate":
            return False
        steady = self.steady(stamp_s, mach, vertical_speed_mps, roll_rad)
        dt = stamp_s - self.last_stamp_s if math.isfinite(self.last_stamp_s) else 0.0
        self.last_stamp_s, self.last_mach = stamp_s, mach
        if self.mode != "estimate" or not steady or dt <= 0:
            return False
        if not (math.isfinite(measured_kgps) and math.isfinite(modelled_kgps)) or \
                modelled_kgps <= 0 or measured_kgps <= 0:
            return False
        ratio = min(max(measured_kgps / modelled_kgps, self.min_factor), self.max_factor)
        alpha = 1.0 - math.exp(-dt / self.tau_s)
        self.value += alpha * (ratio - self.value)
        self.value = min(max(self.value, self.min_factor), self.max_factor)
        self.samples += 1
        return True
