"""Flags a conclusion that the schema does not declare, with the closest declared one.

## What it does
Checks each rule's conclusion against the conclusions the header declares
(`@conclusion`), the environment the header names, or the live environment
(`rdrkit validate --env ID`). The no-advice conclusion is always allowed, and so is `STOP`
under `@kind multiple` (a stopping rule gives no conclusion).

## Why is this bad?
A conclusion that names no action cannot be turned into advice: the agent either crashes or
silently ignores the rule. Usually a typo (`GO RIHGT`) or a conclusion of another environment.

## Example
```rdr
@env rdrkit/MountainCar-v0
IF 1==1 : EXPLORE
  IF velocity > 0 : GO RIHGT
```

Use instead:
```rdr
@env rdrkit/MountainCar-v0
IF 1==1 : EXPLORE
  IF velocity > 0 : GO RIGHT
```
"""

from __future__ import annotations

from collections.abc import Iterator

from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Edit, Finding, Fix
from rdrkit.lint.rule import Rule, Sample, close_name
from rdrkit.multiple import STOP

__all__ = ["RULE"]


def _rename_all(ctx: LintContext, name: str, hint: str) -> Fix | None:
    """Replace the conclusion of every rule that gives ``name``: a partial rename would change answers."""
    spans = [node.conclusion_span for _, node in ctx.nodes if node.conclusion == name]
    located = [s for s in spans if s is not None]
    if len(located) < len(spans):
        return None
    edits = tuple(Edit(s.line, s.column, s.end_line, s.end_column, hint) for s in located)
    return Fix(f"replace every '{name}' with '{hint}'", edits, safe=False, renames=((name, hint),))


def check(ctx: LintContext) -> Iterator[Finding]:
    declared = ctx.schema.conclusions
    if declared is None:
        return
    names = tuple(dict.fromkeys([*declared, ctx.schema.no_advice]))
    stop = STOP if ctx.kb is not None and ctx.kb.header.multiple else None
    for _, node in ctx.nodes:
        if node.conclusion in names or node.conclusion == stop:
            continue
        hint = close_name(node.conclusion, names)
        span = node.conclusion_span or node.span
        fix = _rename_all(ctx, node.conclusion, hint) if hint else None
        yield Finding.at(
            RULE,
            ctx.file,
            span,
            f"unknown conclusion '{node.conclusion}'" + (f"; did you mean '{hint}'?" if hint else ""),
            fix=fix,
            help=f"{ctx.schema.origin} declares: {', '.join(names)}",
        )


RULE = Rule(
    code="RDR202",
    name="unknown-conclusion",
    severity="error",
    summary="a conclusion the schema does not declare (with did-you-mean)",
    doc=__doc__,
    check=check,
    samples=(
        Sample("@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIHGT\n", (3,)),
        Sample("@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n"),
        Sample("IF 1==1 : EXPLORE\n  IF velocity > 0 : TURN LEFT\n", (2,), env="rdrkit/MountainCar-v0"),
        Sample(
            "@conclusion JUMP -> 0\n@no-advice WAIT\nIF 1==1 : WAIT\n  IF x > 0 : JUMP\n    IF x > 1 : EXPLORE\n",
            (5,),
            note="the header renamed the no-advice conclusion",
        ),
        Sample(
            "@env rdrkit/MountainCar-v0\n@kind multiple\nIF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n"
            "    IF position > 0.5 : STOP\n",
            note="@kind multiple: STOP is the stopping rule's, never declared",
        ),
        Sample("@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n  IF velocity > 0 : STOP\n", (3,)),
    ),
)
