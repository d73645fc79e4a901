"""Record the sample bags in bags/ from the scenario files, with the project's own tools
(oei-mission: sim bridge + advisor + recorder over DDS), and write bags/README.md.

    python tools/make_bags.py [--rtf 5]
"""

from __future__ import annotations

import argparse
import shutil
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BAGS = {
    "cruise_failure_10kft": "an engine failure in cruise at 10,000 ft, then the advised "
                            "endurance speed flown",
    "driftdown_20kft": "a failure at 20,000 ft that one engine cannot hold: drift-down",
    "oei_loiter": "a deliberate shutdown for loiter: endurance speed, left and right turns, "
                  "objective switched to range",
    "bad_data": "a bad-data segment: NaN Mach, a dropout, a frozen air-data sensor, an "
                "impossible mass, contradictory engine signals, air data stamped 30 s ahead, "
                "a gross mass below the empty mass",
}
PUBLISH_RATE_HZ = 20.0          # keeps each bag under 5 MB


def main() -> int:
    from oei_advisor.bag.reader import read_bag
    from oei_advisor.cli.mission import run_mission

    p = argparse.ArgumentParser()
    p.add_argument("--rtf", type=float, default=5.0)
    args = p.parse_args()
    out = ROOT / "bags"
    out.mkdir(exist_ok=True)
    rows = []
    for name, what in BAGS.items():
        target = out / name
        if target.exists():
            shutil.rmtree(target)
        logs = Path("build") / "bag_logs" / name
        codes = run_mission(ROOT / "scenarios" / f"{name}.yaml", target, args.rtf,
                            bridge_params=[f"publish_rate_hz:={PUBLISH_RATE_HZ}"], log_dir=logs)
        if any(codes.values()):
            print(f"make_bags: {name}: exit codes {codes}; logs in {logs}", file=sys.stderr)
            return 1
        bag = read_bag(target)
        size = sum(f.stat().st_size for f in target.iterdir())
        counts = Counter(m.topic for m in bag.messages)
        rows.append((name, what, bag.duration_s, size, counts,
                     {t: c.type_name for t, c in bag.channels.items()}))
        print(f"{name}: {len(bag.messages)} messages, {bag.duration_s:.0f} s, {size / 1e6:.2f} MB")
    lines = ["# Sample bags", "",
             "Recorded by `make bags` (tools/make_bags.py) from the scenario files in "
             "`scenarios/`: the JSBSim sim bridge, the advisor and the recorder as separate "
             f"ROS 2 processes, sim time at {args.rtf:g}x, inputs at {PUBLISH_RATE_HZ:g} Hz. "
             "Each is a rosbag2 directory (metadata.yaml + MCAP): `ros2 bag info bags/NAME`, "
             "Foxglove (open the .mcap), `rosbags`, `oei-bag info bags/NAME`.", ""]
    for name, what, duration, size, counts, types in rows:
        lines += [f"## {name}", "", f"{what}. Duration {duration:.0f} s, {size / 1e6:.2f} MB.",
                  "", "| topic | type | messages |", "| --- | --- | --- |"]
        lines += [f"| `{t}` | `{types[t]}` | {counts[t]} |" for t in sorted(counts)]
        lines.append("")
    (out / "README.md").write_text("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
