"""``rdrkit fit`` of a ``@kind multiple`` tree on 400 Taxi states: today's form against d6d271b's.

The input is ``tests/authoring/data/fit_multiple/taxi400.csv`` (400 Taxi states, each with the
set of its optimal actions), fitted from an empty ``@kind multiple`` file as ``rdrkit fit NEW
--env Taxi-v3 --kind multiple --cases taxi400.csv`` does. The form of d6d271b
(``fit_multiple_before.py``: each candidate added twice, every neighbour and every
cornerstone classified again for each candidate) took about 24 s. Both forms run in this
process, alternately, after a check that they build the same tree; the figure is the ratio of
their best times, with the load (``os.getloadavg()``) on each ``RESULT`` line.

    python benchmarks/bench_fit_multiple.py [--rows 400] [--rounds 3]
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import targets
from fit_multiple_before import fit_multiple_before

from rdrkit.authoring.cases import read_cases
from rdrkit.authoring.fit_multiple import fit_multiple
from rdrkit.authoring.schema import schema_of
from rdrkit.kb import KnowledgeBase
from rdrkit.syntax import format_checked

CASES = (
    Path(__file__).resolve().parent.parent / "tests" / "authoring" / "data" / "fit_multiple" / "taxi400.csv"
)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=400, help="the first ROWS states of the file (default 400)")
    ap.add_argument("--rounds", type=int, default=3, help="timed runs of each form (default 3)")
    args = ap.parse_args()
    schema = schema_of(None, "Taxi-v3")
    kb = KnowledgeBase(header=replace(schema.header, kind="multiple"), source="taxi.rdr")
    cases = read_cases(str(CASES), schema.features, schema.conclusions)[: args.rows]
    print(f"fit @kind multiple, {len(cases)} Taxi states; {targets.load()}")

    def now():
        return fit_multiple(kb, cases, features=schema.features)

    def before():
        return fit_multiple_before(kb, cases, features=schema.features)

    times: dict[str, list[float]] = {"now": [], "before": []}
    trees = {}
    for _ in range(args.rounds):
        for name, run in (("now", now), ("before", before)):
            t = time.perf_counter()
            report = run()
            times[name].append(time.perf_counter() - t)
            trees[name] = format_checked(report.kb)
        if trees["now"] != trees["before"]:
            print("the two forms built different trees", file=sys.stderr)
            return 1
    best_now, best_before = min(times["now"]), min(times["before"])
    print(f"  rules {report.added}, right {report.correct}/{report.total}: the same tree from both forms")
    print(f"  today {best_now:.2f} s, d6d271b {best_before:.2f} s (best of {args.rounds})")
    targets.result(
        "bench_fit_multiple", f"fit of {len(cases)} Taxi states, today", best_now, " s", 8.0, False
    )
    ok = targets.result(
        "bench_fit_multiple", "d6d271b's time / today's", best_before / best_now, "x", 3.0, True
    )
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
