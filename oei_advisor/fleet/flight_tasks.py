"""What one Dask task does with one bag: replay it through the advisor core and say whether it
agrees with what the node published. A plain function of a path (it runs in a worker
process); every failure is the bag's own result, with the reason, never an exception."""

from __future__ import annotations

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
