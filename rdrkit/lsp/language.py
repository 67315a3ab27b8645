"""Hover, completion and the outline of a document, from its ``Analysis``.

Each function answers in rdrkit's positions (1-based lines and character columns) and plain
values; ``rdrkit.lsp.server`` turns them into protocol messages.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from rdrkit.kb import FeatureSpec, KnowledgeBase, Node
from rdrkit.lsp.analysis import Analysis

__all__ = ["hover", "completions", "Symbol", "symbols", "MAX_NESTING"]

#: Outline levels nested as such; deeper rules are listed flat under their level-50 ancestor,
#: so a tree thousands of rules deep still makes a message editors (and JSON) can take.
MAX_NESTING = 50

_WORD = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_-]*")
KEYWORDS = ("AND", "OR", "NOT", "TRUE", "FALSE")


def _word_at(line: str, column: int) -> str | None:
    for m in _WORD.finditer(line):
        if m.start() <= column - 1 <= m.end():  # the cursor stands before character ``column``
            return m.group().rstrip("-")
    return None


def hover(analysis: Analysis, line: int, column: int) -> str | None:
    """Markdown for the feature under the cursor, or else for the rule on the cursor's line."""
    text = analysis.lines[line - 1] if 1 <= line <= len(analysis.lines) else ""
    word = _word_at(text, column)
    features = analysis.schema.features or {}
    if word in features and not text.lstrip().startswith(("@cornerstone", "@added")):
        return _feature_hover(features[word], analysis.schema.origin)
    owner = _category_of_value(text, column, word, features)
    if owner is not None:
        values = ", ".join(owner.categories or ())
        return f"**{word}**: a value of the category **{owner.name}** ({values})\n\n_declared by {analysis.schema.origin}_"
    kind = _HEADER_KIND.match(text.strip())
    if kind is not None and text.strip().split()[-1] in _KINDS:
        name = text.strip().split()[-1]
        return f'**@kind {name}**: {_KINDS[name]}\n\n(docs/language.md, "Multiple classification")'
    found = analysis.rule_at(line)
    return None if found is None else _rule_hover(analysis, *found)


def _category_of_value(
    text: str, column: int, word: str | None, features: dict[str, FeatureSpec]
) -> FeatureSpec | None:
    """The category feature whose value ``word`` is at ``column`` (``rain`` in ``weather ==
    rain``, ``weather in {snow, rain}`` or ``@cornerstone weather=rain``), or None."""
    if word is None:
        return None
    owner = _value_context(text[: column - 1] + "\uffff", features)
    if owner is None:
        owner = _value_context(text[: max(0, text.find(word, max(0, column - 1 - len(word))))], features)
    return owner if owner is not None and word in (owner.categories or ()) else None


# Where a category's value is typed: after `weather ==` / `!=`, inside `weather in {...}` or
# `not in {...}`, and after `weather=` on a cornerstone line.
_VALUE_AFTER = (
    re.compile(r"([a-z][a-z0-9_-]*)\s*(?:==|!=)\s*[a-z0-9_-]*\uffff?$"),
    re.compile(r"([a-z][a-z0-9_-]*)\s+(?:not\s+)?in\s*\{[^}]*\uffff?$"),
    re.compile(r"@cornerstone\b.*?([a-z][a-z0-9_-]*)\s*=\s*[a-z0-9_-]*\uffff?$"),
)


# The header's words: `@kind single|multiple`, `@feature NAME number|bool|category`.
_HEADER_KIND = re.compile(r"@kind\s+[a-z]*$")
_HEADER_TYPE = re.compile(r"@feature\s+[a-z][a-z0-9_-]*\s+[a-z]*$")
_KINDS = {
    "single": "single classification: a binary tree (the default)",
    "multiple": "multiple classification (MCRDR): every child is an exception",
}
_TYPES = {
    "number": "a number feature: [low, high], {values}, bins=N",
    "bool": "a Boolean feature",
    "category": "a category feature: {value, value, ...} by name",
}
# Right after a feature's name in a condition (`IF weather |`): a category's four tests.
_AFTER_FEATURE = re.compile(r"(?:(?:^IF|\bAND|\bOR|\bNOT)\s+|\(\s*)([a-z][a-z0-9_-]*)\s+$")
_CATEGORY_TESTS = ("==", "!=", "in {", "not in {")


def _value_context(before: str, features: dict[str, FeatureSpec]) -> FeatureSpec | None:
    """The category feature whose value the text ``before`` the cursor is about to name."""
    for pattern in _VALUE_AFTER:
        m = pattern.search(before)
        if m is not None:
            spec = features.get(m.group(1))
            if spec is not None and spec.categories is not None:
                return spec
    return None


def _feature_hover(spec: FeatureSpec, origin: str) -> str:
    if spec.type == "bool":
        kind = "Boolean (true or false)"
    elif spec.categories is not None:
        kind = "category, values " + ", ".join(spec.categories)
    else:
        kind = "number"
        if spec.low is not None or spec.high is not None:
            low = "-inf" if spec.low is None else f"{spec.low:g}"
            high = "inf" if spec.high is None else f"{spec.high:g}"
            kind += f", range [{low}, {high}]"
        if spec.values:
            kind += ", values " + ", ".join(f"{v:g}" for v in spec.values)
    out = [f"**{spec.name}**: {kind}"]
    if spec.description:
        out.append(spec.description)
    out.append(f"_declared by {origin}_")
    return "\n\n".join(out)


def _rule_hover(analysis: Analysis, path: str, node: Node) -> str:
    from rdrkit.syntax import format_case, format_conclusion, format_condition

    multiple = analysis.kb is not None and analysis.kb.header.multiple
    where = "the root" if not path else f"path {path} ({_role(path, multiple)})"
    out = [
        f"**IF {format_condition(node.condition)} : {format_conclusion(node.conclusion)}**",
        f"Rule at {where}.",
    ]
    if node.cornerstone is not None:
        out.append(f"Cornerstone: `{format_case(node.cornerstone)}`")
    else:
        out.append("Cornerstone: none (the root needs none)" if not path else "Cornerstone: none recorded")
    p = node.provenance
    if p is not None:
        parts = [f"by {p.by}"] + [
            f"{k} {v}" for k, v in (("at", p.at), ("episode", p.episode), ("step", p.step)) if v is not None
        ]
        out.append("Added " + ", ".join(parts) + (f" ({p.note})" if p.note else ""))
    total = analysis.cornerstones
    n = analysis.cornerstone_counts[path]
    if multiple and node.conclusion == "STOP":
        out.append("A stopping rule: where it holds, its parent's conclusion is withdrawn and none given.")
    else:
        out.append(
            f"Classifies {n} of the knowledge base's {total} cornerstone case{'s' if total != 1 else ''}."
        )
    return "\n\n".join(out)


def _role(path: str, multiple: bool = False) -> str:
    if multiple:
        return "an exception of its parent; every sibling is tried too"
    return "the exception of its parent" if path.endswith("T") else "the alternative to its parent"


@dataclass(frozen=True)
class Completion:
    """A completion item: the text, what it is (feature, conclusion, keyword, value), a detail line."""

    label: str
    kind: str
    detail: str = ""


def completions(analysis: Analysis, line: int, column: int) -> list[Completion]:
    """What may be typed at the cursor: features inside a condition, conclusions after ``:``,
    a category's values after ``weather ==``, inside ``weather in {`` and after ``weather=``."""
    text = analysis.lines[line - 1][: column - 1] if 1 <= line <= len(analysis.lines) else ""
    from rdrkit.syntax import format_conclusion

    schema = analysis.schema
    owner = _value_context(text, schema.features or {})
    if owner is not None:  # weather == |, weather in {rain, |, @cornerstone weather=|
        return [Completion(v, "value", f"a value of {owner.name}") for v in owner.categories or ()]
    # A label that is not upper-case words is typed in quotes, as the language writes it.
    conclusions = [
        Completion(
            format_conclusion(name),
            "conclusion",
            "no advice" if name == schema.no_advice else _action(spec.action),
        )
        for name, spec in (schema.conclusions or {}).items()
    ] or [
        Completion(format_conclusion(c), "conclusion", "used in this tree")
        for c in _used_conclusions(analysis.kb)
    ]
    if all(c.label != format_conclusion(schema.no_advice) for c in conclusions):
        conclusions.append(Completion(format_conclusion(schema.no_advice), "conclusion", "no advice"))
    if analysis.kb is not None and analysis.kb.header.multiple:
        conclusions.append(
            Completion("STOP", "conclusion", "a stopping rule: withdraws its parent's conclusion")
        )
    stripped = text.lstrip()
    if _HEADER_KIND.match(stripped):
        return [Completion(k, "keyword", _KINDS[k]) for k in _KINDS]
    if _HEADER_TYPE.match(stripped):
        return [Completion(t, "keyword", d) for t, d in _TYPES.items()]
    if stripped.startswith("@"):
        return conclusions if stripped.startswith("@no-advice") else []
    m = _AFTER_FEATURE.search(stripped)
    if m is not None and ":" not in stripped:
        spec = (schema.features or {}).get(m.group(1))
        if spec is not None and spec.categories is not None:  # no order: only these four tests
            return [Completion(t, "keyword", f"{spec.name} {t} ...") for t in _CATEGORY_TESTS]
    if ":" in stripped:
        return conclusions
    features = [
        Completion(f.name, "feature", f.type + ("" if f.description is None else f": {f.description}"))
        for f in (schema.features or {}).values()
    ]
    return features + [Completion(k, "keyword") for k in KEYWORDS] + conclusions


def _action(action: int | None) -> str:
    return "" if action is None else f"action {action}"


def _used_conclusions(kb: KnowledgeBase | None) -> tuple[str, ...]:
    return kb.conclusions() if kb is not None else ()


@dataclass
class Symbol:
    """One entry of the outline: a rule (its children are its exceptions and alternative)."""

    name: str
    detail: str
    kind: str  # "rule" | "header" | "feature" | "conclusion"
    line: int
    column: int
    end_line: int
    end_column: int
    children: list[Symbol] = field(default_factory=list)


def symbols(analysis: Analysis) -> list[Symbol]:
    """The outline: the header's features and conclusions, then the tree of rules."""
    from rdrkit.syntax import format_condition

    kb = analysis.kb
    if kb is None:
        return []
    out: list[Symbol] = []
    header = [
        Symbol(f.name, f.type, "feature", *_span(f.span)) for f in kb.header.features if f.span is not None
    ] + [
        Symbol(c.name, _action(c.action), "conclusion", *_span(c.span))
        for c in kb.header.conclusions
        if c.span
    ]
    if header:
        first, last = header[0], max(header, key=lambda s: s.end_line)
        out.append(Symbol("header", "", "header", first.line, 1, last.end_line, last.end_column, header))
    made: dict[str, Symbol] = {}
    multiple = kb.header.multiple
    for path, node in analysis.nodes:  # parents come first
        if node.span is None:
            continue
        detail = "root" if not path else ("TRUE child" if path.endswith("T") else "FALSE child")
        if multiple and path:
            detail = "exception"
        sym = Symbol(
            f"IF {format_condition(node.condition)} : {node.conclusion}", detail, "rule", *_span(node.span)
        )
        made[path] = sym
        if multiple:
            parent = made.get(_outline_parent(kb, path)) if path else None
        else:
            parent = made.get(path[: min(len(path) - 1, MAX_NESTING - 1)]) if path else None
        (out if parent is None else parent.children).append(sym)
    return out


def _outline_parent(kb: KnowledgeBase, path: str) -> str:
    """Under ``@kind multiple``: the rule a rule is an exception of, at most ``MAX_NESTING`` deep."""
    from rdrkit.multiple import parent_path

    parent = parent_path(path) or ""
    while kb.level(parent) > MAX_NESTING - 1:
        parent = parent_path(parent) or ""
    return parent


def _span(span) -> tuple[int, int, int, int]:
    return span.line, span.column, span.end_line, span.end_column
