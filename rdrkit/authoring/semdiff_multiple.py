"""The semantic diff when either tree is ``@kind multiple``: where the conclusion sets differ.

Exact, over the same reasoning as the single-classification diff (``rdrkit.lint.reasoning``):
both trees are evaluated together on a *partial* assignment of truth values to their
conditions; where an evaluation needs a condition not yet decided, the walk splits on it
(holds / fails), keeping only the satisfiable halves. Each complete branch has one conclusion
set per tree; the branches where the two sets of advice differ are the changed regions.
Conditions equal as formulas share one truth value, so an unchanged rule is decided once.

The no-advice conclusion (each file's own) is left out of both sets: the agent gets no advice
from it either way. A single-classification tree's set is its one conclusion (or none).
"""

from __future__ import annotations

from rdrkit.errors import RdrValueError
from rdrkit.kb import KnowledgeBase, Node
from rdrkit.lint.formulas import compile_condition
from rdrkit.lint.reasoning import Context, Domain

__all__ = ["multiple_diff", "MAX_BRANCHES"]

# Past this many decided branches the comparison is refused rather than left to run for hours.
MAX_BRANCHES = 200_000


class _Need(Exception):
    def __init__(self, node: Node) -> None:
        self.node = node


class _Truths:
    """The truth values decided so far, by condition formula (shared between both trees)."""

    def __init__(self, domain: Domain) -> None:
        self.domain = domain
        self.keys: dict[int, object] = {}

    def key(self, node: Node) -> object:
        k = self.keys.get(id(node))
        if k is None:
            k = self.keys[id(node)] = compile_condition(node.condition, True, self.domain.compiled)
        return k


def _value(node: Node, truths: _Truths, decided: dict[object, bool]) -> bool:
    got = decided.get(truths.key(node))
    if got is None:
        raise _Need(node)
    return got


def _giving(kb: KnowledgeBase, truths: _Truths, decided: dict[object, bool]) -> list[Node]:
    """The rules that give a conclusion under ``decided`` (raises ``_Need`` for an undecided one),
    then the stopping rules that held (kept, to name a rule where the set is empty)."""
    root = kb.root
    if root is None:
        return []
    if not kb.header.multiple:
        last: Node | None = None
        walk: Node | None = root
        while walk is not None:
            held = _value(walk, truths, decided)
            if held:
                last = walk
            walk = walk.true if held else walk.false
        return [] if last is None else [last]
    out: list[Node] = []
    stops: list[Node] = []
    if not _value(root, truths, decided):
        return out
    stack = [root]
    while stack:
        node = stack.pop()
        fired = []
        child = node.true
        while child is not None:
            if _value(child, truths, decided):
                fired.append(child)
            child = child.false
        if fired:
            stack.extend(reversed(fired))
        elif node.conclusion == "STOP":
            stops.append(node)
        else:
            out.append(node)
    return out + stops


def _advice(kb: KnowledgeBase, rules: list[Node]) -> tuple[str, ...]:
    given = {r.conclusion for r in rules if r.conclusion != kb.no_advice}
    if kb.header.multiple:
        given.discard("STOP")
    return tuple(sorted(given))


def multiple_diff(old: KnowledgeBase, new: KnowledgeBase, domain: Domain, names: list[str]) -> list:
    """Every region where the advice sets of ``old`` and ``new`` differ, as ``Change`` values."""
    from rdrkit.authoring.semdiff import Change, describe_context

    truths = _Truths(domain)
    found: dict[tuple, list] = {}
    stack: list[tuple[Context, dict[object, bool]]] = [(domain.top(), {})]
    branches = 0
    while stack:
        ctx, decided = stack.pop()
        try:
            o_rules = _giving(old, truths, decided)
            n_rules = _giving(new, truths, decided)
        except _Need as need:
            for held in (True, False):
                sub = ctx.assume(need.node.condition, held)
                if sub.satisfiable:
                    stack.append((sub, {**decided, truths.key(need.node): held}))
            continue
        branches += 1
        if branches > MAX_BRANCHES:
            raise RdrValueError(
                f"{old.source} and {new.source} are too large to compare exactly "
                f"(more than {MAX_BRANCHES:,} regions); compare them with rdrkit test on cases instead"
            )
        o, n = _advice(old, o_rules), _advice(new, n_rules)
        if o == n:
            continue
        witness = ctx.witness(names)
        if witness is None:
            continue  # a region that holds no float holds no case
        if (o, n) not in found:
            differ = set(o) ^ set(n)
            # the rule that gives a conclusion the other lacks, else the rule that gives any
            o_line = next(
                (r.line for r in o_rules if r.conclusion in differ), o_rules[0].line if o_rules else None
            )
            n_line = next(
                (r.line for r in n_rules if r.conclusion in differ), n_rules[0].line if n_rules else None
            )
            found[(o, n)] = [o_line, n_line, [], witness]
        found[(o, n)][2].append(describe_context(ctx))
    out = []
    for (o, n), (o_line, n_line, regions, witness) in found.items():
        region = regions[0] if len(regions) == 1 else " OR ".join(f"({r})" for r in regions)
        out.append(Change(region, witness, _shown(old, o), _shown(new, n), o_line, n_line))
    out.sort(key=lambda c: (c.old_line or 0, c.new_line or 0, c.old, c.new))
    return out


def _shown(kb: KnowledgeBase, advice: tuple[str, ...]) -> str:
    return ", ".join(advice) if advice else kb.no_advice
