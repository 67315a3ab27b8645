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

Under `@kind multiple` every child of a rule is an exception and every one is tried: a child
that concludes what its parent does is redundant when it has no children of its own and can
never hold together with one of its siblings (where a sibling also holds, it is what keeps the
parent's conclusion in the set). Its fix deletes it only when it is its parent's last child.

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
from rdrkit.kb import Node
from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Edit, Finding, Fix
from rdrkit.lint.paths import NodeFacts, exception_chain
from rdrkit.lint.rule import Rule, Sample

__all__ = ["RULE"]


def _shields(f: NodeFacts, multiple: bool) -> bool:
    """Whether some case this rule takes would otherwise reach one of its FALSE alternatives' rules.

    Under ``@kind multiple`` every sibling is tried, so nothing is shielded; but where a
    sibling holds too, this rule is what keeps its parent's conclusion in the set: it matters
    when it can hold together with any sibling.
    """
    if multiple:
        siblings = [n for n in _siblings(f) if n is not f.node]
        if not siblings:
            return False
        either = siblings[0].condition if len(siblings) == 1 else Or(tuple(n.condition for n in siblings))
        return f.fires.assume(either).satisfiable
    alternatives = [f.node.false] + _false_chain(f.node.false) if f.node.false else []
    if not alternatives:
        return False
    cond = (
        alternatives[0].condition if len(alternatives) == 1 else Or(tuple(n.condition for n in alternatives))
    )
    return f.fires.assume(cond).satisfiable


def _siblings(f: NodeFacts) -> list[Node]:
    """Under ``@kind multiple``: every child of this rule's parent, this rule included."""
    return [] if f.refines is None else exception_chain(f.refines.node)


def _false_chain(node: Node) -> list[Node]:
    out = []
    n = node.false
    while n is not None:
        out.append(n)
        n = n.false
    return out


def _indent(text: str) -> int:
    return len(text) - len(text.lstrip(" \t"))


def _significant(text: str) -> bool:
    stripped = text.strip()
    return bool(stripped) and not stripped.startswith("#")


def _fix(ctx: LintContext, f: NodeFacts) -> Fix | None:
    """Delete the rule's lines, keeping what stands for its slot and every comment.

    The block is the rule (wrapped lines included), its ``@`` lines and any placeholder lines
    below it (``NO TRUE NODE``/``NO FALSE NODE`` it may carry). When the rule is a TRUE child
    and its parent has a second child line after it (a FALSE child or ``NO FALSE NODE``), it
    becomes ``NO TRUE NODE``, or that line would move into the TRUE slot. Comments in the
    block stay, as lines of their own at the rule's indentation.
    """
    node = f.node
    if node.span is None or node.false is not None or node.true is not None:
        return None
    first, last = ctx.block_lines(node)
    own = _indent(ctx.line(first))
    n = last + 1
    while n <= len(ctx.lines) and (not _significant(ctx.line(n)) or _indent(ctx.line(n)) > own):
        n += 1
    # Trailing comment-only and blank lines belong to what follows: leave them in place.
    last = n - 1
    while last > first and not _significant(ctx.line(last)):
        last -= 1
    follower = ctx.line(n) if n <= len(ctx.lines) else ""
    keeps_slot = (
        not ctx.analysis.multiple
        and f.path.endswith("T")
        and _significant(follower)
        and _indent(follower) == own
    )
    indent = ctx.line(first)[:own]
    from rdrkit.lint.suppress import comment_of  # here: suppress imports the rule registry

    comments = (comment_of(ctx.line(k)) for k in range(first, last + 1))
    kept = [f"{indent}#{c[1]}" for c in comments if c is not None]
    replacement = "".join(line + "\n" for line in kept)
    if keeps_slot:
        replacement += f"{indent}NO TRUE NODE\n"
    what = "replace it with NO TRUE NODE" if keeps_slot else "delete it"
    return Fix(f"{what} (no answer changes)", (Edit(first, 1, last + 1, 1, replacement),))


def check(ctx: LintContext) -> Iterator[Finding]:
    for f in ctx.analysis.facts:
        node, refined = f.node, f.refines
        if refined is None or node.true is not None or node.conclusion != refined.node.conclusion:
            continue
        if not f.fires.satisfiable or _shields(f, ctx.analysis.multiple):
            continue
        notes: tuple[str, ...] = ()
        sibling = f.parent.node.false if f.parent is not None and f.path.endswith("T") else None
        if ctx.analysis.multiple:
            sibling = None  # every child is an exception there: no layout to explain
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
        Sample(
            "@kind multiple\nIF 1==1 : EXPLORE\n  IF position < -0.53 : GO RIGHT\n    IF velocity >= 0 : GO RIGHT\n"
            "    IF velocity < -0.01 : GO LEFT\n",
            (4,),
            note="@kind multiple: its sibling never holds with it",
        ),
        Sample(
            "@kind multiple\nIF 1==1 : EXPLORE\n  IF position < -0.53 : GO RIGHT\n    IF velocity >= 0 : GO RIGHT\n"
            "    IF position < -1 : GO LEFT\n",
            note="@kind multiple: where both children hold, it keeps GO RIGHT beside GO LEFT",
        ),
        Sample(
            "@kind multiple\nIF 1==1 : EXPLORE\n  IF position < -0.53 : STOP\n    IF velocity >= 0 : STOP\n",
            (4,),
            note="@kind multiple: a stop under a stop",
        ),
    ),
)
