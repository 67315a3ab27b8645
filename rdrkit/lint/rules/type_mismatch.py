"""Flags a Boolean feature compared with a number, or a number feature tested bare.

## What it does
Checks each use of a feature against its declared type: a Boolean (`@feature front bool`)
is tested bare (`front`, `NOT front`); a number is compared (`velocity > 0`). Without a
declaration, a feature used both ways in one file is reported where it departs from its
first use. A comparison of a Boolean with a number gets the equivalent Boolean test as fix.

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

from rdrkit.conditions import Compare
from rdrkit.lint import regions as rg
from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Finding, Fix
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


def check(ctx: LintContext) -> Iterator[Finding]:
    declared = ctx.schema.features or {}
    first_use: dict[str, str] = {}
    for _, syntax, _, name, kind in ctx.uses:
        spec = declared.get(name)
        expected = spec.type if spec is not None else first_use.setdefault(name, kind)
        if kind == expected:
            continue
        where = f"in {ctx.schema.origin}" if spec else "by its first use in this file"
        if kind == "number":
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
    ),
)
