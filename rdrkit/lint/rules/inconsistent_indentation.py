"""Flags a rule indented by a different step than the rest of the file.

## What it does
Takes the file's indentation step from its first indented rule and reports each rule or
`NO TRUE NODE`/`NO FALSE NODE` line whose indentation is not its depth times that step.
Wrapped continuation lines may be indented freely and are not checked; tabs are left to
`tab-indentation`. A file indented consistently but not by two spaces is left to
`non-canonical-format`.

## Why is this bad?
Indentation is the tree's structure. When levels are 2 spaces in one place and 3 or 4 in
another, readers misjudge which rule is an exception of which, and a small edit can move a
rule to another parent.

## Example
```rdr
IF 1==1 : EXPLORE
  IF velocity > 0 : GO RIGHT
     IF position > 0 : GO LEFT
```

Use instead:
```rdr
IF 1==1 : EXPLORE
  IF velocity > 0 : GO RIGHT
    IF position > 0 : GO LEFT
```
"""

from __future__ import annotations

import re
from collections.abc import Iterator

from rdrkit.conditions import Span
from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Finding
from rdrkit.lint.rule import Rule, Sample

__all__ = ["RULE"]

_PLACEHOLDER = re.compile(r"^( *)NO\s+(TRUE|FALSE)\s+NODE\b")


def _width(text: str) -> int | None:
    indent = text[: len(text) - len(text.lstrip(" \t"))]
    return None if "\t" in indent else len(indent)


def check(ctx: LintContext) -> Iterator[Finding]:
    rows: list[tuple[int, int, int]] = []  # (line, width, depth)
    level = ctx.kb.level if ctx.kb is not None else len
    for path, node in ctx.nodes:
        if node.span is not None and (w := _width(ctx.line(node.span.line))) is not None:
            rows.append((node.span.line, w, level(path)))
    rows.sort()
    step = next((w // d for _, w, d in rows if d == 1 and w > 0), None)
    if not step:
        return
    node_lines = {line: (w, d) for line, w, d in rows}
    for n, text in enumerate(ctx.lines, 1):
        m = _PLACEHOLDER.match(text)
        if m is None:
            continue
        w = len(m.group(1))
        owner = next(
            (node_lines[k] for k in range(n - 1, 0, -1) if k in node_lines and node_lines[k][0] < w), None
        )
        if owner is not None:
            rows.append((n, w, owner[1] + 1))
    for line, width, depth in sorted(rows):
        if width != depth * step:
            yield Finding.at(
                RULE,
                ctx.file,
                Span(line, 1, line, width + 1),
                f"indented {width} spaces; at depth {depth} with this file's step of {step} "
                f"it should be {depth * step}",
                help="indent every level by the same step (`rdrkit fmt` uses two spaces)",
            )


RULE = Rule(
    code="RDR402",
    name="inconsistent-indentation",
    severity="warning",
    summary="a rule indented by a different step than the rest of the file",
    doc=__doc__,
    check=check,
    samples=(
        Sample("IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n     IF position > 0 : GO LEFT\n", (3,)),
        Sample("IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    IF position > 0 : GO LEFT\n"),
        Sample(
            "IF 1==1 : EXPLORE\n    IF velocity > 0 : GO RIGHT\n        IF position > 0 : GO LEFT\n",
            note="consistent four-space steps: non-canonical-format's business",
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF position < -0.53 AND\n        position > -0.86 : GO RIGHT\n",
            note="a wrapped line may be indented freely",
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n     NO TRUE NODE\n     IF position > 0 : GO LEFT\n",
            (3, 4),
        ),
        Sample(
            "@kind multiple\nIF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n  IF velocity < 0 : GO LEFT\n"
            "  IF position < -1 : GO RIGHT\n",
            note="@kind multiple: siblings stand at one depth",
        ),
    ),
)
