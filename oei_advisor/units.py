"""Unit conversions for the edges, where people read feet, knots and nautical miles. Inside,
everything is SI (REP-103); these are the only definitions of the factors."""

import math

FT_TO_M = 0.3048
KT_TO_MPS = 1852.0 / 3600.0
NM_TO_M = 1852.0
HOUR_S = 3600.0
FPM_TO_MPS = FT_TO_M / 60.0


# Text for people: one unit system per line, the aviation one (kt, ft, ft/min); the messages'
# fields stay SI.
def _number(x: float, digits: int = 0) -> str:
    """Grouped and rounded; a value no flight has (NaN, infinite, 1e300) as it is."""
    if not (math.isfinite(x) and abs(x) < 1e7):
        return f"{x:.3g}"
    r = round(x, digits)
    return f"{r if r != 0 else 0.0:,.0f}"          # never "-0"


def kt(speed_mps: float) -> str:
    """A speed in knots, "292 kt"."""
    return f"{_number(speed_mps / KT_TO_MPS)} kt"


def ft(altitude_m: float) -> str:
    """An altitude or a height in feet, "14,650 ft" (to 10 ft)."""
    return f"{_number(altitude_m / FT_TO_M, -1)} ft"


def fpm(rate_mps: float) -> str:
    """A vertical speed in feet per minute, "2,000 ft/min"."""
    return f"{_number(rate_mps / FPM_TO_MPS)} ft/min"
