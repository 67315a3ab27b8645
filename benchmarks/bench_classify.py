"""How fast classification is (``rdrkit.classifier``): compiled single cases against
hand-written if/else for the same trees, and NumPy batches (each row's classification node
and every rule's evaluated/fired counts) against the single-case loop, all in the same run.

    python benchmarks/bench_classify.py [--quick]

Targets (issue 2): single-case classification within 2x of a hand-written ``if``/``else``
function for the same tree; batch classification >= 5M cases/s for a depth-15 tree. Issue 20:
the public ``rdrkit.engine.classify`` on a paper-sized tree <= 4 us a case (12.8 us in 0.2,
on a quiet machine); it is timed interleaved with 0.2's code (``classify_before.py``), and
the trace, which it now builds when read, is timed apart (``classify(...).trace``). Issue 20's
target ends as one ``RESULT`` line a tree (``benchmarks/targets.py``: figure, target, met or
not, load); exit status 1 when one is not met.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import classify_before  # noqa: E402
import numpy as np  # noqa: E402
import targets  # noqa: E402
from make_big_kb import build  # noqa: E402

from rdrkit.classifier import BatchClassifier, compile_kb  # noqa: E402
from rdrkit.engine import classify  # noqa: E402
from rdrkit.envs.schemas import SENSOR_NAMES  # noqa: E402
from rdrkit.syntax import bundled_kb  # noqa: E402


# Hand-written equivalents of the paper's trees, testing what the tree tests, in its order.
def mc_full_by_hand(case):
    if case["velocity"] > 0:
        return "GO RIGHT"
    if case["velocity"] <= 0:
        return "GO LEFT"
    return "EXPLORE"


def mc_half_by_hand(case):
    if case["position"] < -0.53:
        if case["velocity"] >= 0:
            return "GO RIGHT"
        if case["velocity"] < 0:
            return "GO LEFT"
        return "GO RIGHT"
    return "EXPLORE"


def mc_quarter_by_hand(case):
    if case["position"] < -0.53 and case["position"] > -0.86:
        if case["velocity"] >= 0:
            return "GO RIGHT"
        if case["velocity"] < 0:
            return "GO LEFT"
        return "GO RIGHT"
    return "EXPLORE"


def sc_avoid_by_hand(case):
    if case["right"] or case["right-front-close"]:
        return "TURN LEFT"
    if case["left"] or case["left-front-close"]:
        return "TURN RIGHT"
    return "EXPLORE"


SC = list(SENSOR_NAMES)


def _cases(name: str, n: int, rng) -> list[dict]:
    if name == "sc_avoid":
        bits = rng.integers(0, 2, size=(n, 8)).astype(bool)
        return [dict(zip(SC, map(bool, row), strict=False), velocity=2.0) for row in bits]
    pos, vel = rng.uniform(-1.2, 0.6, n), rng.uniform(-0.07, 0.07, n)
    return [{"position": float(p), "velocity": float(v)} for p, v in zip(pos, vel, strict=False)]


def _per_call(fn, cases, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        for c in cases:
            fn(c)
        best = min(best, time.perf_counter() - start)
    return best / len(cases)


def _interleaved(fns, cases, repeat: int) -> list[float]:
    """Best time per call of each function, the runs interleaved so a busy moment of the
    (shared) machine does not fall on one side only."""
    best = [float("inf")] * len(fns)
    for _ in range(repeat):
        for i, fn in enumerate(fns):
            best[i] = min(best[i], _per_call(fn, cases, 1))
    return best


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(0)
    n_single = 20_000 if args.quick else 100_000
    repeat = 3 if args.quick else 7
    print("single case (best of runs; ns per case):")
    engine_rows = []
    for name, hand in [
        ("mc_full", mc_full_by_hand),
        ("mc_half", mc_half_by_hand),
        ("mc_quarter", mc_quarter_by_hand),
        ("sc_avoid", sc_avoid_by_hand),
    ]:
        kb = bundled_kb(name)
        compiled = compile_kb(kb)
        cases = _cases(name, n_single, rng)
        assert all(compiled.conclusion(c) == hand(c) == classify(kb, c).conclusion for c in cases[:2000])
        t_hand, t_comp = _interleaved([hand, compiled.conclusion], cases, repeat)
        print(
            f"  {name:10s} hand-written {t_hand * 1e9:6.0f}  compiled {t_comp * 1e9:6.0f}  "
            f"({t_comp / t_hand:.2f}x hand-written, target <= 2x)"
        )
        engine_rows.append((name, kb, cases[:5000]))
    print("public rdrkit.engine.classify (best of interleaved runs; us per case):")
    results: list[tuple[str, float]] = []
    for name, kb, cases in engine_rows:
        for c in cases[:500]:
            now = classify(kb, c)
            fields = (now.conclusion, now.advice, now.classification_path, now.insertion_path, now.slot)
            assert (*fields, now.trace) == classify_before.classify(kb, c)
        t_now, t_before, t_traced = _interleaved(
            [
                lambda c, kb=kb: classify(kb, c),
                lambda c, kb=kb: classify_before.classify(kb, c),
                lambda c, kb=kb: classify(kb, c).trace,
            ],
            cases,
            repeat,
        )
        goal = "met" if t_now <= 4e-6 else "NOT MET"
        results.append((f"public classify, {name} (best of {repeat}; issue 20)", t_now * 1e6))
        print(
            f"  {name:10s} classify {t_now * 1e6:5.2f}  0.2's {t_before * 1e6:5.2f}  "
            f"({t_before / t_now:.1f}x faster; target <= 4 us: {goal})  with its trace read {t_traced * 1e6:5.2f}"
        )

    n = 1_000_000 if args.quick else 4_000_000
    X = np.column_stack([rng.uniform(-1.2, 0.6, n), rng.uniform(-0.07, 0.07, n)])
    print(f"batch of {n:,} cases (best of runs):")
    for label, kb in [
        ("depth-15, 200 rules", _sparse_depth15(rng)),
        ("depth-15, complete (32,767 rules)", build(2**15 - 1)),
    ]:
        assert kb.depth() == 15
        batch = BatchClassifier(kb, ["position", "velocity"])
        compiled = compile_kb(kb)
        sample = [{"position": float(p), "velocity": float(v)} for p, v in X[:20000]]
        got = batch.classify(X[:20000])
        want = [compiled.conclusion(c) for c in sample]
        assert [batch.conclusions[i] if i >= 0 else None for i in got] == want
        best = float("inf")
        for _ in range(2 if args.quick else 3):
            start = time.perf_counter()
            routing = batch.route(X)  # nodes and per-rule counts; classify() is this and a lookup
            best = min(best, time.perf_counter() - start)
        assert routing.evaluated[0] == n and routing.answered.sum() == (routing.node >= 0).sum()
        t_single = _per_call(compiled.conclusion, sample, 1)
        rate = n / best
        print(
            f"  {label:34s} {rate / 1e6:6.2f}M cases/s (target >= 5M)  "
            f"{rate * t_single:5.1f}x the compiled single-case loop"
        )
    print(targets.load())
    met = [targets.result("bench_classify", what, us, " us", 4.0, at_least=False) for what, us in results]
    return 0 if all(met) else 1


def _sparse_depth15(rng) -> object:
    """A tree of 200 rules grown by add_rule-like random insertion, kept to depth 15."""
    from rdrkit.conditions import And, Compare, Feature, Number
    from rdrkit.kb import KnowledgeBase, Node

    def rule():
        return And(
            (
                Compare(
                    Feature("position"),
                    str(rng.choice(["<", ">="])),
                    Number(round(float(rng.uniform(-1.2, 0.6)), 3)),
                ),
                Compare(
                    Feature("velocity"),
                    str(rng.choice(["<", ">"])),
                    Number(round(float(rng.uniform(-0.07, 0.07)), 4)),
                ),
            )
        )

    kb = KnowledgeBase(Node(Compare(Number(1), "==", Number(1)), "EXPLORE"))
    # a spine of depth 15 first, then random leaves that keep the depth
    path = ""
    for i in range(14):
        kb = kb.replace_node(path + "T", Node(rule(), ["GO LEFT", "GO RIGHT", "DO NOTHING"][i % 3]))
        path += "T"
    while len(kb) < 200:
        free = [
            p + s
            for p, node in kb.nodes()
            for s, child in (("T", node.true), ("F", node.false))
            if child is None and len(p) < 14
        ]
        spot = free[int(rng.integers(len(free)))]
        kb = kb.replace_node(spot, Node(rule(), ["GO LEFT", "GO RIGHT", "DO NOTHING"][len(kb) % 3]))
    return kb


if __name__ == "__main__":
    sys.exit(main())
