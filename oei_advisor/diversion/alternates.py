"""The alternates: ICAO codes looked up in the ``airportsdata`` package (OurAirports-derived:
position WGS-84 degrees, elevation in feet, converted here), with an optional minimum fuel at
arrival each; from a list or from a YAML file (``config/alternates.yaml``)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import yaml

from oei_advisor.units import FT_TO_M


class AlternateError(ValueError):
    """An alternate that cannot be used, named (an unknown code, a bad file)."""


@dataclass(frozen=True)
class Alternate:
    icao: str
    name: str
    latitude_deg: float
    longitude_deg: float
    elevation_m: float
    min_fuel_at_arrival_kg: float = 0.0    # on top of the aircraft's reserve: the larger counts


@cache
def _airports() -> dict:
    import airportsdata

    return airportsdata.load("ICAO")


def lookup(icao: str, min_fuel_at_arrival_kg: float = 0.0) -> Alternate:
    code = str(icao).strip().upper()
    row = _airports().get(code)
    if row is None:
        raise AlternateError(f"alternate {icao!r}: not an ICAO code airportsdata knows")
    if not (math.isfinite(min_fuel_at_arrival_kg) and min_fuel_at_arrival_kg >= 0):
        raise AlternateError(f"alternate {code}: minimum fuel at arrival "
                             f"{min_fuel_at_arrival_kg} kg is not a mass")
    return Alternate(code, row["name"], float(row["lat"]), float(row["lon"]),
                     float(row["elevation"]) * FT_TO_M, float(min_fuel_at_arrival_kg))


def load_alternates(codes: list[str] | tuple[str, ...]) -> list[Alternate]:
    """The alternates by code, in the order given; every unknown code named at once."""
    unknown = [c for c in codes if str(c).strip().upper() not in _airports()]
    if unknown:
        raise AlternateError(f"unknown alternate(s): {', '.join(map(str, unknown))} (not ICAO "
                             f"codes airportsdata knows)")
    return [lookup(c) for c in codes]


def alternates_from_yaml(path: str | Path) -> list[Alternate]:
    """``alternates: [{icao: YSSY, min_fuel_at_arrival_kg: 1500}, YWLM, ...]``."""
    try:
        data = yaml.safe_load(Path(path).read_text())
        entries = data["alternates"]
    except (OSError, yaml.YAMLError, KeyError, TypeError) as exc:
        raise AlternateError(f"{path}: not an alternates file ({type(exc).__name__})") from exc
    out = []
    for entry in entries:
        if isinstance(entry, str):
            out.append(lookup(entry))
        elif isinstance(entry, dict) and "icao" in entry:
            out.append(lookup(entry["icao"], float(entry.get("min_fuel_at_arrival_kg", 0.0))))
        else:
            raise AlternateError(f"{path}: {entry!r} is not an alternate (a code, or a mapping "
                                 f"with icao)")
    return out
