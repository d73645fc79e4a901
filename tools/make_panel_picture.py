"""The README's picture: oei-demo's live panel drawn from a sample bag's messages (the same
panel function the demo runs), saved as SVG by rich.

    python tools/make_panel_picture.py [--bag DIR] [--at-s 300] [--out FILE.svg]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from rich.console import Console

from oei_advisor.cli.demo import panel
from oei_advisor.ros.bag_messages import topic_series
from oei_advisor.timebase import stamp_to_s

ROOT = Path(__file__).resolve().parents[1]
TOPICS = {"/air_data": "air_data", "/engine_state": "engine_state",
          "/advisor/speed": "advisor/speed", "/advisor/trim": "advisor/trim",
          "/advisor/turn": "advisor/turn"}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--bag", default=str(ROOT / "bags" / "oei_loiter"))
    p.add_argument("--at-s", type=float, default=300.0, help="seconds into the bag")
    p.add_argument("--out", default=str(ROOT / "docs" / "img" / "live_panel.svg"))
    args = p.parse_args(argv)
    series = topic_series(args.bag, {t: t for t in TOPICS})
    t0 = stamp_to_s(series["/air_data"][0].header.stamp)
    latest, end = {}, t0
    for topic, key in TOPICS.items():
        before = [m for m in series[topic] if stamp_to_s(m.header.stamp) <= t0 + args.at_s]
        if before:
            latest[key] = before[-1]
    end = stamp_to_s(series["/air_data"][-1].header.stamp)
    console = Console(record=True, width=120, file=open("/dev/null", "w"))  # noqa: SIM115
    console.print(panel(latest, [t0], end - t0, (12.0, 12.0)))
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    console.save_svg(args.out, title="oei-demo")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
