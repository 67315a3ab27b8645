"""Regions and formulas of the reasoning engine written back as ``.rdr`` conditions.

``rdrkit diff`` shows each region where two trees disagree as a condition a person can read
and paste into a rule: bounds that the feature's domain already imposes are left out, a
Boolean region is ``left`` or ``NOT left``, a set of allowed values is ``v == 1 OR v == 1.5``.
Every text parses with ``rdrkit.syntax.parse_condition`` and means exactly the region within
the domain.

A context (``context_text``) is said without what it repeats: an OR that the bounds already
decide is narrowed or left out, a condition the others imply is dropped, and inside an OR a
bound the context's bounds already impose is not written again. Walking down a tree gives
contexts like ``x >= 6 AND y <= 7 AND (x <= 5 OR y >= 2)``, which reads ``x >= 6 AND y >= 2
AND y <= 7``.
"""

from __future__ import annotations

from typing import Any

from rdrkit.lint import regions as rg
from rdrkit.lint.formulas import FALSE, TRUE, Box, Formula, is_pair, negate, pair_names, simplify
from rdrkit.lint.reasoning import Context, Domain

__all__ = ["region_text", "formula_text", "number_text", "context_text"]

# Dropping implied ORs takes one exact solve per OR; past this many ORs a context is written
# with only the cheap simplifications (still exact, maybe longer).
_MOST_ORS_TO_PRUNE = 24


def number_text(x: float) -> str:
    """The shortest spelling that reads back as ``x``."""
    if x == int(x) and abs(x) < 1e15:
        return str(int(x))
    return repr(float(x))


def _interval_text(feature: str, iv: rg.Interval, dom: rg.Region) -> list[str]:
    lo, lc, hi, hc = iv
    if lo == hi:
        return [f"{feature} == {number_text(lo)}"]
    dom_lo = dom[0][0] if dom else -rg.INF
    dom_hi = dom[-1][2] if dom else rg.INF
    parts = []
    # A bound is needed unless the domain imposes it already.
    if lo != -rg.INF and not (lo == dom_lo and rg.is_subset(((lo, lc, hi, hc),), dom) and _same_low(iv, dom)):
        parts.append(f"{feature} {'>=' if lc else '>'} {number_text(lo)}")
    if hi != rg.INF and not (hi == dom_hi and _same_high(iv, dom)):
        parts.append(f"{feature} {'<=' if hc else '<'} {number_text(hi)}")
    return parts


def _category_text(feature: str, region: rg.Region, names: tuple[str, ...]) -> str:
    """A category in some of its values: ``w == a``, ``w in {a, b}`` or ``w != c``."""
    held = [n for i, n in enumerate(names) if rg.contains(region, float(i))]
    gone = [n for n in names if n not in held]
    if len(held) == 1:
        return f"{feature} == {held[0]}"
    if len(gone) == 1:
        return f"{feature} != {gone[0]}"
    if len(gone) < len(held):
        return f"{feature} not in {{{', '.join(gone)}}}"
    return f"{feature} in {{{', '.join(held)}}}"


def _pair_text(feature: str, region: rg.Region, nested: bool) -> str:
    """The difference of two features in a region, as comparisons of the two (``a < b``)."""
    a, b = pair_names(feature)
    alternatives = []
    for lo, lc, hi, hc in region:
        if lo == hi == 0.0:
            alternatives.append(f"{a} == {b}")
            continue
        parts = []
        if lo == 0.0:
            parts.append(f"{a} {'>=' if lc else '>'} {b}")
        elif lo != -rg.INF:
            parts.append(f"{a} - {b} {'>=' if lc else '>'} {number_text(lo)}")
        if hi == 0.0:
            parts.append(f"{a} {'<=' if hc else '<'} {b}")
        elif hi != rg.INF:
            parts.append(f"{a} - {b} {'<=' if hc else '<'} {number_text(hi)}")
        alternatives.append(" AND ".join(parts) or "TRUE")
    if len(alternatives) == 1:
        return alternatives[0]
    inner = " OR ".join(f"({x})" if " AND " in x else x for x in alternatives)
    return f"({inner})" if nested else inner


def _same_low(iv: rg.Interval, dom: rg.Region) -> bool:
    return bool(dom) and dom[0][0] == iv[0] and dom[0][1] == iv[1]


def _same_high(iv: rg.Interval, dom: rg.Region) -> bool:
    return bool(dom) and dom[-1][2] == iv[2] and dom[-1][3] == iv[3]


def region_text(feature: str, region: rg.Region, domain: Domain, nested: bool = False) -> str:
    """``feature`` lies in ``region`` (within its domain), as a condition."""
    dom = domain.region(feature)
    region = rg.intersect(region, dom)
    if not region:
        return "FALSE"
    if region == dom:
        return "TRUE"
    if feature in domain.booleans:
        return feature if rg.contains(region, 1.0) else f"NOT {feature}"
    if feature in domain.categories:
        return _category_text(feature, region, domain.categories[feature])
    if is_pair(feature):
        return _pair_text(feature, region, nested)
    dom_points = all(lo == hi for lo, _, hi, _ in dom)
    if dom_points and len(region) > len(dom) / 2:
        # Fewer words to say which allowed values are excluded.
        gone = [lo for lo, _, hi, _ in dom if not rg.contains(region, lo)]
        text = " AND ".join(f"{feature} != {number_text(x)}" for x in gone)
        return f"({text})" if nested and len(gone) > 1 else text
    alternatives = []
    for iv in region:
        parts = _interval_text(feature, iv, dom) or ["TRUE"]
        alternatives.append(" AND ".join(parts))
    if len(alternatives) == 1:
        return alternatives[0]  # an AND inside an AND needs no parentheses
    inner = " OR ".join(f"({a})" if " AND " in a else a for a in alternatives)
    return f"({inner})" if nested else inner


def formula_text(f: tuple, domain: Domain, nested: bool = False) -> str:
    """A negation-normal-form formula (``rdrkit.lint.formulas``) as a condition."""
    kind = f[0]
    if kind == "t":
        return "TRUE"
    if kind == "f":
        return "FALSE"
    if kind == "a":
        return region_text(f[1], f[2], domain, nested=True)
    parts = [formula_text(p, domain, nested=True) for p in f[1]]
    joined = (" AND " if kind == "&" else " OR ").join(parts)
    return f"({joined})" if nested else joined


def _propagated(box: Box, clauses: list[Formula], domain: Domain) -> tuple[Box, list[Formula]] | None:
    """The ORs restricted to the bounds, and the bounds they fix, to a fixpoint (None: empty)."""
    box = dict(box)
    while True:
        kept: list[Formula] = []
        narrowed = False
        work = list(clauses)
        while work:
            s = simplify(work.pop(0), box, domain)
            if s == FALSE:
                return None
            if s == TRUE:
                continue
            if s[0] == "a":
                box[s[1]] = rg.intersect(box.get(s[1]) or domain.region(s[1]), s[2])
                narrowed = True
            elif s[0] == "&":
                work[:0] = s[1]
            else:
                kept.append(s)
        if not narrowed:
            return box, kept
        clauses = kept


def _implied(box: Box, clauses: list[Formula], f: Formula, domain: Domain) -> bool:
    """Whether the bounds and ORs imply ``f`` (exact: no case satisfies them and not ``f``)."""
    cons: tuple[Any, ...] | None = None
    for c in reversed(clauses):
        cons = (c, cons)
    return not Context(domain, dict(box), cons).conjoin(negate(f)).satisfiable


def _simplest(ctx: Context) -> tuple[Box, list[Formula]]:
    """The context's bounds and ORs, with nothing the rest implies (same cases, same order)."""
    domain = ctx.domain
    clauses: list[Formula] = []
    node = ctx.clauses
    while node is not None:
        clauses.append(node[0])
        node = node[1]
    box: Box = dict(ctx.box or {})
    propagated = _propagated(box, clauses, domain)
    if propagated is None:
        return box, clauses
    box, clauses = propagated
    if len(clauses) > _MOST_ORS_TO_PRUNE:
        return box, clauses
    for i in range(len(clauses) - 1, -1, -1):
        if _implied(box, clauses[:i] + clauses[i + 1 :], clauses[i], domain):
            del clauses[i]
    if clauses:  # a bound the ORs imply (a bound alone is never implied by the other bounds)
        for feature in sorted(box):
            if box[feature] != domain.region(feature):
                rest = {f: r for f, r in box.items() if f != feature}
                if _implied(rest, clauses, ("a", feature, box[feature]), domain):
                    box = rest
    return box, clauses


def context_text(ctx: Context) -> str:
    """A context as a condition in the ``.rdr`` language (``TRUE`` when it constrains nothing)."""
    domain = ctx.domain
    box, clauses = _simplest(ctx)
    parts = [
        region_text(feature, box[feature], domain, nested=True)
        for feature in sorted(box)
        if box[feature] != domain.region(feature)
    ]
    # Inside an OR, a bound of the box goes without saying: the box's regions are its domain.
    within = Domain({**domain.regions, **box}, domain.booleans, domain.categories) if box else domain
    parts += [formula_text(c, within, nested=True) for c in clauses]
    parts = [p for p in parts if p != "TRUE"]
    if not parts:
        return "TRUE"
    return " AND ".join(parts) if len(parts) > 1 else _unwrap(parts[0])


def _unwrap(text: str) -> str:
    if text.startswith("(") and text.endswith(")"):
        depth = 0
        for i, ch in enumerate(text):
            depth += ch == "("
            depth -= ch == ")"
            if depth == 0 and i < len(text) - 1:
                return text
        return text[1:-1]
    return text
