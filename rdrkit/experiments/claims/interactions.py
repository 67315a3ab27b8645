"""The claims of the paper's section 6.2 about Table 5: how often each agent's user interacts.

The paper reads interactions two ways: as a percentage of steps (comparable across agents) and
as a count per run; each claim says which it uses.
"""

from __future__ import annotations

from .model import BETTER, SIMILAR, Runs, claim
from .state_based import NON_PERSISTENT, PERSISTENT, PERSISTENT_SHARE, UNDER_PCT, _availability
from .stats import Test

LARGE_GAIN = 0.9  # "large performance gains": at least 10% fewer steps than unassisted Q-learning
MAJORITY = 4  # of the six persistent agents


@claim(
    "np-interact-at-availability",
    *NON_PERSISTENT,
    text="For non-persistent agents the interaction percentage equals the user's availability",
    where="section 6.2, Table 5",
    kind=SIMILAR,
    threshold="each non-persistent agent's interaction % within +-10% of its user's availability (one-sample TOST)",
)
def _at_availability(r: Runs) -> list[Test]:
    return [r.near(n, "interaction_pct", _availability(r, n)) for n in NON_PERSISTENT]


@claim(
    "persistent-pct-below-availability",
    *PERSISTENT,
    text="For persistent agents the interaction percentage departs from the availability, because of PPR",
    where="section 6.2, Table 5",
    kind=BETTER,
    threshold="each persistent agent's interaction % < its user's availability",
)
def _below_availability(r: Runs) -> list[Test]:
    return [r.below(n, "interaction_pct", _availability(r, n)) for n in PERSISTENT]


@claim(
    "persistent-interact-less",
    *NON_PERSISTENT,
    *PERSISTENT,
    text="Persistent agents require substantially fewer interactions than non-persistent ones",
    where="abstract; section 6.2, Table 5; conclusions",
    kind=BETTER,
    threshold=f"each persistent agent's interaction % < {PERSISTENT_SHARE} x its non-persistent counterpart's",
)
def _interact_less(r: Runs) -> list[Test]:
    return [r.less(p, f"N{p}", "interaction_pct", factor=PERSISTENT_SHARE) for p in PERSISTENT]


@claim(
    "persistent-fewer-interactions",
    *NON_PERSISTENT,
    *PERSISTENT,
    text="The number of interactions the user gives is significantly reduced when advice is retained",
    where="section 6.2, Table 5",
    kind=BETTER,
    threshold="each persistent agent's interactions per run < its non-persistent counterpart's",
)
def _fewer(r: Runs) -> list[Test]:
    return [r.less(p, f"N{p}", "interactions") for p in PERSISTENT]


@claim(
    "persistent-under-1pct",
    *PERSISTENT,
    text="All persistent agents interact on less than 1% of their steps",
    where="section 6.2, Table 5",
    kind=BETTER,
    threshold=f"each persistent agent's interaction % < {UNDER_PCT:g}",
)
def _under_one(r: Runs) -> list[Test]:
    return [r.below(p, "interaction_pct", UNDER_PCT) for p in PERSISTENT]


@claim(
    "majority-persistent-large-gains",
    "UQL",
    *PERSISTENT,
    text="The majority of persistent agents show large performance gains",
    where="section 6.2",
    kind=BETTER,
    threshold=f"at least {MAJORITY} of the 6 persistent agents < {LARGE_GAIN} x UQL in mean steps over all "
    "episodes (Holm within the claim)",
    majority=MAJORITY,
)
def _majority(r: Runs) -> list[Test]:
    return [r.less(p, "UQL", "steps", factor=LARGE_GAIN) for p in PERSISTENT]


@claim(
    "interactions-rise-as-availability-falls",
    *NON_PERSISTENT,
    text="For non-persistent agents, interactions increase as the user's availability decreases",
    where="section 6.2, Table 5",
    kind=BETTER,
    threshold="interactions per run O < R < P, for the evaluative and for the informative agents",
)
def _inverse(r: Runs) -> list[Test]:
    return [r.less(f"NP{k}-{a}", f"NP{k}-{b}", "interactions") for k in "EI" for a, b in ("OR", "RP")]


@claim(
    "np-steps-rise-as-accuracy-falls",
    *NON_PERSISTENT,
    text="Less accurate users make non-persistent agents take more steps (the paper's explanation of the rise)",
    where="section 6.2, Table 5",
    kind=BETTER,
    threshold="steps per run O < R < P, for the evaluative and for the informative agents",
)
def _steps_rise(r: Runs) -> list[Test]:
    return [r.less(f"NP{k}-{a}", f"NP{k}-{b}", "total_steps") for k in "EI" for a, b in ("OR", "RP")]


@claim(
    "persistent-interactions-do-not-rise",
    *PERSISTENT,
    text="For persistent agents interactions do not rise as availability falls: PPR gives similar opportunities",
    where="section 6.2, Table 5",
    kind=BETTER,
    threshold="interactions per run of the R and P users' persistent agents < 1.1 x the O user's, "
    "evaluative and informative (non-inferiority)",
)
def _flat(r: Runs) -> list[Test]:
    return [r.less(f"P{k}-{u}", f"P{k}-O", "interactions", factor=1.1) for k in "EI" for u in "RP"]
