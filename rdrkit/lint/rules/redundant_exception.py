"""Flags an exception that concludes the same as the rule it refines.

## What it does
When a rule is tried, the conclusion of the last rule that held on the way (the rule it
refines) stands. An exception that gives that same conclusion, has no exceptions of its own,
and shields no alternative below it changes no answer: the knowledge base classifies every
case the same without it.

## Why is this bad?
It is noise that reads as knowledge: a reviewer looks for the difference it makes and finds
none. Often it marks a misplaced rule: the paper's MC-HALF, MC-QUARTER and MC-MIDDLE tables,
read literally, refine `GO RIGHT` with `IF velocity >= 0: GO RIGHT`, and the sibling meant
as the other exception (`IF velocity < 0: GO LEFT`) is the FALSE alternative instead.

## Example
```rdr
IF 1==1 : EXPLORE
  IF position < -0.53 : GO RIGHT
    IF velocity >= 0 : GO RIGHT
```

Use instead:
```rdr
IF 1==1 : EXPLORE
  IF position < -0.53 : GO RIGHT
```
"""

from __future__ import annotations

from collections.abc import Iterator

from rdrkit.conditions import Or
from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Edit, Finding, Fix
from rdrkit.lint.paths import NodeFacts
from rdrkit.lint.rule import Rule, Sample

__all__ = ["RULE"]


def _shields(f: NodeFacts) -> bool:
    """Whether some case this rule takes would otherwise reach one of its FALSE alternatives' rules."""
    alternatives = [f.node.false] + _false_chain(f.node.false) if f.node.false else []
    if not alternatives:
        return False
    cond = (
        alternatives[0].condition if len(alternatives) == 1 else Or(tuple(n.condition for n in alternatives))
    )
    return f.fires.assume(cond).satisfiable


def _false_chain(node):
    out = []
    n = node.false
    while n is not None:
        out.append(n)
        n = n.false
    return out


def _fix(ctx: LintContext, f: NodeFacts) -> Fix | None:
    node = f.node
    if node.span is None or node.false is not None:
        return None
    first, last = ctx.block_lines(node)
    indent = ctx.line(first)[: len(ctx.line(first)) - len(ctx.line(first).lstrip())]
    keeps_slot = f.path.endswith("T") and f.parent is not None and f.parent.node.false is not None
    replacement = f"{indent}NO TRUE NODE\n" if keeps_slot else ""
    what = "replace it with NO TRUE NODE" if keeps_slot else "delete it"
    return Fix(f"{what} (no answer changes)", (Edit(first, 1, last + 1, 1, replacement),))


def check(ctx: LintContext) -> Iterator[Finding]:
    for f in ctx.analysis.facts:
        node, refined = f.node, f.refines
        if refined is None or node.true is not None or node.conclusion != refined.node.conclusion:
            continue
        if not f.fires.satisfiable or _shields(f):
            continue
        notes = ()
        sibling = f.parent.node.false if f.parent is not None and f.path.endswith("T") else None
        if (
            sibling is not None
            and sibling.conclusion != node.conclusion
            and not (ctx.domain.top().assume(node.condition).assume(sibling.condition).satisfiable)
        ):
            # The paper's multi-exception layout: the second "exception" is really the FALSE child.
            notes = (
                f"line {sibling.line} is the FALSE alternative of line {f.parent.line} (tried where that rule "
                "fails), not a second exception of it, although it is written like one",
            )
        how = (
            "the rule it refines"
            if f.parent is refined
            else "the rule whose conclusion stands when it is tried"
        )
        yield Finding.at(
            RULE,
            ctx.file,
            node.span,
            f"this exception concludes '{node.conclusion}', the same as {how} (line {refined.line}), "
            "so it changes no answer",
            witness=f.fires.witness(ctx.usage),
            fix=_fix(ctx, f),
            notes=notes,
            help=f"delete it: the cases it covers get '{node.conclusion}' from line {refined.line} anyway",
        )


RULE = Rule(
    code="RDR104",
    name="redundant-exception",
    severity="warning",
    summary="an exception that concludes the same as the rule it refines",
    doc=__doc__,
    check=check,
    samples=(
        Sample(
            "IF 1==1 : EXPLORE\n  IF position < -0.53 : GO RIGHT\n    IF velocity >= 0 : GO RIGHT\n", (3,)
        ),
        Sample("IF 1==1 : EXPLORE\n  IF position < -0.53 : GO RIGHT\n"),
        Sample(
            "IF 1==1 : EXPLORE\n  IF position < -0.53 : GO RIGHT\n    IF velocity >= 0 : GO RIGHT\n"
            "    IF velocity < 0 : GO LEFT\n  NO FALSE NODE\n",
            (3,),
            note="the paper's MC-HALF, read literally",
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF position < -0.53 : GO RIGHT\n    IF velocity >= 0 : GO RIGHT\n"
            "      IF velocity > 0.05 : GO LEFT\n",
            note="an exception with exceptions of its own groups them: not redundant",
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF position < -0.53 : GO RIGHT\n    IF velocity >= 0 : GO RIGHT\n"
            "      NO TRUE NODE\n      IF velocity > -0.01 : GO LEFT\n",
            note="it shields the alternative below it from cases it takes",
        ),
        Sample("IF 1==1 : EXPLORE\n  IF velocity > 0 : EXPLORE\n", (2,)),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    NO TRUE NODE\n    IF velocity <= 0 : GO LEFT\n",
            note="a FALSE alternative refines the root, not the rule it follows",
        ),
    ),
)
