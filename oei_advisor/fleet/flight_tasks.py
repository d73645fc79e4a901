"""What one Dask task does with one bag: replay it through the advisor core and say whether it
agrees with what the node published. A plain function of a path (it runs in a worker
process); every failure is the bag's own result, with the reason, never an exception."""

from __future__ import annotations

import itertools
import time
from pathlib import Path


def replay_flight(path: str) -> dict:
    """{path, verdict PASS / FAIL / ERROR, compared, skipped, differences, reason, seconds}."""
    t0 = time.perf_counter()
    out = {"path": str(path), "flight": Path(path).name, "verdict": "ERROR", "compared": 0,
           "skipped": 0, "differences": 0, "reason": "", "seconds": 0.0}
    try:
        from oei_advisor.bag.reader import read_bag
        from oei_advisor.ros.replay import replay

        bag = read_bag(path, strict=True)
        result = replay(bag)
        out.update(compared=result.compared, skipped=result.skipped,
                   differences=len(result.differences),
                   verdict="PASS" if result.ok else "FAIL",
                   reason="" if result.ok else (str(result.differences[0]) if
                                                result.differences else
                                                "no advisory to compare"))
    except Exception as exc:       # a damaged, empty or foreign file: this flight's error
        out["reason"] = f"{type(exc).__name__}: {exc}"
    out["seconds"] = time.perf_counter() - t0
    return out


STEADY_FRACTION = 0.5       # the perf factor settles: its median over the flight's second half


def monitor_flight(path: str) -> dict:
    """One flight's figures for performance monitoring, from its inputs through the advisor
    core (the recorded advisories are not used: a changed core or a rescaled input is seen):
    the perf factor's settled value (median over the steady advisories of the flight's second
    half) and its spread, the one-engine changes, the advised against the flown speed, the
    tail and the start (metadata), the flight hours."""
    import numpy as np
    import yaml

    t0 = time.perf_counter()
    out = {"path": str(path), "flight": Path(path).name, "verdict": "ERROR", "reason": "",
           "tail": "", "start_s": float("nan"), "hours": 0.0, "perf_factor": float("nan"),
           "perf_factor_spread": float("nan"), "engine_changes": 0,
           "advised_minus_flown_tas_mps": float("nan"), "seconds": 0.0}
    try:
        from oei_advisor_msgs.msg import AirData, EngineState

        from oei_advisor.advisor.config import AdvisorConfig
        from oei_advisor.ros.bag_messages import topic_series
        from oei_advisor.ros.mission_loader import offline_advisories
        from oei_advisor.timebase import stamp_to_s

        meta = Path(path) / "metadata.yaml"
        if meta.is_file():
            info = yaml.safe_load(meta.read_text())["rosbag2_bagfile_information"]
            out["tail"] = str(info.get("custom_data", {}).get("tail", ""))
        s = topic_series(path, {"/air_data": AirData, "/engine_state": EngineState})
        air, eng = s["/air_data"], s["/engine_state"]
        if not air or not eng:
            raise ValueError("no air_data / engine_state")
        stamps = [stamp_to_s(a.header.stamp) for a in air]
        out["start_s"], out["hours"] = stamps[0], (stamps[-1] - stamps[0]) / 3600.0
        speed, _, _ = offline_advisories(air, eng, config=AdvisorConfig())
        half = speed[int(STEADY_FRACTION * len(speed)):]
        steady = [m for m in half if m.status.validity == 0]
        if not steady:
            raise ValueError("no VALID advisory in the flight's second half")
        pf = np.array([m.perf_factor for m in steady])
        out["perf_factor"] = float(np.median(pf))
        out["perf_factor_spread"] = float(np.percentile(pf, 75) - np.percentile(pf, 25))
        counts = [m.operative_engine_count for m in speed]
        out["engine_changes"] = int(sum(a != b for a, b in itertools.pairwise(counts)))
        flown = np.interp([stamp_to_s(m.header.stamp) for m in steady], stamps,
                          [a.true_airspeed_mps for a in air])
        out["advised_minus_flown_tas_mps"] = float(np.median(
            np.array([m.target_tas_mps for m in steady]) - flown))
        out["verdict"] = "OK"
    except Exception as exc:       # a damaged, empty or foreign file: this flight's error
        out["reason"] = f"{type(exc).__name__}: {exc}"
    out["seconds"] = time.perf_counter() - t0
    return out
