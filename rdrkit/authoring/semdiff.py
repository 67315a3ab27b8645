"""Where two knowledge bases classify differently: exact regions of the feature space.

Both trees are walked together over the feature space, with the lint package's exact
reasoning (``rdrkit.lint.reasoning``): a *context* is the conjunction of the conditions that
held or failed on the way down both trees. Where the two trees test the same condition they
branch together; elsewhere one tree is walked inside the other's context. Each reachable
pair of leaves whose conclusions differ is a region, with a witness case from the context's
solution box. Identical subtrees under the same conclusions are skipped whole (interned
structural signatures), so a reformatted or commented file costs one comparison per rule.

Two conclusions that both mean "no advice" (no rule held, or the no-advice conclusion of
each file) are alike: the agent gets no advice either way. When either tree is ``@kind
multiple``, the sets of conclusions are compared instead (``rdrkit.authoring.semdiff_multiple``).
"""

from __future__ import annotations

from dataclasses import dataclass

from rdrkit.conditions import FeatureTest, features_read, resolve_categories, walk
from rdrkit.errors import RdrValueError
from rdrkit.kb import Case, FeatureSpec, KnowledgeBase, Node
from rdrkit.lint import regions as rg
from rdrkit.lint.formulas import compile_condition
from rdrkit.lint.reasoning import Context, Domain, region_of_spec

__all__ = ["Change", "semantic_diff", "domain_for"]


@dataclass(frozen=True)
class Change:
    """One region where the trees disagree: a condition, a case in it, both conclusions, lines."""

    region: str
    witness: Case
    old: str
    new: str
    old_line: int | None
    new_line: int | None


def _declared(kb: KnowledgeBase) -> tuple[FeatureSpec, ...]:
    """A header's features, or those of the environment its ``@env`` names (as check reads it)."""
    if kb.header.features:
        return kb.header.features
    from rdrkit.authoring.schema import named_env_schema

    named = named_env_schema(kb.header.env)
    return () if named is None else tuple(named.features)


def _names(domain: Domain, *kbs: KnowledgeBase) -> list[str]:
    """The features the trees read, in order; a category's value is not one (``passenger == red``
    of a file that names its categories only through ``@env``)."""
    return list(
        dict.fromkeys(
            n
            for kb in kbs
            for _, node in kb.nodes()
            for n in features_read(resolve_categories(node.condition, domain.categories))
        )
    )


def domain_for(features: tuple[FeatureSpec, ...], *kbs: KnowledgeBase) -> Domain:
    """The feature space: ``features`` (or the headers' declarations, intersected), Booleans inferred.

    A feature no one declares that is only tested bare is a Boolean, as lint takes it.
    """
    regions: dict[str, rg.Region] = {}
    types: dict[str, set[str]] = {}
    specs = list(features) or [f for kb in kbs for f in _declared(kb)]
    categories: dict[str, tuple[str, ...]] = {}
    for spec in specs:
        if spec.categories is not None:
            # Two headers that name different values: every value either names is a case.
            have = categories.get(spec.name, ())
            categories[spec.name] = (*have, *(v for v in spec.categories if v not in have))
        r = (
            region_of_spec(spec)
            if spec.categories is None
            else rg.points([float(i) for i in range(len(categories[spec.name]))])
        )
        # Two headers that declare a feature differently (a widened range): the cases either
        # file allows are all cases the diff must cover.
        regions[spec.name] = (
            rg.union(regions[spec.name], r) if spec.name in regions and spec.categories is None else r
        )
        types.setdefault(spec.name, set()).add(spec.type)
        if not regions[spec.name]:
            raise RdrValueError(
                f"feature {spec.name!r} is declared with no possible value"
                + (f" ({spec.span.line}:{spec.span.column})" if spec.span else "")
            )
    booleans = {n for n, t in types.items() if t == {"bool"}}
    bare: set[str] = set()
    compared: set[str] = set()
    for kb in kbs:
        for _, node in kb.nodes():
            for c in walk(node.condition):
                if isinstance(c, FeatureTest):
                    bare.add(c.name)
                else:
                    compared.update(n for n in features_read(c) if not isinstance(c, FeatureTest))
    booleans.update(n for n in bare - compared if n not in regions)
    return Domain(regions, booleans, categories)


def _advice(kb: KnowledgeBase, node: Node | None) -> str | None:
    if node is None or node.conclusion == kb.no_advice:
        return None
    return node.conclusion


def _shown(kb: KnowledgeBase, node: Node | None) -> str:
    return kb.no_advice if node is None else node.conclusion


class _Signatures:
    """Exact structural identity of subtrees across both trees (same rules, same shape)."""

    def __init__(self, domain: Domain) -> None:
        self.domain = domain
        self.table: dict[tuple, int] = {}
        self.of: dict[int, int] = {}  # id(node) -> signature

    def formula(self, node: Node) -> tuple:
        return compile_condition(node.condition, True, self.domain.compiled)

    def add(self, kb: KnowledgeBase) -> None:
        for _, node in reversed(list(kb.nodes())):  # children before parents
            key = (
                self.formula(node),
                # What the rule advises, not its text: each file's own @no-advice is "no advice"
                # (the same subtree under two different @no-advice lines advises differently).
                _advice(kb, node),
                -1 if node.true is None else self.of[id(node.true)],
                -1 if node.false is None else self.of[id(node.false)],
            )
            self.of[id(node)] = self.table.setdefault(key, len(self.table))

    def same(self, a: Node | None, b: Node | None) -> bool:
        if a is None or b is None:
            return a is b
        return self.of[id(a)] == self.of[id(b)]


def semantic_diff(
    old: KnowledgeBase, new: KnowledgeBase, features: tuple[FeatureSpec, ...] = ()
) -> list[Change]:
    """Every region where ``old`` and ``new`` conclude differently (empty: equivalent).

    Regions with the same pair of conclusions and rules are merged into one change (their
    conditions joined with OR); the witness is the first region's.
    """
    domain = domain_for(features, old, new)
    if old.header.multiple or new.header.multiple:
        from rdrkit.authoring.semdiff_multiple import multiple_diff

        return multiple_diff(old, new, domain, _names(domain, old, new))
    sigs = _Signatures(domain)
    sigs.add(old)
    sigs.add(new)
    names = _names(domain, old, new)
    found: dict[tuple, list] = {}
    # (context, old node, old last-held, new node, new last-held)
    stack: list[tuple[Context, Node | None, Node | None, Node | None, Node | None]] = [
        (domain.top(), old.root, None, new.root, None)
    ]
    while stack:
        ctx, o, oc, n, nc = stack.pop()
        if _advice(old, oc) == _advice(new, nc) and sigs.same(o, n):
            # Same subtrees, same conclusion so far: they classify every case here alike
            # (when a rule below holds, both take the same one; when none does, both keep
            # what they had, and that is alike).
            continue
        if o is not None and n is not None and sigs.formula(o) == sigs.formula(n):
            for held in (False, True):
                sub = ctx.assume(o.condition, held)
                if sub.satisfiable:
                    if held:
                        stack.append((sub, o.true, o, n.true, n))
                    else:
                        stack.append((sub, o.false, oc, n.false, nc))
        elif o is not None:
            for held in (False, True):
                sub = ctx.assume(o.condition, held)
                if sub.satisfiable:
                    stack.append((sub, o.true, o, n, nc) if held else (sub, o.false, oc, n, nc))
        elif n is not None:
            for held in (False, True):
                sub = ctx.assume(n.condition, held)
                if sub.satisfiable:
                    stack.append((sub, o, oc, n.true, n) if held else (sub, o, oc, n.false, nc))
        elif _advice(old, oc) != _advice(new, nc):
            witness = ctx.witness(names)
            if witness is None:
                continue  # a region that holds no float holds no case: nothing differs there
            key = (id(oc), id(nc))
            if key not in found:
                found[key] = [oc, nc, [], witness]
            found[key][2].append(describe_context(ctx))
    out = []
    for oc, nc, regions, witness in found.values():
        region = regions[0] if len(regions) == 1 else " OR ".join(f"({r})" for r in regions)
        out.append(
            Change(
                region,
                witness,
                _shown(old, oc),
                _shown(new, nc),
                None if oc is None else oc.line,
                None if nc is None else nc.line,
            )
        )
    out.sort(key=lambda c: (c.old_line or 0, c.new_line or 0))
    return out


def describe_context(ctx: Context) -> str:
    """A context as a condition in the ``.rdr`` language (``TRUE`` when it constrains nothing)."""
    from rdrkit.authoring.regiontext import context_text

    return context_text(ctx)
