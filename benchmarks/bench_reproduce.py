"""The full reproduction: byte-identical to the committed ``experiments/full-run``, and its
wall time with ``--jobs 2`` against ``--jobs 1`` (issue 20's target: at least 1.8x).

Each round runs ``rdrkit reproduce --out DIR --jobs J`` for J = 2, then 1, in fresh
directories (nothing reused), and records the wall time and the CPU time of the command
and its workers. Every output is compared, byte for byte, with the committed full run's
file of the same name (all but ``timings.json``, which records times), and each round's
``episodes.csv`` (not committed) with the first round's. ``uptime``'s load is printed before
and after each command: on a shared machine the wall-time ratio means little unless both
cores are free, while the CPU times stay comparable.

    python benchmarks/bench_reproduce.py [--rounds K] [--keep DIR]

Its ``RESULT`` lines (``benchmarks/targets.py``): the ratio of the best round against its target,
and whether every output is byte-identical; exit status 1 when an output differs or the ratio
misses its target.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COMMITTED = ROOT / "experiments" / "full-run"
sys.path.insert(0, str(ROOT / "benchmarks"))

import targets  # noqa: E402

NOT_COMPARED = {"timings.json"}


def load() -> str:
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()


def reproduce(out: Path, jobs: int) -> tuple[float, float]:
    """(wall seconds, CPU seconds of the command and its workers) of one full reproduction."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    cmd = [sys.executable, "-m", "rdrkit", "reproduce", "--out", str(out), "--jobs", str(jobs)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, cwd=ROOT)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def differences(out: Path, first: Path | None) -> list[str]:
    """The outputs that are not the committed full run's bytes (or the first round's)."""
    bad = []
    for ref in sorted(p for p in COMMITTED.rglob("*") if p.is_file()):
        rel = ref.relative_to(COMMITTED)
        if rel.name in NOT_COMPARED:
            continue
        mine = out / rel
        if not mine.is_file() or mine.read_bytes() != ref.read_bytes():
            bad.append(f"{rel} (against experiments/full-run)")
    if first is not None:
        for mine in sorted(p for p in first.rglob("*.csv")):
            rel = mine.relative_to(first)
            other = out / rel
            if not other.is_file() or other.read_bytes() != mine.read_bytes():
                bad.append(f"{rel} (against the first round)")
    return bad


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument(
        "--keep",
        type=Path,
        help="write the outputs here and keep them (default: a temporary folder, removed "
        "unless an output differs)",
    )
    args = ap.parse_args()
    base = args.keep or Path(tempfile.mkdtemp(prefix="bench-reproduce-"))
    base.mkdir(parents=True, exist_ok=True)
    print(f"outputs under {base}; {os.cpu_count()} cores")
    first: Path | None = None
    failed = False
    ratios = []
    for k in range(args.rounds):
        walls = {}
        for jobs in (2, 1):
            out = base / f"round{k}-jobs{jobs}"
            print(f"  before: {load()}", flush=True)
            wall, cpu = reproduce(out, jobs)
            walls[jobs] = wall
            bad = differences(out, first)
            first = first or out
            failed |= bool(bad)
            verdict = "byte-identical to experiments/full-run" if not bad else "DIFFERS: " + ", ".join(bad)
            print(f"round {k} --jobs {jobs}: wall {wall:.1f} s, CPU {cpu:.1f} s; {verdict}")
            print(f"  after:  {load()}")
        ratios.append(walls[1] / walls[2])
        print(f"round {k}: --jobs 2 is {ratios[-1]:.2f}x --jobs 1 in wall time (target: >= 1.8x)")
    print(targets.load())
    fast = targets.result(
        "bench_reproduce",
        f"reproduce --jobs 2 / --jobs 1, wall (best of {args.rounds})",
        max(ratios),
        "x",
        1.8,
        True,
    )
    same = targets.line(
        "bench_reproduce",
        "outputs against experiments/full-run",
        "differ" if failed else "byte-identical",
        "byte-identical",
        not failed,
    )
    if args.keep is None and same:  # ~30 MB a command; outputs that differ are kept to be read
        shutil.rmtree(base)
        print(f"(outputs under {base} removed: every one byte-identical)")
    return 0 if same and fast else 1


if __name__ == "__main__":
    sys.exit(main())
