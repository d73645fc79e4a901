"""Mutation testing: apply each mutation of tools/mutations.yaml in turn, run the tests that
must catch it, and print the survivors (a verdict that cannot fail).

    python tools/mutants.py [--only ID ...] [--list] [--check]

Each mutation edits one file of the working tree (its ``find`` text, which must occur exactly
once, becomes ``replace``), runs ``pytest -x -q`` on its tests, and restores the file whatever
happens (also on Ctrl-C). ``--check`` only verifies that every ``find`` occurs once. Exit 0
when no mutation survives, 1 otherwise. Not part of ``make test`` (``make mutants``).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
LIST = ROOT / "tools" / "mutations.yaml"
TIMEOUT_S = 900


def load() -> list[dict]:
    data = yaml.safe_load(LIST.read_text())
    ids = [m["id"] for m in data]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup:
        raise SystemExit(f"mutants: duplicate ids {sorted(dup)}")
    return data


def problem(m: dict) -> str:
    path = ROOT / m["file"]
    if not path.exists():
        return f"{m['file']} does not exist"
    n = path.read_text().count(m["find"])
    if n != 1:
        return f"its find text occurs {n} times in {m['file']} (expected once)"
    missing = [t for t in m["tests"] if not (ROOT / t.split("::")[0]).exists()]
    return f"tests not found: {missing}" if missing else ""


def run(m: dict) -> tuple[bool, float, str]:
    """(killed, seconds, the last line pytest printed)."""
    path = ROOT / m["file"]
    original = path.read_text()
    path.write_text(original.replace(m["find"], m["replace"], 1))
    start = time.monotonic()
    try:
        proc = subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
                               *m["tests"]], cwd=ROOT, capture_output=True, text=True,
                              timeout=TIMEOUT_S)
        lines = (proc.stdout.strip().splitlines() or [""])
        return proc.returncode != 0, time.monotonic() - start, lines[-1]
    except subprocess.TimeoutExpired:
        return True, time.monotonic() - start, f"timed out after {TIMEOUT_S} s (a hang: killed)"
    finally:
        path.write_text(original)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="+", metavar="ID", help="run these mutations only")
    ap.add_argument("--list", action="store_true", help="list the mutations and stop")
    ap.add_argument("--check", action="store_true", help="check the list applies, run nothing")
    args = ap.parse_args()
    mutations = load()
    if args.only:
        unknown = set(args.only) - {m["id"] for m in mutations}
        if unknown:
            print(f"mutants: unknown ids {sorted(unknown)}", file=sys.stderr)
            return 2
        mutations = [m for m in mutations if m["id"] in args.only]
    if args.list:
        for m in mutations:
            print(f"{m['id']:34s} {m['file']}: {m['why']}")
        return 0
    bad = [(m["id"], p) for m in mutations if (p := problem(m))]
    for mid, p in bad:
        print(f"mutants: {mid}: {p}", file=sys.stderr)
    if bad:
        return 2
    if args.check:
        print(f"mutants: {len(mutations)} mutations apply")
        return 0
    survivors = []
    for m in mutations:
        killed, seconds, last = run(m)
        print(f"{'killed  ' if killed else 'SURVIVED'} {m['id']:34s} {seconds:6.1f} s  {last}",
              flush=True)
        if not killed:
            survivors.append(m["id"])
    print(f"mutants: {len(mutations)} mutations, {len(mutations) - len(survivors)} killed, "
          f"{len(survivors)} survived" + (f": {', '.join(survivors)}" if survivors else ""))
    return 1 if survivors else 0


if __name__ == "__main__":
    raise SystemExit(main())
