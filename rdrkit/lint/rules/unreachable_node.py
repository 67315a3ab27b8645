"""Flags a rule that no case can reach, given the rules on the way to it.

## What it does
Computes the exact constraints of reaching each node: the rules on its path that held
(TRUE steps) and those that failed (FALSE steps). A node is reported when those constraints
contradict its own condition (for instance a TRUE child that contradicts its parent, or a
FALSE child whose rule implies its parent's, which cannot hold where the parent's rule
failed), or when it is never evaluated at all because its parent's rule always holds where
the parent is reached (a FALSE child under `IF 1==1`).

An always-true FALSE child, such as `IF velocity <= 0` under `IF velocity > 0`, is the
idiomatic "else" and is *not* reported. Only the topmost unreachable node of a subtree is
reported, and a rule that cannot hold on its own is left to `unsatisfiable-condition`.

## Why is this bad?
An unreachable rule looks like knowledge but never gives advice: whoever reads the file is
misled about what the agent will be told, and the case it was written for is handled by
some other rule.

## Example
```rdr
IF 1==1 : EXPLORE
  IF velocity > 0 : GO RIGHT
    IF velocity < 0 : GO LEFT
```

Use instead (the case it was meant for is the FALSE alternative):
```rdr
IF 1==1 : EXPLORE
  IF velocity > 0 : GO RIGHT
    NO TRUE NODE
    IF velocity < 0 : GO LEFT
```
"""

from __future__ import annotations

from collections.abc import Iterator

from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Finding
from rdrkit.lint.rule import Rule, Sample

__all__ = ["RULE"]


def check(ctx: LintContext) -> Iterator[Finding]:
    analysis = ctx.analysis
    for f in analysis.facts:
        parent = f.parent
        if not f.entry.satisfiable:
            # Report only where reachability is lost: a FALSE child of a rule that always holds.
            if parent is not None and parent.entry.satisfiable and f.path[-1] == "F":
                yield Finding.at(
                    RULE,
                    ctx.file,
                    f.node.span,
                    "this rule is never evaluated: the rule it is the alternative to "
                    f"(line {parent.line}) holds on every case that reaches it",
                    help="a FALSE child is tried only when its parent's rule fails; move this rule "
                    "or narrow the parent's condition",
                )
            continue
        if f.fires.satisfiable:
            continue
        if not ctx.domain.top().assume(f.node.condition).satisfiable:
            continue  # unsatisfiable on its own: unsatisfiable-condition / constant-out-of-range
        blocked = analysis.blocker(f, f.node.condition)
        why = ""
        if blocked is not None:
            anc, held = blocked
            if anc is parent and held:
                why = f": it contradicts the rule it is an exception to (line {anc.line})"
            elif anc is parent:
                why = (
                    f": it implies the rule it is the alternative to (line {anc.line}), "
                    "which has failed whenever this one is tried"
                )
            elif held:
                why = f": it contradicts the rule at line {anc.line}, which holds on the way here"
            else:
                why = f": it implies the rule at line {anc.line}, which has failed on the way here"
        w = ctx.domain.top().assume(f.node.condition).witness(ctx.usage)
        yield Finding.at(
            RULE,
            ctx.file,
            f.node.condition.span or f.node.span,
            f"no case that reaches this rule satisfies it{why}",
            witness=w,
            help="the witness satisfies the rule but takes another path through the tree; "
            "move the rule to where such cases arrive",
        )


RULE = Rule(
    code="RDR102",
    name="unreachable-node",
    severity="error",
    summary="a rule no case can reach, given the rules on the path to it",
    doc=__doc__,
    check=check,
    samples=(
        Sample("IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    IF velocity < 0 : GO LEFT\n", (3,)),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    NO TRUE NODE\n    IF velocity < 0 : GO LEFT\n"
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    NO TRUE NODE\n    IF velocity <= 0 : GO LEFT\n",
            note="the idiomatic else: an always-true FALSE child",
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    NO TRUE NODE\n    IF velocity > 0.01 : GO LEFT\n",
            (4,),
            note="a FALSE child whose rule implies its parent's",
        ),
        Sample("IF 1==1 : EXPLORE\n  NO TRUE NODE\n  IF velocity > 0 : GO RIGHT\n", (3,)),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    IF velocity < 0 : GO LEFT\n"
            "      IF position < 0 : DO NOTHING\n",
            (3,),
            note="only the topmost unreachable rule is reported",
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF position < -0.5 : GO RIGHT\n    IF velocity > 0 : GO RIGHT\n"
            "      IF position > 0 : GO LEFT\n",
            (4,),
            note="contradicts a grandparent",
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF right OR left : TURN LEFT\n    NO TRUE NODE\n    IF right : TURN RIGHT\n",
            (4,),
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF right OR left : TURN LEFT\n    NO TRUE NODE\n    IF front : TURN RIGHT\n"
        ),
    ),
)
