"""The diversion on a plot, for the report: a local azimuthal equidistant projection centred
on the aircraft (pyproj; no cartopy), in nautical miles: the flown track, the alternates
coloured by verdict, the geodesic track to the best one and the still-air one-engine range
ring, from the last diversion the bag holds."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from pyproj import Geod, Proj

from oei_advisor.diversion.geodesy import destination
from oei_advisor.diversion.geojson import COLOURS, VERDICT_NAMES
from oei_advisor.units import NM_TO_M


def plot_diversion(diversion: Any, track_latlon: np.ndarray, path: str | Path) -> Path | None:
    """``diversion``: a Diversion message (or its fields); ``track_latlon``: (n, 2) degrees.
    None when the diversion has no position to centre on."""
    import matplotlib.pyplot as plt

    lat0, lon0 = float(diversion.latitude_deg), float(diversion.longitude_deg)
    if not (math.isfinite(lat0) and math.isfinite(lon0)):
        return None
    proj = Proj(proj="aeqd", lat_0=lat0, lon_0=lon0, ellps="WGS84")

    def xy(lat, lon) -> tuple[np.ndarray, np.ndarray]:
        x, y = proj(np.asarray(lon, dtype=float), np.asarray(lat, dtype=float))
        return np.asarray(x) / NM_TO_M, np.asarray(y) / NM_TO_M

    fig, ax = plt.subplots(figsize=(7, 7))
    if len(track_latlon):
        ax.plot(*xy(track_latlon[:, 0], track_latlon[:, 1]), color="#1565c0", lw=1,
                label="flown")
    ax.plot(0, 0, marker="^", color="#1565c0", ms=9, ls="", label="aircraft (the plan's start)")
    options = list(diversion.options)
    for o in options:
        x, y = xy(o.latitude_deg, o.longitude_deg)
        ax.plot(x, y, "o", color=COLOURS.get(o.verdict, "#757575"), ms=8)
        minutes = f"{o.time_s / 60:.0f} min" if math.isfinite(o.time_s) else "—"
        ax.annotate(f"{o.icao} {minutes}\n{VERDICT_NAMES.get(o.verdict, '?')}", (x, y),
                    fontsize=7, xytext=(4, 4), textcoords="offset points")
    best = next((o for o in options if o.verdict != 2), None)
    if best is not None:
        pts = Geod(ellps="WGS84").npts(lon0, lat0, best.longitude_deg, best.latitude_deg, 32)
        lons = [lon0, *[p[0] for p in pts], best.longitude_deg]
        lats = [lat0, *[p[1] for p in pts], best.latitude_deg]
        ax.plot(*xy(lats, lons), color=COLOURS[best.verdict], lw=2, label=f"to {best.icao}")
    rng = float(diversion.still_air_range_m)
    if math.isfinite(rng) and rng > 0:
        ring = [destination(lat0, lon0, math.radians(b), rng) for b in range(0, 361, 5)]
        ax.plot(*xy([p[0] for p in ring], [p[1] for p in ring]), "--", color="#1565c0",
                lw=0.8, label=f"still-air one-engine range {rng / NM_TO_M:,.0f} nm")
    if options:            # framed on the alternates (the ring, far out, is clipped)
        xs, ys = xy([o.latitude_deg for o in options], [o.longitude_deg for o in options])
        half = 1.3 * max(float(np.max(np.abs(np.r_[xs, ys]))), 20.0)
        ax.set(xlim=(-half, half), ylim=(-half, half))
    ax.set(xlabel="east (nm)", ylabel="north (nm)", aspect="equal",
           title="diversion: the alternates at the last plan")
    ax.legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return Path(path)
