"""Flags a comparison that the feature's range makes always true or always false.

## What it does
Compares each bound with the feature's declared range and value set (`@feature velocity
number [-0.07, 0.07]`, the environment the header names, or the live environment under
`rdrkit validate --env ID`). A comparison that holds for every possible value, or for none,
is reported with the range that decides it.

## Why is this bad?
A bound outside the feature's range is almost always a slip (a misplaced decimal point, a
value from another unit or environment). An always-false comparison disables its rule; an
always-true one silently widens it.

## Example
```rdr
@env rdrkit/MountainCar-v0
IF 1==1 : EXPLORE
  IF velocity > 0.7 : GO RIGHT
```

Use instead:
```rdr
@env rdrkit/MountainCar-v0
IF 1==1 : EXPLORE
  IF velocity > 0.007 : GO RIGHT
```
"""

from __future__ import annotations

from collections.abc import Iterator

from rdrkit.lint import regions as rg
from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Finding
from rdrkit.lint.rule import Rule, Sample

__all__ = ["RULE"]


def check(ctx: LintContext) -> Iterator[Finding]:
    for node, c, _, _, kind in ctx.uses:
        truth = ctx._constant(c) if kind == "number" else None
        if truth is not None:
            name, _, _ = c.normalised()
            region = ctx.domain.region(name)
            kind = "values" if all(lo == hi for lo, _, hi, _ in region) else "range"
            yield Finding.at(
                RULE,
                ctx.file,
                c.span or node.span,
                f"`{ctx.source_of(c)}` is always {'true' if truth else 'false'} in the "
                f"{'values' if kind == 'values' else 'working range'} {rg.describe(region)} of {ctx.schema.origin}",
                help="check the bound's sign, decimal point and unit"
                + (
                    "; the comparison can be dropped"
                    if truth
                    else "; as written the rule fires for no case in the working range"
                ),
            )


RULE = Rule(
    code="RDR204",
    name="constant-out-of-range",
    severity="warning",
    summary="a bound outside the feature's range, making the comparison constant",
    doc=__doc__,
    check=check,
    samples=(
        Sample("@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n  IF velocity > 0.7 : GO RIGHT\n", (3,)),
        Sample("@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n  IF velocity > 0.007 : GO RIGHT\n"),
        Sample(
            "IF 1==1 : EXPLORE\n  IF position > -2 AND velocity > 0 : GO RIGHT\n",
            (2,),
            env="rdrkit/MountainCar-v0",
        ),
        Sample("@feature speed number [0, 10]\nIF 1==1 : EXPLORE\n  IF 11 <= speed : GO RIGHT\n", (3,)),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity == 1.2 : ACCELERATE\n", (2,), env="rdrkit/SelfDrivingCar-v0"
        ),
        Sample("IF 1==1 : EXPLORE\n  IF velocity == 1.5 : ACCELERATE\n", (), env="rdrkit/SelfDrivingCar-v0"),
        Sample("IF 1==1 : EXPLORE\n  IF speed > 1000 : GO RIGHT\n", note="no declared range"),
    ),
)
