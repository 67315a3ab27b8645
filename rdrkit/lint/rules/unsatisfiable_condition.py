"""Flags a rule whose condition no case can satisfy.

## What it does
Decides, exactly, whether any case with the features' declared types, ranges and value sets
makes the rule's condition true. When none does, the rule can never fire.

## Why is this bad?
A rule that cannot fire never gives its conclusion, and nothing under its TRUE slot is ever
tried: the knowledge it was meant to hold is silently missing. It is nearly always a slip,
such as a flipped comparison. (A comparison that is constant only because of a declared range
is reported by `constant-out-of-range` instead, which names the comparison.)

## Example
```rdr
IF 1==1 : EXPLORE
  IF velocity > 0 AND velocity < -0.01 : GO RIGHT
```

Use instead:
```rdr
IF 1==1 : EXPLORE
  IF velocity > 0 AND velocity < 0.01 : GO RIGHT
```
"""

from __future__ import annotations

from collections.abc import Iterator

from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Finding
from rdrkit.lint.rule import Rule, Sample

__all__ = ["RULE"]


def check(ctx: LintContext) -> Iterator[Finding]:
    for f in ctx.analysis.facts:
        node, cond = f.node, f.node.condition
        if f.fires.satisfiable or ctx.domain.top().assume(cond).satisfiable:
            continue
        if ctx.type_domain.top().assume(cond).satisfiable and ctx.constant_comparisons(cond):
            continue  # only a declared range rules it out: constant-out-of-range names the comparison
        core = ctx.unsat_core(cond)
        help_ = None
        if len(core) > 1:
            help_ = "these parts cannot hold together: " + ", ".join(f"`{ctx.source_of(c)}`" for c in core)
        yield Finding.at(
            RULE,
            ctx.file,
            cond.span or node.span,
            f"no case satisfies `{ctx.source_of(cond)}`, so this rule never fires",
            help=help_ or "the rule can never fire; correct the comparison or delete the rule",
        )


RULE = Rule(
    code="RDR101",
    name="unsatisfiable-condition",
    severity="error",
    summary="a rule that no case can satisfy",
    doc=__doc__,
    check=check,
    samples=(
        Sample("IF 1==1 : EXPLORE\n  IF velocity > 0 AND velocity < -0.01 : GO RIGHT\n", (2,)),
        Sample("IF 1==1 : EXPLORE\n  IF velocity > 0 AND velocity < 0.01 : GO RIGHT\n"),
        Sample("IF FALSE : EXPLORE\n", (1,)),
        Sample("IF 1==2 : EXPLORE\n", (1,)),
        Sample("IF 1==1 : EXPLORE\n  IF front AND NOT front : TURN LEFT\n", (2,)),
        Sample("IF 1==1 : EXPLORE\n  IF (x > 1 OR y > 1) AND x < 0 AND y < 0 : GO LEFT\n", (2,)),
        Sample("IF 1==1 : EXPLORE\n  IF (x > 1 OR y > 1) AND x < 0 : GO LEFT\n"),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 1.1 AND velocity < 1.4 : ACCELERATE\n",
            (2,),
            env="rdrkit/SelfDrivingCar-v0",
            note="no car velocity lies strictly between 1 and 1.5",
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0.1 : GO RIGHT\n",
            (),
            env="rdrkit/MountainCar-v0",
            note="constant-out-of-range reports this one",
        ),
    ),
)
