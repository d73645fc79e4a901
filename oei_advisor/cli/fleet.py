"""oei-fleet: a fleet's bags through the advisor core on Dask, one task per bag.

    oei-fleet replay BAGS... --check [-o DIR] [--workers N | --scheduler tcp://HOST:8786]

A BAGS path is a bag (a rosbag2 directory, or an .mcap file) or a directory of bags. An
embedded LocalCluster listens on 127.0.0.1 only, its dashboard off unless --dashboard (then on
127.0.0.1:8787). A bag that cannot be read is that flight's ERROR; a worker lost mid-run
leaves its bags LOST (run again to finish them). Exit 1 when a bag fails (named), 2 when the
engine cannot be had.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from oei_advisor.fleet.cluster import FleetError, open_client
from oei_advisor.fleet.flight_tasks import replay_flight


def _is_bag_dir(p: Path) -> bool:
    return p.is_dir() and (p / "metadata.yaml").exists()


def bag_paths(paths: list[str]) -> list[str]:
    """Every bag the paths name, in name order: a bag directory (metadata.yaml), an .mcap
    file, or a directory of them (each .mcap file and each directory with .mcap files in it)."""
    out: list[str] = []
    for p in map(Path, paths):
        if p.is_file() or _is_bag_dir(p) or not p.exists():
            out.append(str(p))           # missing: its task says so
            continue
        out += sorted(str(c) for c in p.iterdir()
                      if c.suffix == ".mcap" or (c.is_dir() and any(c.glob("*.mcap"))))
    return out


def run_tasks(client, fn, paths: list[str]) -> list[dict]:
    """One task per bag, with a progress bar; a lost task is that bag's LOST result."""
    from dask.distributed import as_completed
    from rich.progress import Progress

    futures = {client.submit(fn, p, pure=False, retries=0): p for p in paths}
    results: dict[str, dict] = {}
    with Progress(transient=True) as bar:
        task = bar.add_task("flights", total=len(futures))
        for future in as_completed(futures):
            path = futures[future]
            try:
                results[path] = future.result()
            except Exception as exc:        # KilledWorker, CancelledError: the worker died
                results[path] = {"path": path, "flight": Path(path).name, "verdict": "LOST",
                                 "reason": f"{type(exc).__name__}: {exc}"[:300]}
            bar.advance(task)
    return [results[p] for p in paths]


def write_results(rows: list[dict], out_dir: Path, title: str) -> None:
    """results.parquet (pyarrow) and summary.md in ``out_dir``."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    out_dir.mkdir(parents=True, exist_ok=True)
    columns = sorted({k for r in rows for k in r})
    pq.write_table(pa.table({c: [r.get(c) for r in rows] for c in columns}),
                   out_dir / "results.parquet")
    lines = [f"# {title}", "", "| flight | verdict | compared | differences | reason |",
             "| --- | --- | --- | --- | --- |"]
    lines += [f"| {r['flight']} | {r['verdict']} | {r.get('compared', '')} | "
              f"{r.get('differences', '')} | {r.get('reason', '')} |" for r in rows]
    (out_dir / "summary.md").write_text("\n".join(lines) + "\n")


def cmd_replay(args: argparse.Namespace) -> int:
    paths = bag_paths(args.bags)
    client = open_client(args.scheduler, args.workers, args.dashboard)
    try:
        rows = run_tasks(client, replay_flight, paths)
    finally:
        cluster = None if args.scheduler else client.cluster
        client.close()
        if cluster is not None:
            cluster.close()
    for r in rows:
        why = f"; {r['reason']}" if r.get("reason") else ""
        print(f"{r['verdict']:5} {r['flight']}: {r.get('compared', 0)} compared, "
              f"{r.get('differences', 0)} difference(s){why}")
    if args.out:
        write_results(rows, Path(args.out), "Fleet replay")
    bad = [r["flight"] for r in rows if r["verdict"] != "PASS"]
    print(f"oei-fleet: {len(rows) - len(bad)} of {len(rows)} flights PASS" +
          (f"; not: {', '.join(bad)}" if bad else ""))
    return 1 if bad and args.check else 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="oei-fleet", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="\n\n".join(__doc__.split("\n\n")[1:]))
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("replay", help="replay every bag through the core; --check: verdicts")
    s.add_argument("bags", nargs="+", help="bags, or directories of bags")
    s.add_argument("--check", action="store_true", help="exit 1 if a bag does not PASS")
    s.add_argument("-o", "--out", default="", help="write results.parquet and summary.md here")
    s.add_argument("--workers", type=int, default=0,
                   help="the embedded cluster's worker processes (default: the cores)")
    s.add_argument("--scheduler", default="", help="an existing scheduler, tcp://HOST:PORT")
    s.add_argument("--dashboard", action="store_true",
                   help="the embedded cluster's dashboard, on 127.0.0.1:8787")
    s.set_defaults(func=cmd_replay)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if getattr(args, "workers", 0) < 0:
        print("oei-fleet: --workers must be >= 0", file=sys.stderr)
        return 2
    try:
        return args.func(args)
    except FleetError as exc:
        print(f"oei-fleet: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
