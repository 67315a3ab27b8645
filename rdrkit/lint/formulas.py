"""Conditions as formulas in negation normal form, the form the reasoning engine works on.

A formula is a tuple: ``("t",)`` true, ``("f",)`` false, ``("a", feature, region)`` the
feature lies in the region (``rdrkit.lint.regions``), ``("&", parts)`` and ``("|", parts)``.
Compiling pushes negations down to the atoms (a negated atom is the complement region) and
merges the atoms on one feature inside each AND/OR, so a condition on one feature becomes a
single atom. ``simplify`` restricts a formula to a box (one region per feature).
"""

from __future__ import annotations

import zlib
from collections.abc import Iterable, Mapping
from typing import Any

from rdrkit.conditions import (
    FLIPPED_OP,
    And,
    Compare,
    Condition,
    Feature,
    FeatureTest,
    Group,
    Member,
    Not,
    Number,
    Or,
    Symbol,
    Truth,
    evaluate,
)
from rdrkit.kb import Value
from rdrkit.lint import regions as rg
from rdrkit.lint.regions import EVERYTHING, Region

__all__ = [
    "TRUE",
    "FALSE",
    "Formula",
    "Box",
    "compile_condition",
    "negate",
    "combine",
    "simplify",
    "holds",
    "is_pair",
    "pair_names",
]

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
        return _compile(condition, True, {}) if positive else negate(_compile(condition, True, {}))
    categories = cache.get("categories") or {}
    key = (id(condition), positive)
    hit = cache.get(key)
    if hit is not None and hit[0] is condition:
        cached: Formula = hit[1]
        return cached
    formula = (
        _compile(condition, True, categories)
        if positive
        else negate(compile_condition(condition, True, cache))
    )
    cache[key] = (condition, formula)
    return formula


def _compile(condition: Condition, positive: bool, categories: Mapping[str, tuple[str, ...]]) -> Formula:
    c = condition
    while isinstance(c, Group):
        c = c.inner
    if isinstance(c, Not):
        return _compile(c.operand, not positive, categories)
    if isinstance(c, Truth):
        return TRUE if c.value == positive else FALSE
    if isinstance(c, Compare):
        if not c.numeric:
            feature, region = _named_atom(c, categories)
        else:
            name, op, k = c.normalised()
            if name is None:
                return TRUE if evaluate(c, {}) == positive else FALSE
            feature, region = name, rg.compare_region(op, k)
        return ("a", feature, region if positive else rg.complement(region))
    if isinstance(c, Member):
        codes = [_code(c.feature.name, i, categories) for i in c.items]
        region = rg.points(codes)
        return ("a", c.feature.name, rg.complement(region) if positive == c.negated else region)
    if isinstance(c, FeatureTest):
        region = rg.compare_region("!=", 0.0)
        return ("a", c.name, region if positive else rg.complement(region))
    if isinstance(c, (And, Or)):
        conj = isinstance(c, And) == positive
        parts = tuple(_compile(o, positive, categories) for o in c.operands)
        return combine("&" if conj else "|", parts)
    raise TypeError(f"not a condition: {c!r}")


# A comparison of two features, ``a < b``, is an atom on their difference ``a - b`` (a
# feature of its own, named so that no feature can be: names hold no space): exact for the
# comparisons of one pair, and an over-approximation where they meet bounds on ``a`` or ``b``
# themselves, so an unsatisfiable result stays a proof, and a witness is checked (reasoning.py).
_PAIR = " - "


def is_pair(feature: str) -> bool:
    """Whether a formula's feature is the difference of two features (``a - b``)."""
    return _PAIR in feature


def pair_names(feature: str) -> tuple[str, str]:
    a, b = feature.split(_PAIR)
    return a, b


def _code(feature: str, item: Symbol | Number | Feature, categories: Mapping[str, tuple[str, ...]]) -> float:
    """A category value's code (its position among the feature's categories); a number's value.

    A value the feature does not have (or a feature of no known categories) has a code of its
    own below 0, the same for the same name, so that tests against it are still exact.
    """
    if isinstance(item, Number):
        return item.value
    names = categories.get(feature, ())
    if item.name in names:
        return float(names.index(item.name))
    return -1.0 - (zlib.crc32(item.name.encode()) % 1_000_003)


def _named_atom(c: Compare, categories: Mapping[str, tuple[str, ...]]) -> tuple[str, Region]:
    """The atom of a comparison that is not with a number: a category and its value, or two features."""
    left, right, op = c.left, c.right, c.op
    if isinstance(left, Feature) and (isinstance(right, Symbol) or left.name in categories):
        return left.name, rg.compare_region(op, _code(left.name, right, categories))  # == or !=
    if isinstance(right, Feature) and isinstance(left, Symbol):
        return right.name, rg.compare_region(FLIPPED_OP[op], _code(right.name, left, categories))
    assert isinstance(left, Feature) and isinstance(right, Feature)
    a, b = left.name, right.name
    if a > b:
        a, b, op = b, a, FLIPPED_OP[op]
    return a + _PAIR + b, rg.compare_region(op, 0.0)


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
        if _PAIR in f[1]:
            a, b = pair_names(f[1])
            return a in case and b in case and rg.contains(f[2], float(case[a]) - float(case[b]))
        return f[1] in case and rg.contains(f[2], float(case[f[1]]))
    if kind == "&":
        return all(holds(p, case) for p in f[1])
    if kind == "|":
        return any(holds(p, case) for p in f[1])
    return bool(kind == "t")
