"""Flags a Boolean feature compared with a number, a number feature tested bare, or a category misused.

## What it does
Checks each use of a feature against its declared type: a Boolean (`@feature front bool`)
is tested bare (`front`, `NOT front`); a number is compared (`velocity > 0`). Without a
declaration, a feature used both ways in one file is reported where it departs from its
first use. A comparison of a Boolean with a number gets the equivalent Boolean test as fix.
A category (`@feature weather category {sunny, rain, snow}`) is compared with `==`, `!=` or
`in {...}` and its own values: ordering it (`weather < rain`), naming a value it does not
have (`weather == hail`), comparing it with a number or testing it bare is flagged here.

## Why is this bad?
`velocity` alone is true for every non-zero velocity, which is rarely what was meant;
`front > 0.5` works only by accident of how true and false compare with numbers. Both hide
the author's intent from the reader and from the checks that reason about types.

## Example
```rdr
@env rdrkit/SelfDrivingCar-v0
IF 1==1 : EXPLORE
  IF front == 1 : DECELERATE
```

Use instead:
```rdr
@env rdrkit/SelfDrivingCar-v0
IF 1==1 : EXPLORE
  IF front : DECELERATE
```
"""

from __future__ import annotations

from collections.abc import Iterator

from rdrkit.conditions import Compare, Feature, FeatureTest, Member, Number, Symbol
from rdrkit.errors import did_you_mean
from rdrkit.kb import FeatureSpec
from rdrkit.lint import regions as rg
from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Edit, Finding, Fix
from rdrkit.lint.rule import Rule, Sample

__all__ = ["RULE"]


def _boolean_form(c: Compare, name: str) -> str:
    _, op, k = c.normalised()
    meet = rg.intersect(rg.BOOLEAN, rg.compare_region(op, k))
    if meet == rg.BOOLEAN:
        return "TRUE"
    if not meet:
        return "FALSE"
    return name if rg.contains(meet, 1.0) else f"NOT {name}"


def _values(c: Compare | Member) -> list[Symbol | Feature | Number]:
    """The values a category test names (the right-hand side, or the set's items)."""
    if isinstance(c, Member):
        return list(c.items)
    return [c.right] if isinstance(c.right, (Symbol, Feature)) else []


def _category_findings(ctx: LintContext, c: Compare | Member, spec: FeatureSpec) -> Iterator[Finding]:
    """A category test that orders, or names a value the category does not have."""
    name, values = spec.name, spec.categories or ()
    if isinstance(c, Compare) and c.op not in ("==", "!="):
        other = _values(c)[0].name if _values(c) else values[0]  # type: ignore[union-attr]  # a category's values are Symbols
        yield Finding.at(
            RULE,
            ctx.file,
            c.span,
            f"'{name}' is a category: {c.op} compares numbers, and categories have no order",
            help=f"compare a category with ==, != or in {{...}}: `{name} == {other}`",
        )
    for v in _values(c):
        if isinstance(v, Number):
            yield Finding.at(
                RULE,
                ctx.file,
                v.span or c.span,
                f"'{name}' is a category ({', '.join(values)}); {v.text} is a number",
                help=f"name the category: `{name} in {{{values[0] if values else '...'}}}`",
            )
        elif v.name not in values:
            guess = did_you_mean(v.name, values)
            yield Finding.at(
                RULE,
                ctx.file,
                v.span or c.span,
                f"{v.name} is not a category of '{name}' in {ctx.schema.origin} ({', '.join(values)})",
                fix=_value_fix(ctx, name, v.name, guess) if guess else None,
                help=f"did you mean {guess}?" if guess else f"its categories are {', '.join(values)}",
            )


def _value_fix(ctx: LintContext, feature: str, bad: str, guess: str) -> Fix | None:
    """Replace every ``bad`` value of ``feature`` with ``guess`` (a guess: unsafe), not only this one."""
    spans = [
        v.span
        for _, syntax, _, name, kind in ctx.uses
        if kind == "category" and name == feature
        for v in _values(syntax)
        if not isinstance(v, Number) and v.name == bad
    ]
    known = [s for s in spans if s is not None]
    if not known or len(known) != len(spans):
        return None
    edits = tuple(Edit(s.line, s.column, s.end_line, s.end_column, guess) for s in known)
    return Fix(
        f"replace every '{bad}' of {feature} with '{guess}'", edits, safe=False, renames=((bad, guess),)
    )


def _mismatch(ctx: LintContext, syntax: object, name: str, kind: str, expected: str, where: str) -> Finding:
    """A use of a feature of one type as another, where one of them is a category."""
    said = {"category": "a category", "number": "a number", "bool": "Boolean"}
    use = {
        "category": "compared with category values",
        "number": "compared with a number",
        "bool": "tested as a Boolean",
    }
    help = (
        "compare a category with ==, != or in {...} and one of its values"
        if expected == "category"
        else "only a category feature is compared with values by name"
    )
    return Finding.at(
        RULE,
        ctx.file,
        syntax.span,  # type: ignore[attr-defined]  # every use is a piece of syntax
        f"'{name}' is {use[kind]}, but it is {said[expected]} {where}",
        help=help,
    )


def check(ctx: LintContext) -> Iterator[Finding]:
    declared = ctx.schema.features or {}
    first_use: dict[str, str] = {}
    for _, syntax, _, name, kind in ctx.uses:
        spec = declared.get(name)
        expected = spec.type if spec is not None else first_use.setdefault(name, kind)
        if kind == expected:
            if kind == "category" and spec is not None:
                yield from _category_findings(ctx, syntax, spec)
            continue
        where = f"in {ctx.schema.origin}" if spec else "by its first use in this file"
        if "category" in (kind, expected) or not (isinstance(syntax, (Compare, FeatureTest))):
            yield _mismatch(ctx, syntax, name, kind, expected, where)
            continue
        if kind == "number" and not syntax.numeric:  # type: ignore[union-attr]  # a Compare
            yield _mismatch(ctx, syntax, name, kind, expected, where)
            continue
        if kind == "number" and isinstance(syntax, Compare):
            better = _boolean_form(syntax, name)
            fix = Fix.replacing(syntax.span, better, f"write it as `{better}`", booleans=(name,))
            yield Finding.at(
                RULE,
                ctx.file,
                syntax.span,
                f"'{name}' is compared with a number, but it is Boolean {where}",
                fix=fix,
                help=f"test a Boolean bare or negated: `{better}`",
            )
        else:
            yield Finding.at(
                RULE,
                ctx.file,
                syntax.span,
                f"'{name}' is tested as a Boolean, but it is a number {where}",
                help=f"a bare name tests a Boolean; compare the number instead, e.g. `{name} > 0`",
            )


RULE = Rule(
    code="RDR203",
    name="type-mismatch",
    severity="error",
    summary="a Boolean compared with a number, or a number tested as a Boolean",
    doc=__doc__,
    check=check,
    samples=(
        Sample("@env rdrkit/SelfDrivingCar-v0\nIF 1==1 : EXPLORE\n  IF front == 1 : DECELERATE\n", (3,)),
        Sample("@env rdrkit/SelfDrivingCar-v0\nIF 1==1 : EXPLORE\n  IF front : DECELERATE\n"),
        Sample("IF 1==1 : EXPLORE\n  IF velocity : GO RIGHT\n", (2,), env="rdrkit/MountainCar-v0"),
        Sample("IF 1==1 : EXPLORE\n  IF wet : GO LEFT\n    IF wet > 0 : GO RIGHT\n", (3,)),
        Sample("IF 1==1 : EXPLORE\n  IF wet : GO LEFT\n    IF NOT wet : GO RIGHT\n"),
        Sample("@feature w category {dry, wet}\nIF 1==1 : EXPLORE\n  IF w in {wet} AND w != dry : GO LEFT\n"),
        Sample("@feature w category {dry, wet}\nIF 1==1 : EXPLORE\n  IF w == damp : GO LEFT\n", (3,)),
        Sample("@feature w category {dry, wet}\nIF 1==1 : EXPLORE\n  IF w not in {wet, 2} : GO LEFT\n", (3,)),
        Sample("@feature w category {dry, wet}\nIF 1==1 : EXPLORE\n  IF w : GO LEFT\n", (3,)),
        Sample("@feature w category {dry, wet}\nIF 1==1 : EXPLORE\n  IF w > 1 : GO LEFT\n", (3,)),
        Sample("@feature w number\nIF 1==1 : EXPLORE\n  IF w in {wet} : GO LEFT\n", (3,)),
    ),
)
