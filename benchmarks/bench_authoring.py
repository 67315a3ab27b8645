"""rdrkit fit's generalisation on Mountain Car, and rdrkit diff's cost against parsing.

    python benchmarks/bench_authoring.py [--quick]

fit: 5,000 uniformly drawn Mountain Car states (5% of them at rest, as episodes start),
labelled by a reference policy, fitted from an empty knowledge base with the automatic
expert; accuracy on the training cases and on a fresh held-out 5,000 (another seed).
Threshold, set before the first run (issue 11): held-out accuracy >= 99% for the reference
policy (push the way the car moves, ``rdrkit.envs.policies.push_with_motion``). Two harder
labellings are reported as well, with no threshold: the MC-QUARTER knowledge base's
conclusions, and a diagonal policy no single axis-parallel cut can express.

diff: a knowledge base against its own ``fmt`` output (equivalent) and against a copy with
one rule changed, as a ratio to parsing the file once, in the same run.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import numpy as np  # noqa: E402
from make_big_kb import build  # noqa: E402

from rdrkit.authoring.cases import LabelledCase  # noqa: E402
from rdrkit.authoring.expert import AutoExpert  # noqa: E402
from rdrkit.authoring.fit import fit  # noqa: E402
from rdrkit.authoring.semdiff import semantic_diff  # noqa: E402
from rdrkit.authoring.testing import conclusion_of  # noqa: E402
from rdrkit.engine import classify  # noqa: E402
from rdrkit.envs.policies import push_with_motion  # noqa: E402
from rdrkit.envs.schemas import schema_for  # noqa: E402
from rdrkit.kb import Case, KnowledgeBase  # noqa: E402
from rdrkit.syntax import bundled_kb, format_kb, parse  # noqa: E402

SCHEMA = schema_for("rdrkit/MountainCar-v0")


def states(seed: int, n: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    obs = np.column_stack([rng.uniform(-1.2, 0.6, n), rng.uniform(-0.07, 0.07, n)])
    obs[rng.random(n) < 0.05, 1] = 0.0
    return obs


def labelled(obs: np.ndarray, label) -> list[LabelledCase]:
    out = []
    for i, (p, v) in enumerate(obs):
        case = Case.of(position=float(p), velocity=float(v))
        out.append(LabelledCase("cases.csv", i + 2, case, label(case, (p, v))))
    return out


def policy_label(case, obs) -> str:
    return SCHEMA.conclusion_of(int(push_with_motion(np.array(obs))))


QUARTER = bundled_kb("mc_quarter")


def quarter_label(case, obs) -> str:
    return conclusion_of(QUARTER, classify(QUARTER, case))


def diagonal_label(case, obs) -> str:
    return "GO RIGHT" if case["velocity"] + 0.05 * (case["position"] + 0.5) > 0 else "GO LEFT"


def bench_fit(n: int) -> bool:
    print(f"fit: {n:,} training and {n:,} held-out Mountain Car states, automatic expert")
    print(
        f"{'labels':<22} {'rules':>6} {'depth':>6} {'passes':>6} {'train':>8} {'held-out':>9} {'seconds':>8}"
    )
    ok = True
    for name, label in (
        ("push_with_motion", policy_label),
        ("MC-QUARTER kb", quarter_label),
        ("diagonal", diagonal_label),
    ):
        train, held = labelled(states(0, n), label), labelled(states(1, n), label)
        t = time.perf_counter()
        report = fit(KnowledgeBase(header=SCHEMA.header()), train, AutoExpert(), features=SCHEMA.features)
        seconds = time.perf_counter() - t
        kb = report.kb
        acc = sum(conclusion_of(kb, classify(kb, lc.case)) == lc.expected for lc in held) / len(held)
        print(
            f"{name:<22} {report.added:>6} {kb.depth():>6} {report.passes:>6} {report.accuracy:>8.2%} {acc:>9.2%} {seconds:>8.2f}"
        )
        if name == "push_with_motion":
            ok = acc >= 0.99 and report.accuracy == 1.0
    print(f"threshold (push_with_motion held-out >= 99%, train 100%): {'met' if ok else 'NOT MET'}")
    return ok


def bench_diff(nodes: int) -> None:
    kb = build(nodes)
    text = format_kb(kb)
    t = time.perf_counter()
    old = parse(text)
    parse_s = time.perf_counter() - t
    new = parse(text.replace("\n  ", "\n  # a comment\n  ", 1))
    t = time.perf_counter()
    assert semantic_diff(old, new) == []
    same_s = time.perf_counter() - t
    # A rule that concludes for some case (many rules of a random tree are unreachable).
    path = classify(old, Case.of(position=-0.5, velocity=0.01)).classification_path
    node = old.node_at(path)
    from dataclasses import replace

    changed = old.replace_node(
        path, replace(node, conclusion="DO NOTHING" if node.conclusion != "DO NOTHING" else "GO LEFT")
    )
    t = time.perf_counter()
    changes = semantic_diff(old, changed)
    one_s = time.perf_counter() - t
    print(f"diff: {len(old):,} rules; parse {parse_s:.3f} s")
    print(f"  against itself with a comment: {same_s:.3f} s ({same_s / parse_s:.2f}x parse)")
    print(
        f"  one conclusion changed (line {node.line}, depth {len(path) + 1}): {one_s:.3f} s "
        f"({one_s / parse_s:.2f}x parse), {len(changes)} region(s)"
    )


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="1,000 states and a 2,000-rule tree")
    args = ap.parse_args()
    ok = bench_fit(1000 if args.quick else 5000)
    bench_diff(2000 if args.quick else 16000)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
