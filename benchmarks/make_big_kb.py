"""Write a large, valid knowledge base for the parser and classifier benchmarks.

    python benchmarks/make_big_kb.py --nodes 16000 --out /tmp/big.rdr
    python benchmarks/make_big_kb.py --nodes 3000 --shape chain --out /tmp/deep.rdr

``balanced`` fills a binary tree breadth first (16,000 nodes: depth 14), ``chain`` nests every
rule under the one before (depth = nodes). Every rule has a two-part condition on the Mountain
Car features, a cornerstone and an ``@added`` line, as rules added while teaching do. The same
arguments give the same file, byte for byte.
"""

from __future__ import annotations

import argparse
import random
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from rdrkit.conditions import And, Compare, Feature, Number
from rdrkit.kb import Case, KnowledgeBase, Node, Provenance
from rdrkit.syntax import bundled_kb, format_kb

CONCLUSIONS = ("GO LEFT", "DO NOTHING", "GO RIGHT", "EXPLORE")


def _rule(rng: random.Random, i: int) -> tuple:
    p = round(rng.uniform(-1.2, 0.6), 3)
    v = round(rng.uniform(-0.07, 0.07), 4)
    cond = And(
        (
            Compare(Feature("position"), rng.choice(("<", ">=")), Number(p)),
            Compare(Feature("velocity"), rng.choice(("<", ">")), Number(v)),
        )
    )
    case = Case.of(position=round(rng.uniform(-1.2, 0.6), 4), velocity=round(rng.uniform(-0.07, 0.07), 5))
    prov = Provenance("sim:MC-FULL", f"2026-12-13T10:{i // 60 % 60:02d}:{i % 60:02d}Z", i // 200, i % 200)
    return cond, rng.choice(CONCLUSIONS), case, prov


def build(nodes: int, shape: str = "balanced", seed: int = 0) -> KnowledgeBase:
    """The knowledge base of ``nodes`` rules (built bottom-up, no recursion)."""
    rng = random.Random(seed)
    rules = [_rule(rng, i) for i in range(nodes)]
    made: list[Node | None] = [None] * nodes
    for i in reversed(range(nodes)):
        if shape == "chain":
            true, false = (made[i + 1] if i + 1 < nodes else None), None
        else:
            t, f = 2 * i + 1, 2 * i + 2
            true = made[t] if t < nodes else None
            false = made[f] if f < nodes else None
        cond, conclusion, case, prov = rules[i]
        made[i] = Node(cond, conclusion, true, false, case if i else None, prov if i else None)
        if shape != "chain":  # children are no longer needed once their parent holds them
            for c in (2 * i + 1, 2 * i + 2):
                if c < nodes:
                    made[c] = None
    header = bundled_kb("mc_full").header
    return KnowledgeBase(made[0], header)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nodes", type=int, default=16000)
    ap.add_argument("--shape", choices=("balanced", "chain"), default="balanced")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args(argv)
    kb = build(args.nodes, args.shape, args.seed)
    args.out.write_text(format_kb(kb), encoding="utf-8")
    print(f"wrote {args.out}: {len(kb)} rules, depth {kb.depth()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
