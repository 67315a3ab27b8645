"""Flags a comment meant as a suppression that silences nothing.

## What it does
Reports a comment that looks like `# rdrkit: ignore[...]` but is not read as one: a misspelt
directive (`# rdrkit: ignroe`), a misspelt tag (`# rdrkti: ignore`), a missing colon, or a
rule name or code in the brackets that names no rule (`ignore[redundant-exeption]`), with
did-you-mean.

## Why is this bad?
A suppression that does not work is silent: the finding it was written for still fails the
run, or, worse, the author believes a rule is switched off for a line where it is not.

## Example
```rdr
IF 1==1 : EXPLORE
  IF velocity > 0 : EXPLORE  # rdrkit: ignore[redundant-exeption]
```

Use instead:
```rdr
IF 1==1 : EXPLORE
  IF velocity > 0 : EXPLORE  # rdrkit: ignore[redundant-exception]
```
"""

from __future__ import annotations

from collections.abc import Iterator

from rdrkit.conditions import Span
from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Finding
from rdrkit.lint.rule import Rule, Sample

__all__ = ["RULE"]


def check(ctx: LintContext) -> Iterator[Finding]:
    from rdrkit.lint.suppress import problems_of

    for p in problems_of(ctx.lines):
        yield Finding.at(
            RULE,
            ctx.file,
            Span(p.line, p.column, p.line, max(p.end_column, p.column + 1)),
            p.message,
            help="a suppression reads `# rdrkit: ignore[CODE-or-name, ...]` or `# rdrkit: ignore-file[...]`",
        )


RULE = Rule(
    code="RDR002",
    name="invalid-suppression",
    severity="warning",
    summary="a suppression comment that silences nothing (misspelt, or naming no rule)",
    doc=__doc__,
    check=check,
    samples=(
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : EXPLORE  # rdrkit: ignore[redundant-exeption]\n", (2,)
        ),
        Sample("IF 1==1 : EXPLORE  # rdrkit: ignroe\n", (1,)),
        Sample("IF 1==1 : EXPLORE  # rdrkti: ignore[RDR104]\n", (1,)),
        Sample("IF 1==1 : EXPLORE  # rdrkit ignore\n", (1,)),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : EXPLORE  # rdrkit: ignore[redundant-exception, RDR1]\n"
        ),
        Sample("# rdrkit: ignore-file\nIF 1==1 : EXPLORE  # a plain comment: ignore this\n"),
        Sample('IF 1==1 : EXPLORE\n  @added by=ann note="# rdrkit: ignroe"\n', note="inside a quoted value"),
    ),
)
