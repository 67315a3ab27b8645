"""The claims of the paper's section 6.2, Table 5 and Figure 5: non-persistent and persistent advice.

"Solves" is a last-tenth mean under ``UNSOLVED`` (90%) of the step cap; "large gains" and
"differ greatly" are at least 10% fewer steps; "substantially fewer interactions" is at most
``PERSISTENT_SHARE`` (a quarter) of the non-persistent agent's interaction percentage; "most
of the advice in the first few episodes" is more than half of a run's interactions in its
first tenth of episodes; "around twenty episodes" is 20 +- 5.
"""

from __future__ import annotations

from rdrkit.experiments.paper import USER_AVAILABILITY

from .model import BETTER, COUNT, SIMILAR, Runs, claim
from .ppr import UNSOLVED
from .stats import Test

PERSISTENT_SHARE = 0.25
UNDER_PCT = 1.0
NON_PERSISTENT = ("NPE-O", "NPE-R", "NPE-P", "NPI-O", "NPI-R", "NPI-P")
PERSISTENT = ("PE-O", "PE-R", "PE-P", "PI-O", "PI-R", "PI-P")


def _availability(r: Runs, name: str) -> float:
    """The availability of the experiment's user; for a user not of the paper's Table 2, that of
    the paper's user of the same name (PE-R: the realistic evaluative user)."""
    user = str(r.entries[name].get("user")).split("+")[0]
    if user not in USER_AVAILABILITY:
        kind = "evaluative" if "E" in name.split("-")[0] else "informative"
        user = f"{kind}-{ {'O': 'optimistic', 'R': 'realistic', 'P': 'pessimistic'}[name[-1]] }"
    return USER_AVAILABILITY[user]


@claim(
    "evaluative-advice-early",
    "NPE-O",
    "NPE-R",
    "NPE-P",
    text="Most of the evaluative advice is given in the first few episodes",
    where="section 6.2, Figure 5a",
    kind=BETTER,
    threshold="for NPE-O, NPE-R and NPE-P, the share of a run's interactions in its first tenth of episodes > 0.5",
)
def _advice_early(r: Runs) -> list[Test]:
    return [r.above(n, "advice_first_tenth", 0.5) for n in ("NPE-O", "NPE-R", "NPE-P")]


@claim(
    "evaluative-converges-episode-20",
    "NPE-O",
    text="The evaluative agent takes around twenty episodes to use the advice fully and converge",
    where="section 6.2, Figure 5a",
    kind=COUNT,
    threshold="NPE-O's mean convergence episode within 20 +- 5",
)
def _converges_20(r: Runs) -> list[Test]:
    return [r.count_within("NPE-O", "converged_episode", 20, 5)]


@claim(
    "informative-no-delay",
    "NPE-O",
    "NPI-O",
    text="The informative agent does not suffer the evaluative agent's delay",
    where="section 6.2, Figure 5c",
    kind=BETTER,
    threshold="NPI-O's convergence episode < NPE-O's",
)
def _no_delay(r: Runs) -> list[Test]:
    return [r.less("NPI-O", "NPE-O", "converged_episode")]


@claim(
    "optimistic-evaluative-alike",
    "NPE-O",
    "PE-O",
    text="The evaluative agents advised by the optimistic user perform almost the same",
    where="section 6.2, Figure 5a-b",
    kind=SIMILAR,
    threshold="PE-O within +-10% of NPE-O in mean steps over all episodes (TOST)",
)
def _optimistic_alike(r: Runs) -> list[Test]:
    return [r.similar("PE-O", "NPE-O", "steps")]


@claim(
    "pe-o-slower-than-npe-o",
    "NPE-O",
    "PE-O",
    text="PE-O takes slightly longer to learn than NPE-O",
    where="section 6.2, Figure 5a-b",
    kind=BETTER,
    threshold="PE-O > NPE-O in mean steps over all episodes",
)
def _pe_o_slower(r: Runs) -> list[Test]:
    return [r.greater("PE-O", "NPE-O", "steps")]


@claim(
    "realistic-evaluative-differ-greatly",
    "NPE-R",
    "PE-R",
    text="The evaluative agents advised by the realistic user differ greatly, the persistent one better",
    where="section 6.2, Figure 5a-b",
    kind=BETTER,
    threshold="PE-R < 0.9 x NPE-R in mean steps over all episodes",
)
def _realistic_differ(r: Runs) -> list[Test]:
    return [r.less("PE-R", "NPE-R", "steps", factor=0.9)]


@claim(
    "npe-r-solves-not-optimal",
    "NPE-O",
    "NPE-R",
    text="NPE-R solves the task within the 1,000-step limit but does not find the optimal solution",
    where="section 6.2, Figure 5a",
    kind=BETTER,
    threshold=f"NPE-R's last-tenth mean steps < {UNSOLVED:.0%} of the cap, and > NPE-O's",
)
def _npe_r(r: Runs) -> list[Test]:
    return [
        r.below("NPE-R", "steps_late", UNSOLVED * r.cap("NPE-R")),
        r.greater("NPE-R", "NPE-O", "steps_late"),
    ]


@claim(
    "pe-r-solves",
    "PE-R",
    text="PE-R is able to solve the task",
    where="section 6.2, Figure 5b",
    kind=BETTER,
    threshold=f"PE-R's last-tenth mean steps < {UNSOLVED:.0%} of the step cap",
)
def _pe_r_solves(r: Runs) -> list[Test]:
    return [r.below("PE-R", "steps_late", UNSOLVED * r.cap("PE-R"))]


@claim(
    "pe-r-beats-uql",
    "UQL",
    "PE-R",
    text="PE-R learns the solution faster than unassisted Q-learning, although more than half its advice is wrong",
    where="section 6.2, Figure 5b",
    kind=BETTER,
    threshold="PE-R < UQL in mean steps over all episodes",
)
def _pe_r_uql(r: Runs) -> list[Test]:
    return [r.less("PE-R", "UQL", "steps")]


@claim(
    "optimistic-evaluative-beat-uql",
    "UQL",
    "NPE-O",
    "PE-O",
    text="NPE-O and PE-O learn the solution faster than unassisted Q-learning",
    where="section 6.2, Figure 5a-b",
    kind=BETTER,
    threshold="NPE-O < UQL and PE-O < UQL in mean steps over all episodes",
)
def _optimistic_uql(r: Runs) -> list[Test]:
    return [r.less("NPE-O", "UQL", "steps"), r.less("PE-O", "UQL", "steps")]


@claim(
    "pessimistic-evaluative-unsolved",
    "NPE-P",
    "PE-P",
    text="Neither agent advised by the pessimistic evaluative user (NPE-P, PE-P) solves the task",
    where="section 6.2, Figure 5a-b",
    kind=BETTER,
    threshold=f"NPE-P's and PE-P's last-tenth mean steps > {UNSOLVED:.0%} of the step cap",
)
def _unsolved(r: Runs) -> list[Test]:
    return [r.above(n, "steps_late", UNSOLVED * r.cap(n)) for n in ("NPE-P", "PE-P")]


@claim(
    "npi-o-equals-pi-o",
    "NPI-O",
    "PI-O",
    text="NPI-O and PI-O learn the solution in the same amount of time",
    where="section 6.2, Figure 5c-d",
    kind=SIMILAR,
    threshold="PI-O within +-10% of NPI-O in mean steps over all episodes (TOST)",
)
def _npi_o(r: Runs) -> list[Test]:
    return [r.similar("PI-O", "NPI-O", "steps")]


@claim(
    "npi-r-beats-uql",
    "UQL",
    "NPI-R",
    text="NPI-R learns faster than unassisted Q-learning",
    where="section 6.2, Figure 5c",
    kind=BETTER,
    threshold="NPI-R < UQL in mean steps over all episodes",
)
def _npi_r(r: Runs) -> list[Test]:
    return [r.less("NPI-R", "UQL", "steps")]


@claim(
    "persistent-informative-immediate",
    "PI-O",
    "PI-R",
    text="PI-R learns the solution almost immediately, much like PI-O",
    where="section 6.2, Figure 5d",
    kind=BETTER,
    threshold="for PI-R and PI-O, first-tenth mean steps < 1.1 x last-tenth mean steps, run by run (paired)",
)
def _immediate(r: Runs) -> list[Test]:
    return [r.paired_less(n, "steps_first_tenth", "steps_late", factor=1.1) for n in ("PI-R", "PI-O")]


@claim(
    "pi-r-like-pi-o",
    "PI-O",
    "PI-R",
    text="PI-R learns much like the optimistically advised PI-O",
    where="section 6.2, Figure 5d",
    kind=SIMILAR,
    threshold="PI-R within +-10% of PI-O in mean steps over all episodes (TOST)",
)
def _pi_r_like(r: Runs) -> list[Test]:
    return [r.similar("PI-R", "PI-O", "steps")]


@claim(
    "persistence-improves-steps",
    "NPE-R",
    "PE-R",
    "NPI-R",
    "PI-R",
    text="Persistent agents learn in fewer steps than non-persistent ones when the user is sufficiently "
    "accurate (PE-R vs NPE-R, PI-R vs NPI-R); persistent advice substantially improves performance",
    where="abstract; section 6.2; Figure 5 caption; conclusions",
    kind=BETTER,
    threshold="PE-R < NPE-R and PI-R < NPI-R in mean steps over all episodes",
)
def _persistence(r: Runs) -> list[Test]:
    return [r.less("PE-R", "NPE-R", "steps"), r.less("PI-R", "NPI-R", "steps")]


@claim(
    "persistent-similar-or-better",
    "NPE-O",
    "PE-O",
    "NPE-R",
    "PE-R",
    "NPI-O",
    "PI-O",
    "NPI-R",
    "PI-R",
    text="Persistent agents achieve similar or better performance than non-persistent ones, with accurate enough users",
    where="introduction; conclusions",
    kind=BETTER,
    threshold="for the optimistic and realistic users, each persistent agent < 1.1 x its non-persistent "
    "counterpart in mean steps over all episodes (non-inferiority)",
)
def _similar_or_better(r: Runs) -> list[Test]:
    return [r.less(f"P{k}-{u}", f"NP{k}-{u}", "steps", factor=1.1) for k in "EI" for u in "OR"]


@claim(
    "pi-p-worse-than-npi-p",
    "NPI-P",
    "PI-P",
    text="With the pessimistic user the non-persistent informative agent outperforms the persistent one",
    where="section 6.2, Figure 5c-d",
    kind=BETTER,
    threshold="PI-P > NPI-P in mean steps over all episodes",
)
def _pi_p(r: Runs) -> list[Test]:
    return [r.greater("PI-P", "NPI-P", "steps")]
