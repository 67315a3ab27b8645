"""The paper's claims we report but do not count: those matched by construction, and those
these results cannot decide (with what each would need).
"""

from __future__ import annotations

from dataclasses import dataclass

from .model import COUNT, Runs, claim
from .rules import MC_RULE_BASED
from .state_based import PERSISTENT
from .stats import Test

__all__ = ["NOT_DECIDED", "NotDecided"]

PAPER_RULE_COUNTS = {"MCRDR-FULL": 2, "MCRDR-HALF": 3, "MCRDR-QUAR": 3, "MCRDR-MID": 3, "SC-RDR": 2}
MC_STATES = 400  # the paper's 20 x 20 bins


@claim(
    "rule-counts-match-paper",
    *PAPER_RULE_COUNTS,
    text="Rule-based agents need 2/3/3/3 interactions (Mountain Car FULL/HALF/QUARTER/MIDDLE) and 2 (car); "
    "the rule users' handoff was chosen to give the number of non-root rules of each knowledge base, "
    "which these are",
    where="Tables 6, 7",
    kind=COUNT,
    threshold="each within 0.5 of the paper's count",
    construction=True,
)
def _counts(r: Runs) -> list[Test]:
    return [r.count_within(n, "interactions", c, 0.5) for n, c in PAPER_RULE_COUNTS.items()]


@claim(
    "persistent-one-interaction-per-pair",
    *PERSISTENT,
    *MC_RULE_BASED,
    text="A persistent agent receives at most one interaction per state-action pair (evaluative) or per state "
    "(informative): the simulated user is built not to advise again",
    where="sections 5.1, 5.3, 6.2",
    kind=COUNT,
    threshold=f"interactions per run at most {3 * MC_STATES} (evaluative) or {MC_STATES} (informative and rule-based)",
    construction=True,
)
def _per_pair(r: Runs) -> list[Test]:
    names = [*PERSISTENT, *MC_RULE_BASED]
    return [r.max_below(n, "interactions", (3 if n.startswith("PE") else 1) * MC_STATES + 0.5) for n in names]


@dataclass(frozen=True)
class NotDecided:
    """A claim of the paper these results cannot decide, and what deciding it would need."""

    id: str
    text: str
    where: str
    needs: str


NOT_DECIDED: tuple[NotDecided, ...] = (
    NotDecided(
        "ppr-disregards-wrong-advice",
        "PPR lets the agent disregard incorrect advice, as its own value estimates show the correct action",
        "sections 6.1, 6.2",
        "per-step logs of the advised action, the action taken and the Q-values; the store keeps "
        "per-episode counts only",
    ),
    NotDecided(
        "pe-r-half-advice-wrong",
        "PE-R outperforms UQL although more than half of all its interactions give wrong advice "
        "(the outperforming is `pe-r-beats-uql`)",
        "section 6.2",
        "per-interaction logs of whether the advice was correct",
    ),
    NotDecided(
        "pi-p-follows-wrong-advice-more",
        "The persistent pessimistic agent takes the advised incorrect action far more often than the non-persistent one",
        "section 6.2",
        "per-step logs of wrong advice followed",
    ),
    NotDecided(
        "noppr-wrong-advice-ignored-early",
        "Early on, small amounts of incorrect advice are ignored because of the car's momentum",
        "section 6.1",
        "per-step logs of wrong advice followed and its effect",
    ),
    NotDecided(
        "mid-ppr-decays-too-slowly",
        "The MIDDLE agents end worse than UQL because PPR's decay is too slow",
        "section 6.3.1",
        "a comparison across settings of the sweep's `ppr_decay` axis (which exists); a claim here is "
        "decided within one setting",
    ),
    NotDecided(
        "same-advice-state-and-rule",
        "State- and rule-based agents receive the same amount of advice in total",
        "section 6.3.1",
        "per-step logs of advice used; an interaction count is not the advice received (one rule covers many states)",
    ),
    NotDecided(
        "car-crashes-unavoidable",
        "The car never reaches 3,000 steps because some random starts make a crash unavoidable",
        "section 6.3.2",
        "per-step logs of crashes and of the start states (the never-reaching is `car-never-3000`)",
    ),
    NotDecided(
        "car-circle-at-low-speed",
        "The natural solution in the car's map is a circle, unobstructed only at low speed",
        "section 4.2",
        "per-step trajectories of the car",
    ),
    NotDecided(
        "table-counts",
        "The tables' absolute interaction counts (Tables 5-7)",
        "Tables 5, 6, 7",
        "a tolerance, which the paper does not state, and one episode count consistent with all of "
        "them, which it lacks (NPI-O's 54,083 at 100% imply at most ~650 episodes, NPE-P's 500,499 at "
        "13.43% at least ~3,700); tables.md shows them beside ours",
    ),
)
