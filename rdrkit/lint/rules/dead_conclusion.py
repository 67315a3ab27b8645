"""Flags a rule whose conclusion is never the answer, because an exception always overrides it.

## What it does
For each rule with exceptions, decides exactly whether some case makes the rule fire while
none of its exceptions (its TRUE child and that child's FALSE alternatives) does. When no
such case exists, the rule's own conclusion can never be the classification.

A rule concluding the no-advice conclusion (`EXPLORE` unless the header says otherwise) is
reported only when its first exception alone always fires: that several exceptions together
cover every case only means the knowledge base always gives advice there, which is what the
paper's MC-FULL root (`IF 1==1 : EXPLORE` refined by `velocity > 0` or else `velocity <= 0`)
intends.

Under `@kind multiple` every child of the rule is tried, so the conclusion is dead when some
child holds wherever the rule does (the children together, not the first that holds); a
stopping rule (`STOP`) gives no conclusion and is not reported.

## Why is this bad?
The conclusion reads as advice the agent will get, but it never is; usually an exception is
wider than meant (an always-true exception), or the rule should be split.

## Example
```rdr
IF 1==1 : EXPLORE
  IF position < -0.5 : GO RIGHT
    IF position < 0 : GO LEFT
```

Use instead:
```rdr
IF 1==1 : EXPLORE
  IF position < -0.5 : GO RIGHT
    IF position < -1 : GO LEFT
```
"""

from __future__ import annotations

from collections.abc import Iterator

from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Finding
from rdrkit.lint.paths import exception_chain
from rdrkit.lint.rule import Rule, Sample
from rdrkit.multiple import STOP

__all__ = ["RULE"]


def check(ctx: LintContext) -> Iterator[Finding]:
    analysis = ctx.analysis
    for f in analysis.facts:
        node = f.node
        if node.true is None or not f.fires.satisfiable:
            continue
        chain = exception_chain(node)
        if node.conclusion == ctx.schema.no_advice:
            chain = chain[:1]  # only an always-true first exception (see the docstring)
        if analysis.multiple:
            if node.conclusion == STOP:
                continue  # a stopping rule gives no conclusion to lose
            # every child is tried: the conclusion stands where none of them holds
            rest = f.fires
            for child in chain:
                rest = rest.assume(child.condition, False)
            if rest.satisfiable:
                continue
        elif analysis.by_path[f.path + "T" + "F" * (len(chain) - 1)].falls.satisfiable:
            continue
        lines = ", ".join(str(n.line) for n in chain if n.line)
        which = (
            f"its exception at line {lines}" if len(chain) == 1 else f"one of its exceptions (lines {lines})"
        )
        yield Finding.at(
            RULE,
            ctx.file,
            node.conclusion_span or node.span,
            f"'{node.conclusion}' is never the answer: whenever this rule holds, {which} holds too",
            witness=f.fires.witness(ctx.usage),
            help="narrow the exceptions so that some case keeps this conclusion, or give the rule "
            "the conclusion its exceptions give",
        )


RULE = Rule(
    code="RDR103",
    name="dead-conclusion",
    severity="warning",
    summary="a rule whose conclusion is never the answer because its exceptions always fire",
    doc=__doc__,
    check=check,
    samples=(
        Sample("IF 1==1 : EXPLORE\n  IF position < -0.5 : GO RIGHT\n    IF position < 0 : GO LEFT\n", (2,)),
        Sample("IF 1==1 : EXPLORE\n  IF position < -0.5 : GO RIGHT\n    IF position < -1 : GO LEFT\n"),
        Sample(
            "IF 1==1 : EXPLORE\n  IF position < -0.5 : GO RIGHT\n    IF velocity > 0 : GO LEFT\n"
            "      NO TRUE NODE\n      IF velocity <= 0 : DO NOTHING\n",
            (2,),
            note="two exceptions that together cover the rule",
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    NO TRUE NODE\n    IF velocity <= 0 : GO LEFT\n",
            note="MC-FULL: the no-advice root is always refined, which is the point",
        ),
        Sample("IF 1==1 : EXPLORE\n  IF position < -0.5 : GO RIGHT\n    IF 1==1 : GO LEFT\n", (2,)),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > -1 OR velocity <= -1 : GO LEFT\n",
            (1,),
            note="a no-advice rule whose first exception always fires",
        ),
        Sample(
            "@kind multiple\nIF 1==1 : EXPLORE\n  IF position < -0.5 : GO RIGHT\n"
            "    IF velocity > 0 : STOP\n    IF velocity <= 0 : GO LEFT\n",
            (3,),
            note="@kind multiple: two children that together cover the rule",
        ),
        Sample(
            "@kind multiple\nIF 1==1 : EXPLORE\n  IF position < -0.5 : GO RIGHT\n"
            "    IF velocity > 0 : STOP\n    IF velocity > 0.01 : GO LEFT\n",
            note="@kind multiple: GO RIGHT stands where velocity <= 0",
        ),
        Sample(
            "@kind multiple\nIF 1==1 : EXPLORE\n  IF position < -0.5 : GO RIGHT\n"
            "    IF position < 0 : STOP\n      IF position < 1 : GO LEFT\n",
            (3,),
            note="@kind multiple: a stopping rule is not reported, though its own child always fires",
        ),
    ),
)
