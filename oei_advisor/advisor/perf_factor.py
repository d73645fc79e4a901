"""Online perf factor: measured over modelled fuel flow, robust, filtered and bounded.

Like the FMC's PERF FACTOR, but estimated in flight instead of typed in. No one sample can move
it:

- only inputs that passed every validity rule reach it (the core's job);
- at most one sample per ``min_interval_s`` of input time is looked at;
- a gap longer than ``max_gap_s`` (or a stamp that does not advance) restarts the filter's
  clock and its window, never its value, so a far-past stamp cannot make one ratio count whole;
- the ratios of the last ``window_samples`` samples are kept and the filter follows their
  MEDIAN: a glitch is outvoted, and a new level must hold for more than half the window
  (≥ 2.5 s of input time at the defaults) before the factor moves toward it;
- the window must be steady: wings within ±6° of level, every sample within
  ``STEADY_VERTICAL_SPEED_MPS`` (100 ft/min) of level flight, the thrust the level-flight model
  does not see (acceleration m·dV/dt and climb W·Vz/V, averaged over the window) under
  ``STEADY_EXCESS_THRUST_FRACTION`` of the modelled drag, and the measured fuel flow itself
  steady, its spread over the window under ``STEADY_FUEL_FLOW_SPREAD`` of its median: a thrust
  change shows in the fuel flow seconds before it shows in the speed (the engine spools up
  first), so a window that has just begun to accelerate still looks steady to the kinematics.

Why 3 %: the level-flight model meets the flight manual's rows to within about ±3 % (README,
validation), so a sample burning more than that for acceleration or climb would bias the factor
by more than the model's own error. The old test (|dM/dt| < 0.002 /s) let a full-thrust
acceleration of 0.6 m/s² through: about 100 % extra thrust at 60 t.

A first-order filter with time constant ``tau_s`` in the input's own time base (so it works in
accelerated sim time) smooths the median; the factor stays within [min_factor, max_factor].
Modes: ``estimate`` (default), ``frozen`` (hold the present value) and ``fixed`` (use
``fixed_value``).
"""

from __future__ import annotations

import math
import statistics
from collections import deque
from dataclasses import dataclass, field

from oei_advisor.perf.atmosphere import G0_MPS2

STEADY_ROLL_RAD = math.radians(6.0)
STEADY_EXCESS_THRUST_FRACTION = 0.03
# steady cruise holds its fuel flow within a few tenths of a percent over seconds (the sim's at
# 10 kft: ±0.3 % over 4 s); 3 %, the model's own agreement, is the bound
STEADY_FUEL_FLOW_SPREAD = 0.03
# the level-flight model is for level flight: 100 ft/min (the usual level-flight tolerance). The
# window-averaged energy test alone is fooled by a dive-and-pull-up, whose climb and
# acceleration terms cancel in the average while the engine runs at full thrust.
STEADY_VERTICAL_SPEED_MPS = 0.508
MODES = ("estimate", "frozen", "fixed")


@dataclass(frozen=True)
class FuelSample:
    """One look at the fuel flow, with what is needed to judge whether it was steady."""

    stamp_s: float
    measured_kgps: float
    modelled_kgps: float
    tas_mps: float
    vertical_speed_mps: float
    roll_rad: float
    mass_kg: float
    modelled_drag_n: float


@dataclass
class PerfFactorEstimator:
    mode: str = "estimate"
    fixed_value: float = 1.0
    tau_s: float = 30.0
    min_interval_s: float = 0.5      # at most one sample per 0.5 s of input time
    max_gap_s: float = 5.0           # a longer gap restarts the clock and the window
    window_samples: int = 9          # the median's window (≈ 4 s at the defaults)
    min_factor: float = 0.7
    max_factor: float = 1.6
    value: float = 1.0
    samples: int = 0
    last_stamp_s: float = float("nan")
    rejected: int = 0                # samples looked at but not used (unsteady, bad numbers)
    _window: deque[FuelSample] = field(default_factory=deque, repr=False)

    def __post_init__(self) -> None:
        self.configure(self.mode, self.fixed_value, self.tau_s)

    def configure(self, mode: str, fixed_value: float, tau_s: float) -> None:
        """Change the mode, the fixed value and the time constant (the value is kept)."""
        if mode not in MODES:
            raise ValueError(f"perf factor mode {mode!r} not in {MODES}")
        if not (math.isfinite(tau_s) and tau_s > 0):
            raise ValueError(f"perf factor time constant must be positive, not {tau_s}")
        if not (math.isfinite(fixed_value) and self.min_factor <= fixed_value <= self.max_factor):
            raise ValueError(f"perf factor {fixed_value} is outside "
                             f"[{self.min_factor}, {self.max_factor}]")
        self.mode, self.fixed_value, self.tau_s = mode, fixed_value, tau_s

    def wants(self, stamp_s: float) -> bool:
        """Whether a sample stamped ``stamp_s`` would be looked at (lets the caller skip the
        model evaluation for the ones that would not)."""
        if self.mode != "estimate" or not math.isfinite(stamp_s) or stamp_s == self.last_stamp_s:
            return False
        return not (math.isfinite(self.last_stamp_s) and
                    0 <= stamp_s - self.last_stamp_s < self.min_interval_s)

    @property
    def factor(self) -> float:
        return self.fixed_value if self.mode == "fixed" else self.value

    def _restart(self, stamp_s: float) -> None:
        self._window.clear()
        self.last_stamp_s = stamp_s

    def excess_thrust_fraction(self) -> float:
        """Unmodelled thrust over modelled drag, averaged over the window (0 if too short)."""
        if len(self._window) < 2:
            return 0.0
        first, last = self._window[0], self._window[-1]
        dt = last.stamp_s - first.stamp_s
        accel = (last.tas_mps - first.tas_mps) / dt if dt > 0 else 0.0
        n = len(self._window)
        fractions = []
        for s in self._window:
            climb = s.mass_kg * G0_MPS2 * s.vertical_speed_mps / s.tas_mps
            fractions.append((s.mass_kg * accel + climb) / s.modelled_drag_n)
        return sum(fractions) / n

    def fuel_flow_spread(self) -> float:
        """(max - min)/median of the measured fuel flow over the window."""
        flows = [s.measured_kgps for s in self._window]
        return (max(flows) - min(flows)) / statistics.median(flows) if flows else 0.0

    def steady(self) -> bool:
        return (all(abs(s.roll_rad) < STEADY_ROLL_RAD and
                    abs(s.vertical_speed_mps) <= STEADY_VERTICAL_SPEED_MPS for s in self._window)
                and abs(self.excess_thrust_fraction()) < STEADY_EXCESS_THRUST_FRACTION
                and self.fuel_flow_spread() < STEADY_FUEL_FLOW_SPREAD)

    def update(self, sample: FuelSample) -> bool:
        """Look at one sample (``stamp_s``: the air data's stamp); returns True when the
        factor was updated from the window."""
        if not self.wants(sample.stamp_s):
            return False
        numbers = (sample.measured_kgps, sample.modelled_kgps, sample.tas_mps,
                   sample.modelled_drag_n, sample.mass_kg)
        if not all(math.isfinite(x) and x > 0 for x in numbers) or \
                not math.isfinite(sample.vertical_speed_mps + sample.roll_rad):
            self.rejected += 1
            return False
        dt = sample.stamp_s - self.last_stamp_s
        if not math.isfinite(self.last_stamp_s) or not 0 < dt <= self.max_gap_s:
            self._restart(sample.stamp_s)
            self._window.append(sample)
            return False
        self.last_stamp_s = sample.stamp_s
        self._window.append(sample)
        while len(self._window) > self.window_samples:
            self._window.popleft()
        if len(self._window) < self.window_samples or not self.steady():
            self.rejected += 1
            return False
        ratios = [min(max(s.measured_kgps / s.modelled_kgps, self.min_factor), self.max_factor)
                  for s in self._window]
        target = statistics.median(ratios)
        alpha = 1.0 - math.exp(-dt / self.tau_s)
        self.value += alpha * (target - self.value)
        self.value = min(max(self.value, self.min_factor), self.max_factor)
        self.samples += 1
        return True
