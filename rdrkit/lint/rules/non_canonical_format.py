"""Flags a file that `rdrkit fmt` would change (off by default: select it to use it).

## What it does
Formats the parsed tree canonically (two-space levels, `IF condition : CONCLUSION`, the
header first, comments kept) and reports the first line where the file differs, with the
whole canonical text as fix.

It is not selected by default, because the paper's tables (and files copied from them) are
written in their own layout, which is valid `.rdr`; select it with `--select
non-canonical-format` (or `RDR403`, or `extend-select` in `[tool.rdrkit.lint]`) to keep a
repository formatted, or run `rdrkit fmt --check` in CI.

## Why is this bad?
One layout per file keeps diffs to the rules that changed, and lets every reader find the
TRUE and FALSE children the same way.

## Example
```rdr
IF 1==1 : EXPLORE
  IF velocity>0 GO RIGHT
```

Use instead:
```rdr
IF 1 == 1: EXPLORE
  IF velocity > 0: GO RIGHT
```
"""

from __future__ import annotations

from collections.abc import Iterator

from rdrkit.conditions import Span
from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Edit, Finding, Fix
from rdrkit.lint.rule import Rule, Sample

__all__ = ["RULE"]


def check(ctx: LintContext) -> Iterator[Finding]:
    if ctx.kb is None:
        return
    from rdrkit.syntax import format_kb, source_lines

    canonical = format_kb(ctx.kb)
    text = ctx.text.lstrip("\ufeff").replace("\r\n", "\n")
    if canonical == text:
        return
    got, want = source_lines(text), source_lines(canonical)
    n = next((i for i, (a, b) in enumerate(zip(got, want, strict=False)) if a != b), min(len(got), len(want)))
    line = n + 1
    expected = want[n] if n < len(want) else "(end of file)"
    yield Finding.at(
        RULE,
        ctx.file,
        Span(line, 1, line, len(ctx.line(line)) + 1),
        f"not in canonical format from here on; `rdrkit fmt` writes this line as: {expected.strip()}",
        fix=Fix("reformat the file (rdrkit fmt)", (Edit(1, 1, len(got) + 1, 1, canonical),)),
        help=f"run `rdrkit fmt {ctx.file}`",
    )


RULE = Rule(
    code="RDR403",
    name="non-canonical-format",
    severity="info",
    summary="a file that rdrkit fmt would change",
    doc=__doc__,
    check=check,
    default=False,
    samples=(
        Sample("IF 1 == 1: EXPLORE\n  IF velocity>0 GO RIGHT\n", (2,)),
        Sample("IF 1 == 1: EXPLORE\n  IF velocity > 0: GO RIGHT\n"),
        Sample("IF 1 == 1: EXPLORE\n    IF velocity > 0: GO RIGHT\n", (2,), note="four-space levels"),
    ),
)
