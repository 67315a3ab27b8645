"""lint on @kind multiple files: its tree findings hold when the trees are classified (no false findings)."""

from __future__ import annotations

from dataclasses import replace

from rdrkit.kb import KnowledgeBase
from rdrkit.lint.runner import lint_text
from rdrkit.multiple import classify_all
from rdrkit.syntax import bundled_text, format_kb, parse
from tests.random_trees import cases, mcrdr_kb


def _without(kb: KnowledgeBase, path: str) -> KnowledgeBase:
    """``kb`` without the childless rule at ``path`` (its next sibling takes its place)."""
    node, owner = kb.node_at(path), kb.node_at(path[:-1])
    assert node.true is None
    slot = {"true": node.false} if path[-1] == "T" else {"false": node.false}
    return kb.replace_node(path[:-1], replace(owner, **slot))


def test_tree_findings_on_random_mcrdr_trees_are_confirmed_by_classification():
    seen = set()
    for seed in range(40):
        text = format_kb(mcrdr_kb(seed))
        kb = parse(text)
        results = [classify_all(kb, c) for c in cases(seed, 200)]
        by_line = {n.line: p for p, n in kb.nodes()}
        for f in lint_text(text, "r.rdr"):
            path = by_line.get(f.line)
            if path is None:
                continue
            seen.add(f.code)
            if f.code in ("RDR101", "RDR102"):  # never fires / never reached: no case satisfies it
                assert all(path not in r.satisfied for r in results), (seed, f.code, f.line)
            elif f.code == "RDR103":  # never the answer: no case gets it from this rule
                assert all(path not in r.paths for r in results), (seed, f.code, f.line)
            elif f.code == "RDR104":  # changes no answer: deleting it changes no case's set
                new = _without(kb, path)
                for c, r in zip(cases(seed, 200), results, strict=True):
                    assert set(classify_all(new, c).conclusions) == set(r.conclusions), (seed, f.line)
    assert {"RDR101", "RDR102", "RDR103", "RDR104"} <= seen  # the trees exercise every rule checked


def test_the_bundled_mcrdr_knowledge_base_lints_clean():
    assert lint_text(bundled_text("multiple/mc_multi"), "mc_multi.rdr") == []
