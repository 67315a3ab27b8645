"""Flags an exception that holds on the cornerstone of the rule it refines.

## What it does
When a rule is added, it must not hold on the cornerstone of the rule whose conclusion it
overrides (the RDR distinguishing requirement), unless its author accepted changing that
case's conclusion. For each recorded cornerstone that reaches its rule, finds the first
exception of that rule that holds on it, and reports that exception. Under `@kind multiple`
the exceptions are all the rule's children, a stopping rule (`STOP`) among them: any of them
that holds withdraws the rule's conclusion from its own case.

## Why is this bad?
The cornerstone is a case someone confirmed the rule for. An exception that captures it
silently changes the advice for that case, which is exactly the regression RDR's
cornerstone check exists to prevent.

## Example
```rdr
IF 1==1 : EXPLORE
  IF velocity > 0 : GO RIGHT
    @cornerstone position=-0.5, velocity=0.01
    IF position < 0 : GO LEFT
      @cornerstone position=-1, velocity=0.02
```

Use instead (test a feature on which the two cases differ):
```rdr
IF 1==1 : EXPLORE
  IF velocity > 0 : GO RIGHT
    @cornerstone position=-0.5, velocity=0.01
    IF position < -0.9 : GO LEFT
      @cornerstone position=-1, velocity=0.02
```
"""

from __future__ import annotations

from collections.abc import Iterator

from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Finding
from rdrkit.lint.rule import Rule, Sample
from rdrkit.lint.show import show_case

__all__ = ["RULE"]


def check(ctx: LintContext) -> Iterator[Finding]:
    for path, r in ctx.routes.items():
        if r.status != "taken":
            continue
        owner = ctx.analysis.by_path[path].node
        # Not a full classify per finding: a chain of such rules would make that quadratic.
        yield Finding.at(
            RULE,
            ctx.file,
            r.by.condition.span or r.by.span,
            f"this rule also holds on the cornerstone of the rule at line {owner.line} "
            f"({show_case(owner.cornerstone)}), so that case no longer gets '{owner.conclusion}' from it "
            f"(this rule concludes '{r.by.conclusion}')",
            witness=owner.cornerstone,
            help="test a feature on which this rule's case and that cornerstone differ, "
            "or suppress this finding if the change was intended",
        )


RULE = Rule(
    code="RDR302",
    name="cornerstone-not-excluded",
    severity="warning",
    summary="an exception that holds on the cornerstone it was meant to exclude",
    doc=__doc__,
    check=check,
    samples=(
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    @cornerstone position=-0.5, velocity=0.01\n"
            "    IF position < 0 : GO LEFT\n      @cornerstone position=-1, velocity=0.02\n",
            (4,),
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    @cornerstone position=-0.5, velocity=0.01\n"
            "    IF position < -0.9 : GO LEFT\n      @cornerstone position=-1, velocity=0.02\n",
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    @cornerstone position=-0.5, velocity=0.01\n"
            "    IF position > 0 : GO LEFT\n      NO TRUE NODE\n      IF position < 0 : DO NOTHING\n",
            (6,),
            note="the second exception in the chain takes it",
        ),
        Sample(
            "@kind multiple\nIF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n"
            "    @cornerstone position=0, velocity=0.01\n    IF position > 0.5 : STOP\n    IF position > -1 : STOP\n",
            (6,),
            note="@kind multiple: any child that holds on the cornerstone withdraws its conclusion",
        ),
    ),
)
