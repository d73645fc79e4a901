"""The diversion on a map: a GeoJSON FeatureCollection (RFC 7946: [longitude, latitude]
positions, WGS-84) for Foxglove's Map panel: the aircraft, each alternate coloured by its
verdict, the geodesic track to the best one, and the still-air one-engine range ring. The
``style`` properties are the Map panel's (Leaflet path options)."""

from __future__ import annotations

import math
from typing import Any

from pyproj import Geod

from oei_advisor.diversion.geodesy import destination

COLOURS = {0: "#2e7d32", 1: "#f9a825", 2: "#c62828"}         # REACHABLE, MARGINAL, NOT
VERDICT_NAMES = {0: "REACHABLE", 1: "MARGINAL", 2: "NOT REACHABLE"}
RING_STEP_DEG = 5
TRACK_POINTS = 32


def _point(lon: float, lat: float, **props: Any) -> dict:
    return {"type": "Feature", "geometry": {"type": "Point", "coordinates": [lon, lat]},
            "properties": props}


def diversion_geojson(latitude_deg: float, longitude_deg: float, options: list,
                      still_air_range_m: float) -> dict:
    """``options``: anything with the DiversionOption fields, ranked (the first is the best
    reachable one, if any is)."""
    features = [_point(longitude_deg, latitude_deg, name="aircraft",
                       style={"color": "#1565c0"})]
    for o in options:
        features.append(_point(o.longitude_deg, o.latitude_deg, name=o.icao,
                               verdict=VERDICT_NAMES.get(o.verdict, "?"),
                               time_min=round(o.time_s / 60.0, 1) if math.isfinite(o.time_s)
                               else None, reason=o.reason,
                               style={"color": COLOURS.get(o.verdict, "#757575")}))
    best = next((o for o in options if o.verdict != 2), None)
    if best is not None:
        inner = Geod(ellps="WGS84").npts(longitude_deg, latitude_deg, best.longitude_deg,
                                         best.latitude_deg, TRACK_POINTS)
        line = [[longitude_deg, latitude_deg], *[[lo, la] for lo, la in inner],
                [best.longitude_deg, best.latitude_deg]]
        features.append({"type": "Feature", "geometry": {"type": "LineString",
                                                         "coordinates": line},
                         "properties": {"name": f"track to {best.icao}",
                                        "style": {"color": COLOURS[best.verdict], "weight": 3}}})
    if math.isfinite(still_air_range_m) and still_air_range_m > 0:
        ring = []
        for bearing in range(0, 360, RING_STEP_DEG):
            lat, lon = destination(latitude_deg, longitude_deg, math.radians(bearing),
                                   still_air_range_m)
            ring.append([lon, lat])
        ring.append(ring[0])                              # a closed ring (RFC 7946 3.1.6)
        features.append({"type": "Feature", "geometry": {"type": "Polygon",
                                                         "coordinates": [ring]},
                         "properties": {"name": "still-air one-engine range",
                                        "style": {"color": "#1565c0", "weight": 1,
                                                  "fillOpacity": 0.05}}})
    return {"type": "FeatureCollection", "features": features}
