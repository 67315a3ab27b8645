"""What every rule sees of one file: its text, its tree, the schema it is checked against.

The schema comes from, in order: the live environment (``validate --env``), the file's own
header declarations, the environment the header names (``rdrkit.envs.schemas``, pure
Python). Expensive facts (the reasoning domain, the tree analysis) are computed once, on
first use, and shared by the rules that need them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

from rdrkit.conditions import (
    And,
    Compare,
    Condition,
    Feature,
    FeatureTest,
    Group,
    Member,
    Not,
    Or,
    Span,
    Symbol,
    walk,
)
from rdrkit.errors import RdrSyntaxError
from rdrkit.kb import ConclusionSpec, FeatureSpec, KnowledgeBase, Node
from rdrkit.lint import regions as rg
from rdrkit.lint.reasoning import Domain

__all__ = ["LintSchema", "LintContext", "schema_of"]


@dataclass(frozen=True)
class LintSchema:
    """The features and conclusions a file may use, and where that knowledge came from.

    ``features``/``conclusions`` are None when nothing declares them (no check is made).
    ``origin`` names the source for messages: ``"the header"`` or an environment id.
    """

    features: dict[str, FeatureSpec] | None = None
    conclusions: dict[str, ConclusionSpec] | None = None
    no_advice: str = "EXPLORE"
    origin: str = "the header"
    env_id: str | None = None


def runs_code(env_id: str) -> bool:
    """Whether resolving ``env_id`` would import a module not imported yet (``module:Id``)."""
    import sys

    module = env_id.split(":", 1)[0] if ":" in env_id else ""
    return bool(module) and all(p.isidentifier() for p in module.split(".")) and module not in sys.modules


def _env_schema(env_id: str | None, *, from_file: bool = False) -> Any:
    # Rules are data: an ``@env module:Id`` in a file being linted or checked is not imported
    # (that would run the module's code); the header's own declarations are its schema then.
    # ``--env`` on the command line, and the commands that run the env, do import it.
    if not env_id or (from_file and runs_code(env_id)):
        return None
    from rdrkit.envs.schemas import schema_for
    from rdrkit.errors import RdrValueError

    try:
        return schema_for(env_id)
    except RdrValueError:
        return None


def schema_of(kb: KnowledgeBase, env_id: str | None = None) -> LintSchema:
    """The schema to lint ``kb`` against (``env_id``: the live environment, authoritative)."""
    header = kb.header
    env = _env_schema(env_id)
    if env is not None:
        return LintSchema(
            {f.name: f for f in env.features},
            {c.name: c for c in env.conclusions},
            env.no_advice,
            f"the live {env.env_id}",
            env.env_id,
        )
    features = {f.name: f for f in header.features} or None
    conclusions = {c.name: c for c in header.conclusions} or None
    named = _env_schema(header.env, from_file=True)
    origin = "the header"
    if named is not None and features is None:
        features, origin = {f.name: f for f in named.features}, f"{named.env_id} (@env)"
    if named is not None and conclusions is None:
        conclusions = {c.name: c for c in named.conclusions}
    return LintSchema(features, conclusions, header.no_advice_conclusion, origin, header.env)


@dataclass
class LintContext:
    """One file under lint: ``kb`` is None when it did not parse."""

    file: str
    text: str
    kb: KnowledgeBase | None
    schema: LintSchema = field(default_factory=LintSchema)
    env_id: str | None = None  # set by ``validate --env``
    syntax_error: RdrSyntaxError | None = None

    @cached_property
    def lines(self) -> list[str]:
        from rdrkit.syntax import source_lines

        return source_lines(self.text)

    def line(self, number: int) -> str:
        return self.lines[number - 1] if 0 < number <= len(self.lines) else ""

    @cached_property
    def uses(self) -> list[tuple[Any, ...]]:
        """Every use of a feature, in file order: (node, syntax, named, name, kind).

        ``kind`` is ``"bool"`` for a bare test (``syntax`` and ``named`` the ``FeatureTest``),
        ``"number"`` for a comparison with a number or between two features (``syntax`` the
        ``Compare``, ``named`` its ``Feature``), or ``"category"`` for a test against category
        values (``weather == rain``, ``weather in {rain, snow}``: the value is no use).
        Collected once: several rules read it.
        """
        out: list[tuple[Any, ...]] = []
        add = out.append
        categories = {n for n, spec in (self.schema.features or {}).items() if spec.categories is not None}
        for _, node in self.nodes:
            # ``walk``'s order (parents first, operands left to right), written out: this runs
            # once per condition of the file, on every ``check``.
            stack = [node.condition]
            while stack:
                c = stack.pop()
                if isinstance(c, Compare):
                    left, right = c.left, c.right
                    if isinstance(left, Feature):
                        if isinstance(right, Symbol) or (
                            isinstance(right, Feature) and left.name in categories
                        ):
                            add((node, c, left, left.name, "category"))  # right: one of its values
                            continue
                        add((node, c, left, left.name, "number"))
                    if isinstance(right, Feature):
                        add((node, c, right, right.name, "number"))
                elif isinstance(c, Member):
                    named = any(isinstance(i, Symbol) for i in c.items)
                    add((node, c, c.feature, c.feature.name, "category" if named else "number"))
                elif isinstance(c, (And, Or)):
                    stack.extend(reversed(c.operands))
                elif isinstance(c, FeatureTest):
                    add((node, c, c, c.name, "bool"))
                elif isinstance(c, Not):
                    stack.append(c.operand)
                elif isinstance(c, Group):
                    stack.append(c.inner)
        return out

    @cached_property
    def usage(self) -> dict[str, set[str]]:
        """How each feature is used in the tree: ``"number"`` (compared) and/or ``"bool"`` (tested)."""
        out: dict[str, set[str]] = {}
        for *_, name, kind in self.uses:
            out.setdefault(name, set()).add(kind)
        return out

    @cached_property
    def nodes(self) -> list[tuple[str, Node]]:
        return [] if self.kb is None else list(self.kb.nodes())

    @cached_property
    def domain(self) -> Domain:
        """The values each feature can take: declared ranges, value sets, Booleans.

        An undeclared feature that is only ever tested bare is taken to be Boolean.
        """
        declared = list((self.schema.features or {}).values())
        inferred = [
            n
            for n, kinds in self.usage.items()
            if kinds == {"bool"} and n not in (self.schema.features or {})
        ]
        return Domain.from_specs(declared, inferred, self._inferred_categories())

    def _inferred_categories(self) -> dict[str, tuple[str, ...]]:
        """An undeclared feature tested only against category values: the values the file
        names, and one more that it does not (``other``), so that no test is taken to cover
        every case."""
        declared = self.schema.features or {}
        named: dict[str, dict[str, None]] = {}
        for _, c, _, name, kind in self.uses:
            if kind != "category" or name in declared or self.usage.get(name) != {"category"}:
                continue
            values = named.setdefault(name, {})
            if isinstance(c, Member):
                values.update((i.name, None) for i in c.items if isinstance(i, Symbol))
            elif isinstance(c.right, (Symbol, Feature)):
                values[c.right.name] = None
        out = {}
        for name, values in named.items():
            other = next(f"other{i or ''}" for i in range(len(values) + 1) if f"other{i or ''}" not in values)
            out[name] = (*values, other)
        return out

    @cached_property
    def type_domain(self) -> Domain:
        """The domain from types alone (Booleans), without declared ranges or value sets."""
        d = self.domain
        return Domain({}, d.booleans, d.categories)

    @cached_property
    def analysis(self) -> Any:  # a TreeAnalysis, imported lazily
        from rdrkit.lint.paths import TreeAnalysis

        return TreeAnalysis(self.kb, self.domain)

    def source_of(self, obj: Any) -> str:
        """The text of a piece of syntax as written (wrapped lines joined), or as formatted."""
        span: Span | None = getattr(obj, "span", None)
        if span is not None and span.line <= len(self.lines):
            if span.line == span.end_line:
                return self.line(span.line)[span.column - 1 : span.end_column - 1]
            parts = [self.line(span.line)[span.column - 1 :]]
            parts += [self.line(n).strip() for n in range(span.line + 1, span.end_line)]
            parts.append(self.line(span.end_line)[: span.end_column - 1].strip())
            return " ".join(p.strip() for p in parts if p.strip())
        from rdrkit.lint.show import show_condition

        return show_condition(obj)

    def constant_comparisons(self, condition: Condition) -> list[tuple[Compare, bool]]:
        """The comparisons of a declared number feature that its range makes always true or false."""
        return [
            (c, t) for c in walk(condition) if isinstance(c, Compare) and (t := self._constant(c)) is not None
        ]

    def _constant(self, c: Compare) -> bool | None:
        """True/False when ``c`` is always true/false over its feature's declared range; else None."""
        if not isinstance(c, Compare) or not c.numeric:
            return None  # a set's values, two features, a category: not a bound on a range
        name, op, k = c.normalised()
        spec = (self.schema.features or {}).get(name) if name else None
        if (
            spec is None
            or name is None
            or spec.type != "number"
            or (spec.low is None and spec.high is None and not spec.values)
        ):
            return None
        have = self.domain.region(name)  # name is a feature: spec was found by it
        meet = rg.intersect(have, rg.compare_region(op, k))
        return bool(meet) if (not meet or meet == have) else None

    def unsat_core(self, condition: Condition) -> list[Condition]:
        """A minimal set of the condition's top-level AND parts that together cannot hold."""
        c = condition
        while isinstance(c, Group):
            c = c.inner
        parts: list[Condition] = list(c.operands) if isinstance(c, And) else [c]
        i = 0
        while i < len(parts) and len(parts) > 1:
            rest = parts[:i] + parts[i + 1 :]
            ctx = self.domain.top()
            for p in rest:
                ctx = ctx.assume(p)
            if not ctx.satisfiable:
                parts = rest
            else:
                i += 1
        return parts

    def block_lines(self, node: Node) -> tuple[int, int]:
        """The first and last line of a rule with its ``@cornerstone``/``@added`` lines."""
        assert node.span is not None  # lint reads parsed files: every node has its span
        first, last = node.span.line, node.span.end_line
        while last < len(self.lines) and self.line(last + 1).lstrip().startswith("@"):
            last += 1
        return first, last

    def cornerstone_span(self, node: Node) -> Span | None:
        """Where a rule's ``@cornerstone`` line is (the rule's own span when not found)."""
        if node.span is None:
            return None
        n = node.span.end_line + 1
        while n <= len(self.lines) and self.line(n).lstrip().startswith("@"):
            text = self.line(n)
            if text.lstrip().startswith("@cornerstone"):
                start = len(text) - len(text.lstrip()) + 1
                return Span(n, start, n, len(text.rstrip()) + 1)
            n += 1
        return node.span

    @cached_property
    def routes(self) -> dict[str, Any]:
        """Path -> ``CornerstoneRoute`` of every node that records a cornerstone."""
        from rdrkit.lint.cornerstones import route

        out = {}
        for f in self.analysis.facts:
            r = route(self.analysis, f)
            if r is not None:
                out[f.path] = r
        return out
