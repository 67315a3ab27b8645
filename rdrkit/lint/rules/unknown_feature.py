"""Flags a feature that the schema does not declare, with the closest declared name.

## What it does
Checks every feature a rule reads against the schema: the features the file's header
declares (`@feature`), the environment the header names (`@env`), or, under
`rdrkit validate --env ID`, the live environment's feature space. Suggests the closest
known name ("did you mean").

## Why is this bad?
A case from the environment never has a value for an unknown feature, so the rule fails with
a missing-feature error at run time, or, worse, never fires. It is usually a typo
(`velocty`) or a name from another environment.

## Example
```rdr
@env rdrkit/MountainCar-v0
IF 1==1 : EXPLORE
  IF velocty > 0 : GO RIGHT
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

__all__ = ["RULE"]


def _rename_all(ctx: LintContext, name: str, hint: str) -> Fix | None:
    """Replace every use of ``name`` (not only this one): a partial rename would change answers."""
    spans = [use.span for _, _, use, used, _ in ctx.uses if used == name]
    if any(s is None for s in spans):
        return None
    edits = tuple(Edit(s.line, s.column, s.end_line, s.end_column, hint) for s in spans)
    return Fix(f"replace every '{name}' with '{hint}'", edits, safe=False, renames=((name, hint),))


def check(ctx: LintContext) -> Iterator[Finding]:
    known = ctx.schema.features
    if known is None:
        return
    names = tuple(known)
    for node, _, use, name, _ in ctx.uses:
        if name not in known:
            hint = close_name(use.name, names)
            fix = _rename_all(ctx, name, hint) if hint else None
            yield Finding.at(
                RULE,
                ctx.file,
                use.span or node.span,
                f"unknown feature '{use.name}'" + (f"; did you mean '{hint}'?" if hint else ""),
                fix=fix,
                help=f"{ctx.schema.origin} declares: {', '.join(names)}",
            )


RULE = Rule(
    code="RDR201",
    name="unknown-feature",
    severity="error",
    summary="a feature the schema does not declare (with did-you-mean)",
    doc=__doc__,
    check=check,
    samples=(
        Sample("@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n  IF velocty > 0 : GO RIGHT\n", (3,)),
        Sample("@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n"),
        Sample(
            "@feature speed number [0, 1]\nIF 1==1 : EXPLORE\n  IF speed > 0 AND 0 < sped : GO RIGHT\n",
            (3,),
        ),
        Sample(
            "IF 1==1 : EXPLORE\n  IF anything > 0 : GO RIGHT\n", note="no schema: nothing to check against"
        ),
        Sample("IF 1==1 : EXPLORE\n  IF rigth : TURN LEFT\n", (2,), env="rdrkit/SelfDrivingCar-v0"),
    ),
)
