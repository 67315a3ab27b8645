"""Flags a rule without a cornerstone in a file that records cornerstones.

## What it does
When any rule of a file records its cornerstone (`@cornerstone ...`), every other rule
below the root should too. Files that record none (such as the paper's tables) are not
checked, nor is the root, the default rule no case was needed for.

## Why is this bad?
Without its cornerstone a rule cannot be replayed or reviewed, and rules added beneath it
cannot be checked against it: the distinguishing requirement has nothing to protect.

## Example
```rdr
IF 1==1 : EXPLORE
  IF velocity > 0 : GO RIGHT
    @cornerstone position=-0.5, velocity=0.01
    NO TRUE NODE
    IF velocity <= 0 : GO LEFT
```

Use instead:
```rdr
IF 1==1 : EXPLORE
  IF velocity > 0 : GO RIGHT
    @cornerstone position=-0.5, velocity=0.01
    NO TRUE NODE
    IF velocity <= 0 : GO LEFT
      @cornerstone position=-0.5, velocity=-0.01
```
"""

from __future__ import annotations

from collections.abc import Iterator

from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Finding
from rdrkit.lint.rule import Rule, Sample

__all__ = ["RULE"]


def check(ctx: LintContext) -> Iterator[Finding]:
    if not ctx.routes:
        return
    for path, node in ctx.nodes:
        if path and node.cornerstone is None:
            yield Finding.at(
                RULE,
                ctx.file,
                node.span,
                "this rule records no cornerstone, unlike the other rules of this file",
                help="add the case it was written for: `@cornerstone feature=value, ...` on the line after it",
            )


RULE = Rule(
    code="RDR303",
    name="missing-cornerstone",
    severity="warning",
    summary="a rule without a cornerstone in a file that records them",
    doc=__doc__,
    check=check,
    samples=(
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    @cornerstone position=-0.5, velocity=0.01\n"
            "    NO TRUE NODE\n    IF velocity <= 0 : GO LEFT\n",
            (5,),
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    @cornerstone position=-0.5, velocity=0.01\n"
            "    NO TRUE NODE\n    IF velocity <= 0 : GO LEFT\n      @cornerstone position=-0.5, velocity=-0.01\n",
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n", note="a file that records no cornerstones"
        ),
    ),
)
