"""Flags header declarations that disagree with the environment the file is for.

## What it does
When the header names an environment (`@env ID`) or the file is checked with
`rdrkit validate --env ID`, compares the header's `@env`, `@feature`, `@conclusion` and
`@no-advice` lines with that environment's live schema: an unknown environment id, a
different id than the one validated against, a feature the environment lacks, a different
type, range or value set, a conclusion it lacks or that means another action. A header may
name the codes of a Discrete component (a Boolean, or a number of the values 0..n-1) by a
category of exactly n values, as `rdrkit schema --names` writes it: code i is the i-th name
(not for the paper's two environments, whose built-in schemas are what their rules read).

## Why is this bad?
The header is the contract the other checks (ranges, names, types) rely on. A header that
drifted from the environment makes those checks answer for the wrong world: a range that
is too wide hides out-of-range bounds, an action index that is off gives the wrong advice.

## Example
```rdr
@env rdrkit/MountainCar-v0
@feature velocity number [-1, 1]
IF 1==1 : EXPLORE
```

Use instead:
```rdr
@env rdrkit/MountainCar-v0
@feature velocity number [-0.07, 0.07]
IF 1==1 : EXPLORE
```
"""

from __future__ import annotations

from collections.abc import Iterator

from rdrkit.conditions import Span
from rdrkit.errors import RdrValueError, did_you_mean
from rdrkit.kb import FeatureSpec
from rdrkit.lint import regions as rg
from rdrkit.lint.context import LintContext
from rdrkit.lint.finding import Finding
from rdrkit.lint.reasoning import region_of_spec
from rdrkit.lint.rule import Rule, Sample

__all__ = ["RULE"]


def _header_line(ctx: LintContext, key: str) -> Span | None:
    for n, text in enumerate(ctx.lines, 1):
        if text.lstrip().startswith(key + " "):
            return Span(n, 1, n, len(text) + 1)
    return None


def _codes(live: FeatureSpec, env_id: str) -> int:
    """How many codes a Boolean or a Discrete number feature takes (0..n-1), else 0.

    Not for the paper's two environments: their built-in schemas are what their rules read.
    """
    from rdrkit.envs.schemas import PAPER_ENV_IDS

    if env_id in PAPER_ENV_IDS:
        return 0
    if live.type == "bool":
        return 2
    values = tuple(live.values or ())
    if live.type == "number" and values and values == tuple(float(i) for i in range(len(values))):
        return len(values)
    return 0


def check(ctx: LintContext) -> Iterator[Finding]:
    from rdrkit.envs.schemas import KNOWN_ENV_IDS as ENV_IDS  # the paper's and gymnasium's small envs
    from rdrkit.envs.schemas import schema_for

    if ctx.kb is None:
        return
    header = ctx.kb.header
    env_line = _header_line(ctx, "@env")
    # A header that declares its own features is the schema of an env rdrkit does not know.
    if header.env and header.env not in ENV_IDS and not header.features:
        hint = did_you_mean(header.env, ENV_IDS)
        yield Finding.at(
            RULE,
            ctx.file,
            env_line,
            f"unknown environment '{header.env}'" + (f"; did you mean '{hint}'?" if hint else ""),
            help=f"known: {', '.join(ENV_IDS)}",
        )
    env_id = ctx.env_id or (header.env if header.env in ENV_IDS else None)
    if env_id is None:
        return
    try:
        env = schema_for(env_id)
    except RdrValueError:
        return
    if ctx.env_id and header.env and header.env != ctx.env_id:
        yield Finding.at(
            RULE,
            ctx.file,
            env_line,
            f"the header says this file is for '{header.env}', but it is validated against '{env_id}'",
        )
    features = {f.name: f for f in env.features}
    for spec in header.features:
        live = features.get(spec.name)
        problem = None
        if live is None:
            hint = did_you_mean(spec.name, tuple(features))
            problem = f"{env_id} has no feature '{spec.name}'" + (f"; did you mean '{hint}'?" if hint else "")
        elif (
            spec.categories is not None
            and live.categories is None
            and _codes(live, env_id) == len(spec.categories)
        ):
            pass  # the header names the codes 0..n-1 of a Discrete component (rdrkit schema --names)
        elif live.type != spec.type:
            problem = f"'{spec.name}' is a {live.type} in {env_id}, not a {spec.type}"
            if spec.categories is not None and _codes(live, env_id):
                problem += (
                    f", unless the header names each of its {_codes(live, env_id)} codes "
                    f"({len(spec.categories)} names are given)"
                )
            if live.categories is not None:
                codes = ", ".join(f"{i} is {v}" for i, v in enumerate(live.categories))
                problem += (
                    f" (its values by name: {', '.join(live.categories)}); a rule names them, "
                    f"`{spec.name} == {live.categories[0]}`, where the codes were written before ({codes})"
                )
        elif live.categories != spec.categories:
            problem = (
                f"'{spec.name}' has the categories {', '.join(live.categories or ())} in {env_id}, "
                f"but the header declares {', '.join(spec.categories or ())}"
            )
        elif region_of_spec(live) != region_of_spec(spec):
            problem = (
                f"'{spec.name}' ranges over {rg.describe(region_of_spec(live))} in {env_id}, "
                f"but the header declares {rg.describe(region_of_spec(spec))}"
            )
        if problem:
            yield Finding.at(RULE, ctx.file, spec.span, problem)
    actions = {c.name: c.action for c in env.conclusions}
    for cspec in header.conclusions:
        if cspec.name == env.no_advice and cspec.action is None:
            continue
        if cspec.name not in actions:
            hint = did_you_mean(cspec.name, tuple(actions))
            yield Finding.at(
                RULE,
                ctx.file,
                cspec.span,
                f"{env_id} has no conclusion '{cspec.name}'" + (f"; did you mean '{hint}'?" if hint else ""),
            )
        elif cspec.action is not None and cspec.action != actions[cspec.name]:
            yield Finding.at(
                RULE,
                ctx.file,
                cspec.span,
                f"'{cspec.name}' is action {actions[cspec.name]} in "
                f"{env_id}, but the header maps it to {cspec.action}",
            )
    if header.no_advice and header.no_advice != env.no_advice:
        yield Finding.at(
            RULE,
            ctx.file,
            _header_line(ctx, "@no-advice"),
            f"the no-advice conclusion of {env_id} is '{env.no_advice}', not '{header.no_advice}'",
        )


RULE = Rule(
    code="RDR205",
    name="schema-mismatch",
    severity="error",
    summary="header declarations that disagree with the environment",
    doc=__doc__,
    check=check,
    samples=(
        Sample("@env rdrkit/MountainCar-v0\n@feature velocity number [-1, 1]\nIF 1==1 : EXPLORE\n", (2,)),
        Sample("@env rdrkit/MountainCar-v0\n@feature velocity number [-0.07, 0.07]\nIF 1==1 : EXPLORE\n"),
        Sample("@env rdrkit/MountainCar-v1\nIF 1==1 : EXPLORE\n", (1,)),
        Sample("@env rdrkit/MountainCar-v0\n@conclusion GO RIGHT -> 0\nIF 1==1 : EXPLORE\n", (2,)),
        Sample("@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n", (1,), env="rdrkit/SelfDrivingCar-v0"),
        Sample("@feature front bool\nIF 1==1 : EXPLORE\n", (1,), env="rdrkit/MountainCar-v0"),
        Sample("@feature front bool\nIF 1==1 : EXPLORE\n", (), note="no environment to compare with"),
        Sample("@env CartPole-v1\n@feature pole-angle number [-1, 1]\nIF 1==1 : EXPLORE\n", (2,)),
        Sample("@env Taxi-v3\n@feature passenger number [0, 4] {0, 1, 2, 3, 4}\nIF 1==1 : EXPLORE\n", (2,)),
        Sample("@env Taxi-v3\n@feature destination category {red, green, yellow, blue}\nIF 1==1 : EXPLORE\n"),
        Sample(
            "@env mypkg:Corridor-v0\n@feature cell number [0, 9]\nIF 1==1 : EXPLORE\n",
            (),
            note="an env rdrkit does not know, whose header declares its own schema",
        ),
    ),
)
