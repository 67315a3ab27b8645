"""Conditions as formulas in negation normal form, the form the reasoning engine works on.

A formula is a tuple: ``("t",)`` true, ``("f",)`` false, ``("a", feature, region)`` the
feature lies in the region (``rdrkit.lint.regions``), ``("&", parts)`` and ``("|", parts)``.
Compiling pushes negations down to the atoms (a negated atom is the complement region) and
merges the atoms on one feature inside each AND/OR, so a condition on one feature becomes a
single atom. ``simplify`` restricts a formula to a box (one region per feature).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from rdrkit.conditions import And, Compare, Condition, FeatureTest, Group, Not, Or, Truth, evaluate
from rdrkit.kb import Value
from rdrkit.lint import regions as rg
from rdrkit.lint.regions import EVERYTHING, Region

__all__ = ["TRUE", "FALSE", "Formula", "Box", "compile_condition", "negate", "combine", "simplify", "holds"]

TRUE = ("t",)
FALSE = ("f",)
Formula = tuple[Any, ...]  # ("t",), ("f",), ("atom", ...), ("and"|"or", ...): see _compile
Box = dict[str, Region]  # feature -> Region; a feature absent from the box ranges over its domain


def compile_condition(
    condition: Condition, positive: bool = True, cache: dict[Any, Any] | None = None
) -> Formula:
    """The condition (or its negation) in negation normal form, atoms merged per feature.

    ``cache`` (owned by the caller, e.g. one ``Domain`` per lint run) remembers results by the
    condition's identity: each node's condition is compiled for both of its sides and again by
    several rules, and hashing a condition tree costs as much as compiling it. The entry keeps
    the condition alive, so its id stays its own; the cache dies with its owner (a module-level
    one would keep every tree alive until exit, and cost a second at shutdown on big files).
    """
    if cache is None:
        return _compile(condition, True) if positive else negate(_compile(condition, True))
    key = (id(condition), positive)
    hit = cache.get(key)
    if hit is not None and hit[0] is condition:
        cached: Formula = hit[1]
        return cached
    formula = _compile(condition, True) if positive else negate(compile_condition(condition, True, cache))
    cache[key] = (condition, formula)
    return formula


def _compile(condition: Condition, positive: bool) -> Formula:
    c = condition
    while isinstance(c, Group):
        c = c.inner
    if isinstance(c, Not):
        return compile_condition(c.operand, not positive)
    if isinstance(c, Truth):
        return TRUE if c.value == positive else FALSE
    if isinstance(c, Compare):
        feature, op, k = c.normalised()
        if feature is None:
            return TRUE if evaluate(c, {}) == positive else FALSE
        region = rg.compare_region(op, k)
        return ("a", feature, region if positive else rg.complement(region))
    if isinstance(c, FeatureTest):
        region = rg.compare_region("!=", 0.0)
        return ("a", c.name, region if positive else rg.complement(region))
    if isinstance(c, (And, Or)):
        conj = isinstance(c, And) == positive
        parts = tuple(compile_condition(o, positive) for o in c.operands)
        return combine("&" if conj else "|", parts)
    raise TypeError(f"not a condition: {c!r}")


def negate(f: Formula) -> Formula:
    """The negation of a formula in negation normal form (De Morgan; atoms get the complement)."""
    kind = f[0]
    if kind == "a":
        return ("a", f[1], rg.complement(f[2]))
    if kind == "t":
        return FALSE
    if kind == "f":
        return TRUE
    return combine("|" if kind == "&" else "&", [negate(p) for p in f[1]])


def combine(kind: str, parts: Iterable[Formula]) -> Formula:
    """AND or OR of parts, flattened, constants folded and atoms on one feature merged."""
    unit, zero = (TRUE, FALSE) if kind == "&" else (FALSE, TRUE)
    merge = rg.intersect if kind == "&" else rg.union
    atoms: dict[str, Region] = {}
    rest: list[Formula] = []
    stack = list(parts)
    while stack:
        p = stack.pop()
        if p == zero:
            return zero
        if p == unit:
            continue
        if p[0] == kind:
            stack.extend(p[1])
        elif p[0] == "a":
            atoms[p[1]] = merge(atoms[p[1]], p[2]) if p[1] in atoms else p[2]
        else:
            rest.append(p)
    for feature, region in atoms.items():
        if kind == "&" and not region:
            return FALSE
        if kind == "|" and region == EVERYTHING:
            return TRUE
        rest.append(("a", feature, region))
    if not rest:
        return unit
    return rest[0] if len(rest) == 1 else (kind, tuple(rest))


def simplify(f: Formula, box: Box, domain: Any) -> Formula:
    """``f`` restricted to the box: atoms that always or never hold there become constants."""
    kind = f[0]
    if kind == "a":
        have = box.get(f[1]) or domain.region(f[1])
        meet = rg.intersect(have, f[2])
        if not meet:
            return FALSE
        return TRUE if meet == have else f
    if kind in "&|":
        # Parts were merged per feature when compiled, so nothing needs merging again: keep
        # the parts that stay open, and the formula itself when none changed (the usual case).
        absorbing, neutral = (FALSE, TRUE) if kind == "&" else (TRUE, FALSE)
        kept: list[Formula] = []
        changed = False
        for p in f[1]:
            s = simplify(p, box, domain)
            if s == absorbing:
                return absorbing
            if s == neutral:
                changed = True
                continue
            changed = changed or s is not p
            kept.append(s)
        if not kept:
            return neutral
        if not changed:
            return f
        return kept[0] if len(kept) == 1 else combine(kind, kept)
    return f


def holds(f: Formula, case: Mapping[str, Value]) -> bool:
    kind = f[0]
    if kind == "a":
        return f[1] in case and rg.contains(f[2], float(case[f[1]]))
    if kind == "&":
        return all(holds(p, case) for p in f[1])
    if kind == "|":
        return any(holds(p, case) for p in f[1])
    return bool(kind == "t")
