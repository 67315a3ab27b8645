"""Reports a file that is not valid `.rdr`, with the parser's located message.

## What it does
A file that does not parse cannot be linted; its syntax error is reported as a finding
(file, line, column, what was expected), so an editor or CI shows it like any other problem
and the run fails. The other rules that need the tree are skipped for that file.

## Why is this bad?
The agent cannot load the knowledge base at all.

## Example
```rdr
IF 1==1 : EXPLORE
  IF velocity > : GO RIGHT
```

Use instead:
```rdr
IF 1==1 : EXPLORE
  IF velocity > 0 : GO RIGHT
```
"""

from __future__ import annotations

from collections.abc import Iterator

from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Finding
from rdrkit.lint.rule import Rule, Sample

__all__ = ["RULE"]


def check(ctx: LintContext) -> Iterator[Finding]:
    error = ctx.syntax_error
    if error is None:
        return
    loc = error.location
    yield Finding(
        RULE.code,
        RULE.name,
        RULE.severity,
        ctx.file,
        loc.line,
        loc.column,
        loc.end_line or loc.line,
        loc.end_column or loc.column + 1,
        error.message,
        help=error.hint or "see `rdrkit check` for the full error",
    )


RULE = Rule(
    code="RDR001",
    name="syntax-error",
    severity="error",
    summary="a file that does not parse",
    doc=__doc__,
    check=check,
    samples=(
        Sample("IF 1==1 : EXPLORE\n  IF velocity > : GO RIGHT\n", (2,)),
        Sample("IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n"),
    ),
)
