"""Steady flight in a recorded leg: from when a leg's speed and height have settled, so that
only its steady part is compared with the advice (the energy the model does not see would
otherwise be charged to it)."""

from __future__ import annotations

import math

import numpy as np

# A leg's speed has settled once it stays within ±SETTLE_BAND_MPS (2 kt) of its own mean for the
# rest of the leg, and at least SETTLE_MIN_S of the leg are left: only that part is compared.
SETTLE_BAND_MPS = 1.0
SETTLE_MIN_S = 30.0
# ... and neither gaining speed nor height: at 60 t, 36 kN of drag, 0.005 m/s² is 0.8 % of it
# and 0.1 m/s of climb 1.4 %
STEADY_ACCELERATION_MPS2 = 0.005
STEADY_CLIMB_MPS = 0.1
# a turn is flown where |bank| > 10° (the straight legs' one-engine bank is a few degrees)
TURN_BANK_RAD = math.radians(10.0)


def settled_from(t_s: np.ndarray, tas_mps: np.ndarray, altitude_m: np.ndarray | None = None,
                 band_mps: float = SETTLE_BAND_MPS, min_s: float = SETTLE_MIN_S,
                 step_s: float = 1.0) -> float:
    """The earliest time from which the flight is steady to the end of the leg (at least
    ``min_s`` of it): the speed within ±band of its mean, and neither gaining speed nor height
    on average (``STEADY_ACCELERATION_MPS2``, ``STEADY_CLIMB_MPS``: the energy the model does
    not see under about 2 % of the drag, or the burn comparison would charge it to the model).
    NaN if never."""
    if len(t_s) < 2:
        return float("nan")
    hi = np.maximum.accumulate(tas_mps[::-1])[::-1]
    lo = np.minimum.accumulate(tas_mps[::-1])[::-1]
    ok = (hi - lo <= 2.0 * band_mps) & (t_s[-1] - t_s >= min_s)
    # candidate starts a step apart (a fit per sample would cost seconds on a long leg)
    grid = np.searchsorted(t_s, np.arange(t_s[0], t_s[-1], step_s))
    for i in grid[ok[grid]]:
        rest = slice(i, None)
        span = t_s[-1] - t_s[i]
        accel = float(np.polyfit(t_s[rest] - t_s[i], tas_mps[rest], 1)[0])
        climb = (altitude_m[-1] - altitude_m[i]) / span if altitude_m is not None else 0.0
        if abs(accel) <= STEADY_ACCELERATION_MPS2 and abs(climb) <= STEADY_CLIMB_MPS:
            return float(t_s[i])
    return float("nan")
