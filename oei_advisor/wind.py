"""Wind maths shared by the advisor, the patrol planner and the mission tools: the headwind
component along a heading, and the headwind bucket the caches key on."""

from __future__ import annotations

import math

HEADWIND_BUCKET_MPS = 0.5   # what is solved per headwind is kept per 0.5 m/s (best range moves
                            # by ~0.05 % per m/s: well inside the replay tolerance)


def headwind_mps(east_mps: float, north_mps: float, heading_rad: float) -> float:
    """The wind's component against the aircraft's heading (+ headwind, - tailwind): minus
    the wind (the air's motion, ENU) along the unit heading vector (sin ψ east, cos ψ north;
    ψ true, from north)."""
    return -(east_mps * math.sin(heading_rad) + north_mps * math.cos(heading_rad))


def quantised_headwind_mps(headwind: float) -> float:
    """The headwind as the caches key it (the advisor's analyses, the patrol's legs)."""
    return round(headwind / HEADWIND_BUCKET_MPS) * HEADWIND_BUCKET_MPS
