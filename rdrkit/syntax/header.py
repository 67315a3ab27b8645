"""The meaning of header lines (``@title``, ``@feature`` ...) and ``@added`` provenance lines.

The grammar fixes their shape; this module checks what the shape cannot (a feature type is
``number`` or ``bool``, a range is low to high, nothing is given twice) and builds the
``Header`` and ``Provenance`` values, with located errors.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import Any

from lark import Token

from rdrkit.conditions import Span
from rdrkit.errors import RdrSyntaxError, did_you_mean
from rdrkit.kb import FEATURE_TYPES, Comments, ConclusionSpec, FeatureSpec, Header, Provenance
from rdrkit.syntax.postlex import SourceLines

__all__ = [
    "KINDS",
    "STOP",
    "Categories",
    "categories_of",
    "quoted_conclusion",
    "HeaderLine",
    "header_line",
    "build_header",
    "number",
    "provenance_from_items",
    "PROVENANCE_KEYS",
]

PROVENANCE_KEYS = ("by", "at", "episode", "step", "note")
_SINGLE = ("title", "description", "env", "source", "kind", "no-advice")
KINDS = ("single", "multiple")
STOP = "STOP"  # under @kind multiple, the conclusion of a stopping rule
# The canonical order of header lines (the formatter writes them so).
_ORDER = {
    "title": 0,
    "description": 1,
    "source": 2,
    "env": 3,
    "kind": 4,
    "feature": 5,
    "conclusion": 6,
    "no-advice": 7,
    "meta": 8,
}


@dataclass(slots=True)
class Categories:
    """The ``{a, b, c}`` of a category feature's line, as its NAME tokens (and its ``{``)."""

    names: list[Token]
    brace: Token


def categories_of(header: Header) -> dict[str, tuple[str, ...]]:
    """The header's category features: name -> its categories."""
    return {f.name: f.categories for f in header.features if f.categories is not None}


def quoted_conclusion(tok: Token, lines: SourceLines) -> str:
    """The label of a quoted conclusion (``"Iris-setosa"``); a located error for ``""``."""
    text = decode_string(tok, lines)
    if not text.strip():
        raise _fail(
            lines,
            "a conclusion is not empty",
            tok,
            hint='write a label between the quotes, e.g. "Iris-setosa"',
        )
    return text


@dataclass(slots=True)
class HeaderLine:
    """One parsed header line: its key (``feature:velocity``), field, value and where it is."""

    key: str
    field: str
    value: Any  # a str, FeatureSpec, ConclusionSpec or (key, value), by field
    line: int
    column: int


def _fail(lines: SourceLines, message: str, tok: Token, hint: str | None = None) -> RdrSyntaxError:
    return lines.error(message, (tok.line or 0), (tok.column or 0), (tok.end_column or 0), hint)


def decode_string(tok: Token, lines: SourceLines) -> str:
    """The text of a ``"..."`` token (JSON escapes: ``\\"``, ``\\\\``, ``\\n``, ``\\u00e9``)."""
    try:
        text: str = json.loads(tok.value)
    except ValueError:
        raise _fail(
            lines,
            "this string has an invalid escape",
            tok,
            hint='inside "...", write \\" for a quote, \\\\ for a backslash, \\n for a new line',
        ) from None
    if any(0xD800 <= ord(ch) <= 0xDFFF for ch in text):
        raise _fail(lines, "this string holds a lone surrogate escape", tok)
    return text


def number(tok: Token, lines: SourceLines) -> float:
    """The value of a NUMBER token; a located error for one too large for a float (1e999)."""
    value = float(tok.value)
    if not math.isfinite(value):
        raise _fail(lines, f"the number {tok.value} is too large", tok)
    return value


def header_line(field: str, c: list[Any], lines: SourceLines) -> HeaderLine:
    """Build the ``HeaderLine`` for one reduced header rule (its children ``c``)."""
    at: Token = c[0]
    if field in ("title", "description", "source"):
        return HeaderLine(field, field, decode_string(c[1], lines), (at.line or 0), (at.column or 0))
    if field == "env":
        return HeaderLine(field, field, c[1].value, (at.line or 0), (at.column or 0))
    if field == "kind":
        word: Token = c[1]
        if word.value not in KINDS:
            guess = did_you_mean(word.value, KINDS)
            raise _fail(
                lines,
                f"@kind is single or multiple, not {word.value}",
                word,
                hint=f"did you mean {guess}?"
                if guess
                else "write @kind multiple for multiple classification (MCRDR)",
            )
        return HeaderLine(field, field, word.value, (at.line or 0), (at.column or 0))
    if field == "no-advice":
        return HeaderLine(field, field, c[1].text, (at.line or 0), (at.column or 0))
    if field == "meta":
        return HeaderLine(
            f"meta:{c[1].value}",
            field,
            (c[1].value, decode_string(c[2], lines)),
            (at.line or 0),
            (at.column or 0),
        )
    if field == "conclusion":
        conclusion, _arrow, action_tok, text_tok = c[1:]
        action = None
        if action_tok is not None:
            if not action_tok.value.isdigit():
                raise _fail(
                    lines, f"an action is a whole number 0, 1, 2, ..., not {action_tok.value}", action_tok
                )
            action = int(action_tok.value)
        description = decode_string(text_tok, lines) if text_tok is not None else None
        span = Span((at.line or 0), (at.column or 0), conclusion.span.end_line, conclusion.span.end_column)
        conclusion_spec = ConclusionSpec(conclusion.text, action, description, span)
        return HeaderLine(
            f"conclusion:{conclusion_spec.name}", field, conclusion_spec, (at.line or 0), (at.column or 0)
        )
    assert field == "feature"
    name, kind, rng, values, bins_item, text_tok = c[1:]
    if kind.value not in FEATURE_TYPES:
        guess = did_you_mean(kind.value, FEATURE_TYPES)
        raise _fail(
            lines,
            f"a feature's type is category, number or bool, not {kind.value}",
            kind,
            hint=f"did you mean {guess}?" if guess else "write number, bool or category",
        )
    categories = _categories(name.value, kind, rng, values, bins_item, lines)
    if categories is not None:
        values = None
    low = high = None
    if rng is not None:
        low, high = number(rng[0], lines), number(rng[1], lines)
        if low > high:
            raise _fail(
                lines,
                f"the range [{rng[0].value}, {rng[1].value}] runs from high to low",
                rng[0],
                hint=f"write [{rng[1].value}, {rng[0].value}]",
            )
    allowed = values  # numbers already: see RdrTransformer.value_list
    if kind.value == "bool" and (rng is not None or values is not None):
        raise _fail(
            lines, f"{name.value} is a bool feature; only number features have a range or values", kind
        )
    bins = _bins(bins_item, name.value, kind.value, lines) if bins_item is not None else None
    description = decode_string(text_tok, lines) if text_tok is not None else None
    spec = FeatureSpec(
        name.value,
        kind.value,
        low,
        high,
        allowed,
        description,
        Span((at.line or 0), (at.column or 0), (name.end_line or 0), (name.end_column or 0)),
        bins,
        categories,
    )
    return HeaderLine(f"feature:{spec.name}", field, spec, (at.line or 0), (at.column or 0))


def _categories(
    feature: str, kind: Token, rng: Any, values: Any, bins_item: Any, lines: SourceLines
) -> tuple[str, ...] | None:
    """The categories of a feature line: ``{a, b}`` of names, for a category feature only."""
    named = isinstance(values, Categories)
    if kind.value != "category":
        if named:
            raise _fail(
                lines,
                f"{feature} is a {kind.value} feature; only a category feature has values by name",
                values.brace,
                hint=f"write @feature {feature} category {{...}}, or numbers between the braces",
            )
        return None
    if not named:
        where = values is None and rng is None
        raise _fail(
            lines,
            f"a category feature lists its values by name: @feature {feature} category {{a, b, c}}"
            if where
            else f"{feature} is a category feature; its values are names, not numbers or a range",
            kind,
            hint=f"write @feature {feature} category {{low, middle, high}}",
        )
    if rng is not None:
        raise _fail(lines, f"{feature} is a category feature; only number features have a range", rng[0])
    if bins_item is not None:
        raise _fail(lines, f"{feature} is a category feature; only number features have bins", bins_item[0])
    seen: dict[str, Token] = {}
    for tok in values.names:
        if tok.value in ("true", "false"):
            raise _fail(
                lines,
                f"{tok.value} is not a category name (true and false are Boolean values)",
                tok,
                hint=f"make {feature} a bool feature, or name the categories otherwise",
            )
        if tok.value in seen:
            raise _fail(lines, f"{tok.value} is a category of {feature} twice", tok)
        seen[tok.value] = tok
    return tuple(seen)


def _bins(item: tuple[Token, Token], feature: str, kind: str, lines: SourceLines) -> int:
    """The ``bins=N`` of a feature line: a whole number of bins >= 1, for a number feature."""
    key, count = item
    if key.value != "bins":
        guess = did_you_mean(key.value, ("bins",))
        raise _fail(
            lines,
            f"a feature line takes bins=N here, not {key.value}=",
            key,
            hint="did you mean bins?" if guess else "write bins=N (how many bins the tabular agents use)",
        )
    if not count.value.isdigit() or int(count.value) < 1:
        raise _fail(lines, f"bins is a whole number 1, 2, 3, ..., not {count.value}", count)
    if kind == "bool":
        raise _fail(lines, f"{feature} is a bool feature; only number features have bins", key)
    return int(count.value)


def build_header(items: list[HeaderLine], comments: list[Comments], lines: SourceLines) -> Header:
    """The ``Header`` of these lines; ``comments[i]`` are the comments of ``items[i]``."""
    seen: dict[str, HeaderLine] = {}
    fields: dict[str, Any] = {}  # the single-line fields: str values, checked by the grammar
    features: list[FeatureSpec] = []
    conclusions: list[ConclusionSpec] = []
    meta: list[tuple[str, str]] = []
    line_comments: list[tuple[str, Comments]] = []
    top = Comments()
    for i, (item, c) in enumerate(zip(items, comments, strict=False)):
        if item.key in seen:
            what = item.key.replace(":", " ", 1)
            raise lines.error(
                f"@{what} is given twice (first on line {seen[item.key].line})", item.line, item.column
            )
        seen[item.key] = item
        if i == 0 and c.leading:
            top, c = Comments(c.leading), Comments((), c.trailing, False)
        if c != Comments():
            line_comments.append((item.key, c))
        if item.field in _SINGLE:
            fields[item.field.replace("-", "_")] = item.value
        elif item.field == "feature":
            features.append(item.value)
        elif item.field == "conclusion":
            conclusions.append(item.value)
        else:
            meta.append(item.value)
    if fields.get("kind") == "multiple":
        for item in items:
            named = (
                item.value.name
                if item.field == "conclusion"
                else item.value
                if item.field == "no-advice"
                else None
            )
            if named == STOP:
                raise lines.error(
                    "under @kind multiple, STOP is the stopping rule's conclusion (it gives none), "
                    "so it is not declared",
                    item.line,
                    item.column,
                    hint="delete this line; a rule concluding STOP needs no @conclusion",
                )
    # The line that comes first in canonical order is written right under the top comments,
    # so its own leading comments read back as top comments: keep them there from the start.
    first = min(range(len(items)), key=lambda i: (_ORDER[items[i].field], i)) if items else 0
    if first:
        kept = []
        for key, c in line_comments:
            if key == items[first].key:
                top = Comments(top.leading + c.leading)
                c = Comments((), c.trailing, False)
            if c != Comments():
                kept.append((key, c))
        line_comments = kept
    # In the order the lines are written canonically, so that a header read from a file whose
    # lines stand in another order equals the one read back from its formatted text.
    place = {item.key: (_ORDER[item.field], i) for i, item in enumerate(items)}
    line_comments.sort(key=lambda kc: place[kc[0]])
    return Header(
        features=tuple(features),
        conclusions=tuple(conclusions),
        meta=tuple(meta),
        comments=top,
        line_comments=tuple(line_comments),
        **fields,
    )


def provenance_from_items(
    line: int, column: int, pairs: list[tuple[str, int, str, int]], lines: SourceLines
) -> Provenance:
    """The ``Provenance`` of an ``@added key=value ...`` line at ``line``, ``column``.

    ``pairs`` holds (key, its column, the value as written, its column); a value in quotes is
    a JSON string.
    """
    values: dict[str, Any] = {}  # Provenance's fields: str, or int for episode and step
    for key, key_col, raw, raw_col in pairs:
        if key not in PROVENANCE_KEYS:
            guess = did_you_mean(key, PROVENANCE_KEYS)
            raise lines.error(
                f"@added has no field {key!r} (it has {', '.join(PROVENANCE_KEYS)})",
                line,
                key_col,
                key_col + len(key),
                f"did you mean {guess}?" if guess else None,
            )
        if key in values:
            raise lines.error(f"@added gives {key} twice", line, key_col, key_col + len(key))
        if raw.startswith('"'):
            text = decode_string(Token("STRING", raw, None, line, raw_col, line, raw_col + len(raw)), lines)
        else:
            text = raw
        if key in ("episode", "step"):
            if not text.isdigit():
                raise lines.error(f"{key} is a whole number, not {text!r}", line, raw_col, raw_col + len(raw))
            values[key] = int(text)
        else:
            values[key] = text
    if "by" not in values:
        raise lines.error(
            "@added needs by=... (who or what added the rule: paper, user:alice, sim:MC-FULL)",
            line,
            column,
            column + len("@added"),
        )
    return Provenance(**values)
