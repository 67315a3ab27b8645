"""Flags a cornerstone whose values the schema does not allow, or that lacks a feature.

## What it does
Checks each recorded cornerstone against the schema: every feature must be declared, have a
value of the declared type and be one of its declared values (a `{...}` set); and every
declared feature (or, without a schema, every feature the rules on its path read) must have a
value. A value beyond a `[low, high]` range is not reported: a range is the working range the
rules are written for, not a limit on the cases (docs/language.md).

## Why is this bad?
A cornerstone the environment could never produce is not evidence for anything: replaying it
proves nothing, and comparing new rules against it protects no real case. A missing value
makes classifying it fail.

## Example
```rdr
@env rdrkit/SelfDrivingCar-v0
IF 1==1 : EXPLORE
  IF front : DECELERATE
    @cornerstone front=true, front-close=false, left-front=false, left-front-close=false, right-front=false, right-front-close=false, left=false, right=false, velocity=1.2
```

Use instead:
```rdr
@env rdrkit/SelfDrivingCar-v0
IF 1==1 : EXPLORE
  IF front : DECELERATE
    @cornerstone front=true, front-close=false, left-front=false, left-front-close=false, right-front=false, right-front-close=false, left=false, right=false, velocity=1.5
```
"""

from __future__ import annotations

from collections.abc import Iterator

from rdrkit.errors import did_you_mean
from rdrkit.kb import Case, FeatureSpec
from rdrkit.lint import regions as rg
from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Finding
from rdrkit.lint.rule import Rule, Sample
from rdrkit.lint.show import show_value

__all__ = ["RULE"]


def _problems(ctx: LintContext, path: str, case: Case) -> Iterator[str]:
    declared = ctx.schema.features
    if declared is None:
        r = ctx.routes.get(path)
        if r is not None and r.status == "missing":
            yield f"it has no value for '{r.feature}', which the rules on its path read"
        return
    for name, value in case.items():
        spec = declared.get(name)
        if spec is None:
            hint = did_you_mean(name, tuple(declared))
            yield f"unknown feature '{name}'" + (f" (did you mean '{hint}'?)" if hint else "")
        elif spec.type == "bool" and not isinstance(value, bool):
            what = "the name" if isinstance(value, str) else "the number"
            yield f"'{name}' is Boolean, but the cornerstone gives it {what} {show_value(value)}"
        elif spec.type == "number" and isinstance(value, (bool, str)):
            yield f"'{name}' is a number, but the cornerstone gives it {show_value(value)}"
        elif spec.categories is not None and value not in spec.categories:
            hint = did_you_mean(str(value), spec.categories) if isinstance(value, str) else None
            yield (
                f"{name}={show_value(value)} is not a category of '{name}' ({', '.join(spec.categories)})"
                + (f" (did you mean {hint}?)" if hint else "")
            )
        elif spec.type == "number" and spec.values and float(value) not in spec.values:
            yield f"{name}={show_value(value)} is not one of the values of {ctx.schema.origin}"
    missing = [n for n in declared if n not in case]
    if missing:
        yield "it has no value for " + ", ".join(f"'{n}'" for n in missing)


def _fits(case: Case, declared: dict[str, FeatureSpec], regions: dict[str, rg.Region]) -> bool:
    """Whether ``_problems`` has nothing to say about ``case`` (the usual answer, found fast:
    ``check`` runs on every cornerstone of every file)."""
    names = set()
    for name, value in case.items_:  # the pairs as stored: every value is checked
        spec = declared.get(name)
        if spec is None:
            return False
        if spec.type == "bool":
            if not isinstance(value, bool):
                return False
        elif spec.type == "number":
            if isinstance(value, (bool, str)):
                return False
            if spec.values and float(value) not in spec.values:  # a range is no limit: only the set
                return False
        elif spec.categories is not None and value not in spec.categories:
            return False
        names.add(name)
    return all(n in names for n in declared)


def check(ctx: LintContext) -> Iterator[Finding]:
    declared = ctx.schema.features
    regions: dict[str, rg.Region] = {}
    for path, node in ctx.nodes:
        if node.cornerstone is None:
            continue
        if declared is not None and _fits(node.cornerstone, declared, regions):
            continue
        problems = list(_problems(ctx, path, node.cornerstone))
        if problems:
            yield Finding.at(
                RULE,
                ctx.file,
                ctx.cornerstone_span(node),
                "cornerstone the environment cannot produce: " + "; ".join(problems),
                help="record the case exactly as the environment gave it",
            )


RULE = Rule(
    code="RDR304",
    name="cornerstone-out-of-range",
    severity="error",
    summary="a cornerstone with unknown, mistyped, impossible (not in a value set) or missing values",
    doc=__doc__,
    check=check,
    samples=(
        Sample(
            "@env rdrkit/SelfDrivingCar-v0\nIF 1==1 : EXPLORE\n  IF front : DECELERATE\n"
            "    @cornerstone front=true, front-close=false, left-front=false, left-front-close=false, "
            "right-front=false, right-front-close=false, left=false, right=false, velocity=1.2\n",
            (4,),
        ),
        Sample(
            "@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n"
            "    @cornerstone position=-0.5, velocity=0.5\n",
            (),
            note="outside the working range, but a case all the same (docs/language.md)",
        ),
        Sample(
            "@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n"
            "    @cornerstone position=-0.5, velocity=0.05\n"
        ),
        Sample("IF 1==1 : EXPLORE\n  IF velocity > 0 : GO RIGHT\n    @cornerstone position=-0.5\n", (3,)),
        Sample(
            "IF 1==1 : EXPLORE\n  IF front : DECELERATE\n    @cornerstone front=true, velocity=2, fron=true\n",
            (3,),
            env="rdrkit/SelfDrivingCar-v0",
        ),
    ),
)
