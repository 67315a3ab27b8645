"""Flags indentation made of tab characters.

## What it does
Reports every line whose indentation contains a tab, with a fix that replaces it by the
canonical two spaces per level (a tab counts as one level).

## Why is this bad?
In `.rdr` indentation is structure: it decides which rule is an exception of which. A tab
is as wide as each editor likes, so the tree a reader sees may not be the tree the parser
builds; and diffs mix the two.

## Example
```rdr
IF 1==1 : EXPLORE
\tIF velocity > 0 : GO RIGHT
```

Use instead:
```rdr
IF 1==1 : EXPLORE
  IF velocity > 0 : GO RIGHT
```
"""

from __future__ import annotations

from collections.abc import Iterator

from rdrkit.conditions import Span
from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Edit, Finding, Fix
from rdrkit.lint.rule import Rule, Sample

__all__ = ["RULE"]


def _tabbed(lines: list[str]) -> list[tuple[int, str]]:
    out = []
    for n, text in enumerate(lines, 1):
        indent = text[: len(text) - len(text.lstrip(" \t"))]
        if "\t" in indent and text.strip():
            out.append((n, indent))
    return out


def check(ctx: LintContext) -> Iterator[Finding]:
    tabbed = _tabbed(ctx.lines)
    # One fix for every tab-indented line at once: a file indented with tabs stays consistent
    # (one line of spaces among lines of tabs would not parse). Each finding carries the same
    # whole fix, so applying any one of them alone is safe.
    fix = Fix(
        "indent every tab-indented line with spaces",
        tuple(Edit(n, 1, n, len(indent) + 1, indent.replace("\t", "  ")) for n, indent in tabbed),
    )
    for n, indent in tabbed:
        yield Finding.at(
            RULE,
            ctx.file,
            Span(n, 1, n, len(indent) + 1),
            "indentation contains a tab",
            fix=fix,
            help="indent with two spaces per level (`rdrkit fmt` does it for the whole file)",
        )


RULE = Rule(
    code="RDR401",
    name="tab-indentation",
    severity="warning",
    summary="indentation made of tabs",
    doc=__doc__,
    check=check,
    samples=(
        Sample("IF 1==1 : EXPLORE\n\tIF velocity > 0 : GO RIGHT\n", (2,)),
        Sample("IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n"),
        Sample("IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT  # a\ttab in a comment is fine\n"),
    ),
)
