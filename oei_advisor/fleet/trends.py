"""Per tail, the perf factor across its flights: a straight line fitted against the
cumulative flight hours (numpy's least squares), its drift per 100 flight hours as a fraction
of the first flight's factor, and a flag when that exceeds the threshold."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

DEFAULT_DRIFT_THRESHOLD = 0.02      # 2 % per 100 flight hours


@dataclass(frozen=True)
class TailTrend:
    tail: str
    flights: int
    first_factor: float
    last_factor: float
    drift_per_100_h: float          # fraction of the first flight's factor
    flagged: bool


def tail_trends(rows: list[dict], threshold: float = DEFAULT_DRIFT_THRESHOLD) -> list[TailTrend]:
    """``rows``: monitor_flight's results (OK ones count), grouped by tail, in start order."""
    by_tail: dict[str, list[dict]] = {}
    for r in rows:
        if r.get("verdict") == "OK" and math.isfinite(r.get("perf_factor", math.nan)):
            by_tail.setdefault(r.get("tail") or "(no tail)", []).append(r)
    out = []
    for tail, flights in sorted(by_tail.items()):
        flights.sort(key=lambda r: r["start_s"])
        factors = np.array([r["perf_factor"] for r in flights])
        hours = np.cumsum([0.0] + [r["hours"] for r in flights[:-1]])
        drift = float("nan")
        if len(flights) >= 2 and hours[-1] > 0:
            slope = float(np.polyfit(hours, factors, 1)[0])
            drift = 100.0 * slope / float(factors[0])
        out.append(TailTrend(tail, len(flights), float(factors[0]), float(factors[-1]), drift,
                             bool(math.isfinite(drift) and abs(drift) > threshold)))
    return out
