"""The claims of the paper's section 6.3, Tables 6-7 and Figures 6-7: rule-based against state-based advice,
with the abstract's and introduction's claims about rules.

"Much less interaction" is at most ``RULE_SHARE`` (a fifth) of the state-based user's
interactions per run; "similar" and "no significant difference" are within +-10% (TOST).
"""

from __future__ import annotations

import itertools

from .model import BETTER, COUNT, SIMILAR, Runs, claim
from .stats import Test

LIMITS = ("FULL", "HALF", "QUAR", "MID")
RULE_SHARE = 0.2
MC_STATE_BASED = tuple(f"MCP-{k}" for k in LIMITS)
MC_RULE_BASED = tuple(f"MCRDR-{k}" for k in LIMITS)
CAR = ("SC-UQL", "SC-STATE", "SC-RDR")


@claim(
    "state-rule-alike-mc",
    *MC_STATE_BASED,
    *MC_RULE_BASED,
    text="State-based and rule-based agents perform alike in Mountain Car, regardless of the advice delivery method",
    where="abstract; section 6.3.1, Figure 6 and its caption; conclusions",
    kind=SIMILAR,
    threshold="each MCRDR-X within +-10% of MCP-X in mean steps over all episodes (TOST)",
)
def _alike_mc(r: Runs) -> list[Test]:
    return [r.similar(f"MCRDR-{k}", f"MCP-{k}", "steps") for k in LIMITS]


@claim(
    "mid-worse-than-uql",
    "UQL",
    "MCP-MID",
    "MCRDR-MID",
    text="The minimal-advice agents (MCP-MID, MCRDR-MID) end up with a worse behaviour than unassisted Q-learning",
    where="section 6.3.1, Figure 6",
    kind=BETTER,
    threshold="MCP-MID > UQL and MCRDR-MID > UQL in mean steps over the last tenth of episodes",
)
def _mid(r: Runs) -> list[Test]:
    return [r.greater("MCP-MID", "UQL", "steps_late"), r.greater("MCRDR-MID", "UQL", "steps_late")]


@claim(
    "rules-few-interactions-mc",
    *MC_STATE_BASED,
    *MC_RULE_BASED,
    text="Rule-based users need much less interaction than state-based users in Mountain Car",
    where="abstract; section 6.3.1, Table 6; conclusions",
    kind=BETTER,
    threshold=f"each MCRDR-X's interactions per run < {RULE_SHARE} x MCP-X's",
)
def _few_mc(r: Runs) -> list[Test]:
    return [r.less(f"MCRDR-{k}", f"MCP-{k}", "interactions", factor=RULE_SHARE) for k in LIMITS]


@claim(
    "rules-improve-on-state-mc",
    *MC_STATE_BASED,
    *MC_RULE_BASED,
    text="The more informationally rich rule-based interaction improves the agent's performance over state-based advice",
    where="introduction",
    kind=BETTER,
    threshold="each MCRDR-X < MCP-X in mean steps over all episodes",
)
def _improve_mc(r: Runs) -> list[Test]:
    return [r.less(f"MCRDR-{k}", f"MCP-{k}", "steps") for k in LIMITS]


@claim(
    "rules-beat-uql-mc",
    "UQL",
    *MC_RULE_BASED,
    text="Rule-based advice improves on unassisted learning in Mountain Car",
    where="introduction; section 3",
    kind=BETTER,
    threshold="each MCRDR-X < UQL in mean steps over all episodes",
)
def _rules_uql(r: Runs) -> list[Test]:
    return [r.less(f"MCRDR-{k}", "UQL", "steps") for k in LIMITS]


@claim(
    "car-assisted-beat-uql",
    *CAR,
    text="Both assisted car agents outperform unassisted Q-learning, with a higher step count and reward",
    where="section 6.3.2, Figure 7",
    kind=BETTER,
    threshold="SC-STATE > SC-UQL and SC-RDR > SC-UQL in mean steps and in mean reward over all episodes",
)
def _car(r: Runs) -> list[Test]:
    return [r.greater(n, "SC-UQL", m) for n in ("SC-STATE", "SC-RDR") for m in ("steps", "reward")]


@claim(
    "car-never-3000",
    *CAR,
    text="The car agents never reach the 3,000-step limit",
    where="section 6.3.2, Figure 7a",
    kind=COUNT,
    threshold="no episode of any run of SC-UQL, SC-STATE or SC-RDR reaches the step cap",
)
def _never_cap(r: Runs) -> list[Test]:
    return [r.max_below(n, "max_steps", r.cap(n)) for n in CAR]


@claim(
    "state-rule-alike-car",
    "SC-STATE",
    "SC-RDR",
    text="State-based and rule-based car agents run a similar number of steps and collect a similar reward",
    where="abstract; section 6.3.2, Figure 7 and its caption; conclusions",
    kind=SIMILAR,
    threshold="SC-RDR within +-10% of SC-STATE in mean steps and in mean reward over all episodes (TOST)",
)
def _alike_car(r: Runs) -> list[Test]:
    return [r.similar("SC-RDR", "SC-STATE", "steps"), r.similar("SC-RDR", "SC-STATE", "reward")]


@claim(
    "rules-few-interactions-car",
    "SC-STATE",
    "SC-RDR",
    text="The rule-based car user needs much less interaction than the state-based one",
    where="abstract; section 6.3.2, Table 7; conclusions",
    kind=BETTER,
    threshold=f"SC-RDR's interactions per run < {RULE_SHARE} x SC-STATE's",
)
def _few_car(r: Runs) -> list[Test]:
    return [r.less("SC-RDR", "SC-STATE", "interactions", factor=RULE_SHARE)]


@claim(
    "rules-improve-on-state-car",
    "SC-STATE",
    "SC-RDR",
    text="The rule-based interaction improves the car agent's performance over state-based advice",
    where="introduction",
    kind=BETTER,
    threshold="SC-RDR > SC-STATE in mean reward over all episodes",
)
def _improve_car(r: Runs) -> list[Test]:
    return [r.greater("SC-RDR", "SC-STATE", "reward")]


#: Tables 6 and 7 print every rule-study percentage as "<0.01%".
TABLE_PCT = 0.01


@claim(
    "state-interactions-fall-with-knowledge",
    *MC_STATE_BASED,
    text="The less a state-based user knows, the fewer interactions it gives: FULL > HALF > QUARTER > MIDDLE",
    where="section 6.3.1, Table 6",
    kind=BETTER,
    threshold="MCP-FULL > MCP-HALF > MCP-QUAR > MCP-MID in interactions per run, each step one-sided",
)
def _knowledge_order(r: Runs) -> list[Test]:
    return [r.greater(f"MCP-{a}", f"MCP-{b}", "interactions") for a, b in itertools.pairwise(LIMITS)]


@claim(
    "rules-under-001pct",
    *MC_RULE_BASED,
    "SC-RDR",
    text="Rule-based agents interact on less than 0.01% of their steps",
    where="Tables 6, 7",
    kind=BETTER,
    threshold=f"each rule-based agent's interaction % < {TABLE_PCT:g}",
)
def _rules_pct(r: Runs) -> list[Test]:
    return [r.below(n, "interaction_pct", TABLE_PCT) for n in (*MC_RULE_BASED, "SC-RDR")]


@claim(
    "state-rule-study-under-001pct",
    *MC_STATE_BASED,
    "SC-STATE",
    text="The rule study's state-based agents interact on less than 0.01% of their steps",
    where="Tables 6, 7",
    kind=BETTER,
    threshold=f"each of MCP-FULL/HALF/QUAR/MID and SC-STATE's interaction % < {TABLE_PCT:g}",
)
def _state_pct(r: Runs) -> list[Test]:
    return [r.below(n, "interaction_pct", TABLE_PCT) for n in (*MC_STATE_BASED, "SC-STATE")]
