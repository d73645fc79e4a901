"""oei-bag: look at, check, recover and replay MCAP bags.

    oei-bag info BAG
    oei-bag check BAG            every complete chunk, and where a damaged file stops
    oei-bag recover BAG OUT      rewrite what is readable into a clean bag
    oei-bag replay BAG --check   inputs through the advisor core, compared with the recording
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter

from oei_advisor.bag.reader import BagError, read_bag
from oei_advisor.bag.writer import BagWriter


def cmd_info(args: argparse.Namespace) -> int:
    bag = read_bag(args.bag)
    counts = Counter(m.topic for m in bag.messages)
    print(f"bag: {args.bag}  files: {len(bag.files)}  messages: {len(bag.messages)}  "
          f"duration: {bag.duration_s:.1f} s  intact: {'yes' if bag.intact else 'NO'}")
    for topic, info in sorted(bag.channels.items()):
        qos = info.qos[0] if info.qos else None
        q = f"{qos.reliability}/{qos.durability}" if qos else "?"
        print(f"  {topic:28} {info.type_name:40} {counts[topic]:7d} msgs  {q}")
    return 0


def cmd_check(args: argparse.Namespace) -> int:
    bag = read_bag(args.bag)
    for f in bag.files:
        state = "complete" if f.complete and not f.error else f"DAMAGED ({f.error})"
        print(f"{f.path}: {f.chunks} complete chunk(s), {f.messages} message(s) readable, "
              f"{state}")
    print(f"total: {len(bag.messages)} readable message(s); "
          f"{'intact' if bag.intact else 'needs recover'}")
    return 0 if bag.intact else 1


def cmd_recover(args: argparse.Namespace) -> int:
    bag = read_bag(args.bag)
    with BagWriter(args.out) as out:
        for topic, info in bag.channels.items():
            out.add_topic(topic, info.type_name, info.qos)
        for m in bag.messages:
            out.write(m.topic, m.data, m.log_time_ns, m.publish_time_ns)
    print(f"recovered {len(bag.messages)} message(s) on {len(bag.channels)} topic(s) into "
          f"{args.out}")
    return 0


def cmd_replay(args: argparse.Namespace) -> int:
    from oei_advisor.bag.replay import replay

    bag = read_bag(args.bag, strict=True)
    result = replay(bag, variant=args.model)
    if args.out:
        with open(args.out, "w") as f:
            f.write("\n".join(result.lines) + "\n")
    else:
        sys.stdout.write("\n".join(result.lines) + ("\n" if result.lines else ""))
    if not args.check:
        return 0
    for d in result.differences[:50]:
        print(f"DIFF {d}", file=sys.stderr)
    print(f"replay: compared {result.compared} advisories ({result.skipped} skipped: made "
          f"from inputs before the recording began), {len(result.differences)} difference(s) "
          f"beyond tolerance", file=sys.stderr)
    return 0 if result.ok else 1


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="oei-bag", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("info")
    s.add_argument("bag")
    s.set_defaults(func=cmd_info)
    s = sub.add_parser("check")
    s.add_argument("bag")
    s.set_defaults(func=cmd_check)
    s = sub.add_parser("recover")
    s.add_argument("bag")
    s.add_argument("out")
    s.set_defaults(func=cmd_recover)
    s = sub.add_parser("replay")
    s.add_argument("bag")
    s.add_argument("--check", action="store_true", help="compare with the recorded advisories")
    s.add_argument("--out", default=None, help="write the replayed advisories here (JSON lines)")
    s.add_argument("--model", default="corrected", choices=("corrected", "thesis"))
    s.set_defaults(func=cmd_replay)
    args = p.parse_args(argv)
    try:
        return int(args.func(args))
    except (BagError, FileExistsError, OSError) as exc:
        print(f"oei-bag: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
