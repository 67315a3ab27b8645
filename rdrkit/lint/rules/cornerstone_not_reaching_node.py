"""Flags a rule whose cornerstone case does not reach it, or on which the rule does not hold.

## What it does
Classifies each recorded cornerstone (`@cornerstone ...`, the case a rule was added for)
along the path to its rule: every rule on the way must hold or fail as the path says, and
the rule itself must hold on it. Reports the first rule on the way that sends the case
elsewhere, or that the rule fails on its own cornerstone. Under `@kind multiple` the rules on
the way are the rule's parent, its parent's parent and so on, each of which must hold (its
siblings are tried whatever they do).

## Why is this bad?
The cornerstone is the evidence for a rule: it is what a reviewer replays, and what the
distinguishing check of later rules compares against. A cornerstone that does not reach its
rule means the file was edited by hand after the rule was added (a condition changed, a rule
moved), and the rule no longer covers the case it was written for.

## Example
```rdr
IF 1==1 : EXPLORE
  IF velocity > 0 : GO RIGHT
    @cornerstone position=-0.5, velocity=-0.01
```

Use instead:
```rdr
IF 1==1 : EXPLORE
  IF velocity > 0 : GO RIGHT
    @cornerstone position=-0.5, velocity=0.01
```
"""

from __future__ import annotations

from collections.abc import Iterator

from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Finding
from rdrkit.lint.rule import Rule, Sample

__all__ = ["RULE"]


def check(ctx: LintContext) -> Iterator[Finding]:
    for path, r in ctx.routes.items():
        node = ctx.analysis.by_path[path].node
        if r.status == "fails":
            message = "this rule does not hold on its own cornerstone"
        elif r.status == "diverges" and ctx.analysis.multiple:
            message = (
                f"the cornerstone does not reach this rule: the rule at line {r.at.line}, above it, "
                "fails on it, so its children are not tried"
            )
        elif r.status == "diverges":
            did = "holds" if r.held else "fails"
            message = (
                f"the cornerstone does not reach this rule: the rule at line {r.at.line} {did} on it, "
                f"so it goes to that rule's {'TRUE' if r.held else 'FALSE'} slot instead"
            )
        else:
            continue
        yield Finding.at(
            RULE,
            ctx.file,
            ctx.cornerstone_span(node),
            message,
            witness=node.cornerstone,
            help="restore the rule the cornerstone was added for, or record the case the rule now stands for",
        )


RULE = Rule(
    code="RDR301",
    name="cornerstone-not-reaching-node",
    severity="error",
    summary="a rule whose cornerstone case does not reach it or does not satisfy it",
    doc=__doc__,
    check=check,
    samples=(
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    @cornerstone position=-0.5, velocity=-0.01\n",
            (3,),
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    @cornerstone position=-0.5, velocity=0.01\n"
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    IF position > 0 : GO LEFT\n"
            "      @cornerstone position=0.1, velocity=-0.01\n",
            (4,),
            note="the parent's rule fails on it",
        ),
        Sample(
            "@kind multiple\nIF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n  IF velocity < 0 : GO LEFT\n"
            "    @cornerstone position=0, velocity=-0.01\n",
            note="@kind multiple: a sibling that fails before it does not matter",
        ),
        Sample(
            "@kind multiple\nIF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n  IF position < 0 : GO LEFT\n"
            "    IF velocity < 0 : STOP\n      @cornerstone position=0.1, velocity=-0.01\n",
            (6,),
            note="@kind multiple: its parent does not hold on it",
        ),
    ),
)
