"""Exact reasoning over rule conditions: satisfiability, implication and witness cases.

Every comparison in the language tests one feature against a constant, so a condition is a
Boolean combination of *atoms* "feature lies in region" (``rdrkit.lint.regions``). A
condition is compiled to negation normal form (``rdrkit.lint.formulas``), atoms on the same feature inside one AND/OR
are merged into one region (so one-feature conditions never branch), and satisfiability is
decided by a complete DPLL-style search over the remaining ORs, narrowing a *box* (one
region per feature). Boolean features are the region ``{0, 1}`` and a bare test ``f`` is
``f != 0``: exactly how ``rdrkit.conditions.evaluate`` treats them.

A ``Context`` is the conjunction of what is known on the way to a node: the parent rules
that held (TRUE steps) and the negation of those that failed (FALSE steps). Contexts are
persistent, so a walk over a tree shares each parent's context with both children, and each
remembers a solution box that its children try first (most children need no search at all).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from rdrkit.conditions import Condition, features_read
from rdrkit.kb import Case, FeatureSpec, Value
from rdrkit.lint import regions as rg
from rdrkit.lint.formulas import (
    FALSE,
    TRUE,
    Box,
    Formula,
    compile_condition,
    holds,
    is_pair,
    pair_names,
    simplify,
)
from rdrkit.lint.regions import EVERYTHING, Region

__all__ = ["Domain", "Context", "compile_condition", "is_satisfiable", "implies", "witness"]


class Domain:
    """The values each feature can take: number ranges, finite value sets, Booleans.

    Features the domain does not know range over all numbers (or over ``{0, 1}`` when
    listed in ``booleans``).
    """

    def __init__(
        self,
        regions: Mapping[str, Region] | None = None,
        booleans: Iterable[str] = (),
        categories: Mapping[str, tuple[str, ...]] | None = None,
    ) -> None:
        self.regions: dict[str, Region] = dict(regions or {})
        self.booleans = frozenset(booleans)
        # A category feature's values are the codes 0, 1, ... of its categories, in order.
        self.categories: dict[str, tuple[str, ...]] = dict(categories or {})
        self.compiled: dict[Any, Any] = {"categories": self.categories}  # compile_condition's cache
        for name in sorted(self.booleans):  # sorted: a set's order changes with the hash seed
            self.regions.setdefault(name, rg.BOOLEAN)
        for name, values in self.categories.items():
            self.regions.setdefault(name, rg.points([float(i) for i in range(len(values))]))

    @classmethod
    def from_specs(
        cls,
        specs: Iterable[FeatureSpec],
        booleans: Iterable[str] = (),
        categories: Mapping[str, tuple[str, ...]] | None = None,
    ) -> Domain:
        """The domain a schema declares (ranges and value sets of numbers, Booleans, categories)."""
        regions: dict[str, Region] = {}
        bools = set(booleans)
        named = dict(categories or {})
        for spec in specs:
            regions[spec.name] = region_of_spec(spec)
            if spec.type == "bool":
                bools.add(spec.name)
            if spec.categories is not None:
                named[spec.name] = spec.categories
        return cls(regions, bools, named)

    def encode(self, case: Mapping[str, Value]) -> Mapping[str, Value]:
        """``case`` with its category values as their codes (-1 for a value not among them)."""
        if not self.categories or not any(isinstance(v, str) for v in case.values()):
            return case
        out: dict[str, Value] = {}
        for name, v in case.items():
            if isinstance(v, str):
                values = self.categories.get(name, ())
                v = float(values.index(v)) if v in values else -1.0
            out[name] = v
        return out

    def region(self, feature: str) -> Region:
        return self.regions.get(feature, EVERYTHING)

    def top(self) -> Context:
        """The context that knows nothing yet (the root of a tree is reached by every case)."""
        return Context(self, {}, None)


def region_of_spec(spec: FeatureSpec) -> Region:
    """The region a feature declaration allows (a category's: the codes of its values)."""
    if spec.type == "bool":
        return rg.BOOLEAN
    if spec.categories is not None:
        return rg.points([float(i) for i in range(len(spec.categories))])
    low = -rg.INF if spec.low is None else spec.low
    high = rg.INF if spec.high is None else spec.high
    bounds = rg.interval(low, high)
    return rg.intersect(rg.points(spec.values), bounds) if spec.values else bounds


def _solve(box: Box, goals: list[Formula], domain: Domain) -> Box | None:
    """A box in which every point satisfies all ``goals`` (None: there is none). Complete."""
    stack: list[tuple[Box, list[Formula]]] = [(box, goals)]
    while stack:
        box, work = stack.pop()
        box = dict(box)
        clauses: list[Formula] = []
        failed = False
        while work and not failed:
            narrowed = False
            for f in work:
                s = simplify(f, box, domain)
                if s == TRUE:
                    continue
                if s == FALSE:
                    failed = True
                    break
                if s[0] == "a":
                    box[s[1]] = rg.intersect(box.get(s[1]) or domain.region(s[1]), s[2])
                    narrowed = True
                elif s[0] == "&":
                    clauses.extend(s[1])
                    narrowed = True
                else:
                    clauses.append(s)
            work, clauses = (clauses, []) if narrowed else ([], clauses)
        if failed:
            continue
        if not clauses:
            return box
        pick, order = _branch(clauses)
        rest = clauses[:pick] + clauses[pick + 1 :]
        for alt in reversed(order):
            stack.append((box, rest + [alt]))
    return None


def _branch(clauses: list[Formula]) -> tuple[int, list[Formula]]:
    """Which OR to split, and its alternatives in the order to try them.

    The alternative shared by the most ORs goes first (it satisfies them all at once: along a
    FALSE chain of boxes, ``y <= 0`` may close thousands of ORs in one step); ties go to the
    shortest OR, as few alternatives fail fastest.
    """
    counts: dict[Formula, int] = {}
    for c in clauses:
        for alt in c[1]:
            counts[alt] = counts.get(alt, 0) + 1
    best = max(counts, key=counts.__getitem__)
    if counts[best] > 1:
        pick = min((i for i, c in enumerate(clauses) if best in c[1]), key=lambda i: len(clauses[i][1]))
    else:
        pick = min(range(len(clauses)), key=lambda i: len(clauses[i][1]))
    alts = list(clauses[pick][1])
    alts.sort(key=lambda a: -counts[a])
    return pick, alts


class Context:
    """What holds on the way to a node: a box of per-feature regions plus residual ORs.

    Immutable; ``assume`` returns a new context. ``satisfiable`` and ``witness`` are exact.
    """

    __slots__ = ("_added", "_parent", "_solution", "box", "clauses", "domain")

    def __init__(
        self,
        domain: Domain,
        box: Box | None,
        clauses: tuple[Any, ...] | None,
        parent: Context | None = None,
        added: Formula | None = None,
    ) -> None:
        self.domain = domain
        self.box = box
        self.clauses = clauses  # a cons list (formula, rest) of ORs, or None
        self._parent = parent
        self._added = added
        self._solution: Box | bool | None = False  # False: not solved yet

    def assume(self, condition: Condition, held: bool = True) -> Context:
        """This context and ``condition`` (held) or its negation (not held)."""
        return self.conjoin(compile_condition(condition, held, self.domain.compiled))

    def conjoin(self, f: Formula) -> Context:
        """This context and the formula ``f``."""
        if self.box is None:
            return self
        f = simplify(f, self.box, self.domain)
        if f == TRUE:
            return self
        box, clauses = dict(self.box), self.clauses
        pending = [f]
        while pending:
            p = pending.pop()
            if p == FALSE:
                return Context(self.domain, None, None)  # no case satisfies it
            if p[0] == "a":
                box[p[1]] = rg.intersect(box.get(p[1]) or self.domain.region(p[1]), p[2])
                if not box[p[1]]:
                    return Context(self.domain, None, None)
            elif p[0] == "&":
                pending.extend(p[1])
            elif p != TRUE:
                clauses = (p, clauses)
        return Context(self.domain, box, clauses, self, f)

    @property
    def satisfiable(self) -> bool:
        return self.solution() is not None

    def solution(self) -> Box | None:
        """A box of cases that all satisfy this context, or None when no case does."""
        if self._solution is not False:
            return self._solution  # type: ignore[return-value]  # not False: solved, so a Box or None
        if self.box is None:
            self._solution = None
            return None
        parent = self._parent
        result = None
        if parent is not None and isinstance(parent._solution, dict) and self._added is not None:
            # Try to stay inside the parent's solution: its residual ORs hold there already.
            base = dict(parent._solution)
            for feature, region in self.box.items():
                base[feature] = rg.intersect(base.get(feature) or self.domain.region(feature), region)
            if all(base.values()):
                result = _solve(base, [self._added], self.domain)
        if result is None:
            goals = []
            node = self.clauses
            while node is not None:
                goals.append(node[0])
                node = node[1]
            result = _solve(self.box, goals, self.domain)
        self._solution = result
        return result

    def holds_on(self, case: Mapping[str, Value]) -> bool:
        """Whether ``case`` (taken as lying in the domain) satisfies this context. Cheap: no search.

        False also when the case lacks a feature the context constrains.
        """
        if self.box is None:
            return False
        case = self.domain.encode(case)
        for feature, region in self.box.items():
            if is_pair(feature):
                if not _pair_holds(feature, region, case):
                    return False
                continue
            if feature not in case or not rg.contains(region, float(case[feature])):
                return False
        node = self.clauses
        while node is not None:
            if not holds(node[0], case):
                return False
            node = node[1]
        return True

    def seed(self, case: Mapping[str, Value]) -> bool:
        """Take ``case`` as this context's solution if it satisfies it (a known case saves a search).

        The case must give every feature the context or the domain constrains a value, all of
        them inside the domain; then the solution is the single point of the case (and so the
        witness is the case itself).
        """
        if self._solution is not False or self.box is None:
            return self._solution is not None and self._solution is not False
        point: Box = {}
        case = self.domain.encode(case)
        # In a fixed order (not a set's): the witness built from this point is printed.
        for feature in dict.fromkeys([*self.domain.regions, *self.box, *case]):
            if is_pair(feature):
                return False  # a pair's difference is no feature of the case: search instead
            if feature not in case:
                return False
            x = float(case[feature])
            if not rg.contains(self.domain.region(feature), x):
                return False
            point[feature] = ((x, True, x, True),)
        if not self.holds_on(case):
            return False
        self._solution = point
        return True

    def region(self, feature: str) -> Region:
        """The values ``feature`` can still take in this context (ignoring residual ORs)."""
        if self.box is None:
            return ()
        return self.box.get(feature) or self.domain.region(feature)

    def witness(self, features: Iterable[str] = ()) -> Case | None:
        """A concrete case satisfying this context: the domain's features, then ``features``."""
        box = self.solution()
        if box is None:
            return None
        names = dict.fromkeys([*self.domain.regions, *features, *(n for n in box if not is_pair(n))])
        values: dict[str, Value] = {}
        for name in names:
            x = rg.nice_point(box.get(name) or self.domain.region(name))
            if x is None:
                return None
            values[name] = bool(x) if name in self.domain.booleans else x
        if any(is_pair(n) for n in box):
            # A comparison of two features is reasoned about as their difference, a feature
            # of its own (docs/lint.md): the values above may not make it hold, so they are
            # mended where they can be and the case is given only when it does hold.
            values = _mend_pairs(box, values, self.domain)
            if not self.holds_on(values):
                return None
        return Case.of(self._decoded(values))

    def _decoded(self, values: dict[str, Value]) -> dict[str, Value]:
        for name, names in self.domain.categories.items():
            x = values.get(name)
            if isinstance(x, float) and x.is_integer() and 0 <= x < len(names):
                values[name] = names[int(x)]
        return values


def _context(context: Iterable[tuple[Condition, bool]], domain: Domain | None) -> Context:
    ctx = (domain or Domain()).top()
    for cond, held in context:
        ctx = ctx.assume(cond, held)
    return ctx


def is_satisfiable(
    condition: Condition, context: Iterable[tuple[Condition, bool]] = (), domain: Domain | None = None
) -> bool:
    """Whether some case satisfies ``condition`` and every (condition, held) step of ``context``."""
    return _context(context, domain).assume(condition).satisfiable


def implies(
    a: Condition, b: Condition, context: Iterable[tuple[Condition, bool]] = (), domain: Domain | None = None
) -> bool:
    """Whether every case satisfying ``a`` (and the context) satisfies ``b``."""
    return not _context(context, domain).assume(a).assume(b, False).satisfiable


def witness(
    condition: Condition, context: Iterable[tuple[Condition, bool]] = (), domain: Domain | None = None
) -> Case | None:
    """A concrete case satisfying ``condition`` and the context (None when there is none).

    It gives a value to every feature the domain knows and every feature the conditions read.
    """
    steps = list(context)
    names = [n for c in (condition, *(c for c, _ in steps)) for n in features_read(c)]
    return _context(steps, domain).assume(condition).witness(names)


def _pair_holds(feature: str, region: Region, case: Mapping[str, Value]) -> bool:
    a, b = pair_names(feature)
    if a not in case or b not in case:
        return False
    return rg.contains(region, float(case[a]) - float(case[b]))


def _mend_pairs(box: Box, values: dict[str, Value], domain: Domain) -> dict[str, Value]:
    """``values`` with each pair's first feature (else its second) moved so that the pair's
    difference lies in its region, where that keeps the feature in its own region."""
    out = dict(values)
    for name, region in box.items():
        if not is_pair(name):
            continue
        a, b = pair_names(name)
        if a not in out or b not in out or isinstance(out[a], (bool, str)) or isinstance(out[b], (bool, str)):
            continue
        if rg.contains(region, float(out[a]) - float(out[b])):
            continue
        d = rg.nice_point(region)
        if d is None:
            continue
        if rg.contains(box.get(a) or domain.region(a), float(out[b]) + d):
            out[a] = float(out[b]) + d
        elif rg.contains(box.get(b) or domain.region(b), float(out[a]) - d):
            out[b] = float(out[a]) - d
    return out
