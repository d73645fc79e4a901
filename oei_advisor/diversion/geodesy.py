"""WGS-84 geodesics, through pyproj's Geod (Karney's algorithm), not a hand-written formula."""

from __future__ import annotations

import math
from functools import cache

from pyproj import Geod


@cache
def _geod() -> Geod:
    return Geod(ellps="WGS84")


def distance_and_course(lat1_deg: float, lon1_deg: float, lat2_deg: float, lon2_deg: float
                        ) -> tuple[float, float]:
    """(geodesic distance m, initial course rad from true north, 0 ... 2π) from 1 to 2."""
    az12, _, dist = _geod().inv(lon1_deg, lat1_deg, lon2_deg, lat2_deg)
    return float(dist), math.radians(az12) % (2.0 * math.pi)


def destination(lat_deg: float, lon_deg: float, course_rad: float, distance_m: float
                ) -> tuple[float, float]:
    """(lat, lon) reached along the geodesic from a point, a course and a distance."""
    lon, lat, _ = _geod().fwd(lon_deg, lat_deg, math.degrees(course_rad), distance_m)
    return float(lat), float(lon)


def track_length_m(lat_deg: list[float], lon_deg: list[float]) -> float:
    """The length of a track along the geodesics between its points, m (Geod.line_length)."""
    return float(_geod().line_length(lon_deg, lat_deg)) if len(lat_deg) > 1 else 0.0
