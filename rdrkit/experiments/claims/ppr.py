"""The claims of the paper's section 6.1 and Figure 4: PPR against always following kept advice.

"Early" is the first fifth of the episodes, "late" the last tenth; "does not solve" is a
late mean of at least ``UNSOLVED`` (90%) of the step cap (the paper: the agent "cannot build
the required momentum to solve the task").
"""

from __future__ import annotations

from .model import BETTER, Runs, claim
from .stats import Test

UNSOLVED = 0.90


@claim(
    "fig4-assisted-faster-early",
    "UQL",
    "PI-R",
    "PI-R-NOPPR",
    text="Both persistent informative agents, with and without PPR, immediately outperform unassisted Q-learning",
    where="section 6.1, Figure 4",
    kind=BETTER,
    threshold="PI-R < UQL and PI-R-NOPPR < UQL in mean steps over the first fifth of episodes",
)
def _assisted_early(r: Runs) -> list[Test]:
    return [r.less("PI-R", "UQL", "steps_early"), r.less("PI-R-NOPPR", "UQL", "steps_early")]


@claim(
    "noppr-degrades",
    "PI-R-NOPPR",
    text="Always following kept advice works in the first episodes, then degrades as wrong advice accumulates",
    where="section 6.1, Figure 4",
    kind=BETTER,
    threshold="PI-R-NOPPR's first-fifth mean steps < its last-tenth mean steps, run by run (paired)",
)
def _noppr_degrades(r: Runs) -> list[Test]:
    return [r.paired_less("PI-R-NOPPR", "steps_early", "steps_late")]


@claim(
    "noppr-stuck",
    "PI-R-NOPPR",
    text="Eventually the agent that always follows kept advice cannot build the momentum to solve the task",
    where="section 6.1, Figure 4",
    kind=BETTER,
    threshold=f"PI-R-NOPPR's last-tenth mean steps > {UNSOLVED:.0%} of the step cap",
)
def _noppr_stuck(r: Runs) -> list[Test]:
    return [r.above("PI-R-NOPPR", "steps_late", UNSOLVED * r.cap("PI-R-NOPPR"))]


@claim(
    "ppr-ends-better",
    "PI-R",
    "PI-R-NOPPR",
    text="PPR continues to outperform always following retained advice",
    where="section 6.1, Figure 4; conclusions",
    kind=BETTER,
    threshold="PI-R < PI-R-NOPPR in mean steps over the last tenth of episodes",
)
def _ppr_ends_better(r: Runs) -> list[Test]:
    return [r.less("PI-R", "PI-R-NOPPR", "steps_late")]


@claim(
    "ppr-beats-uql-throughout",
    "UQL",
    "PI-R",
    text="The PPR agent continues to outperform the unassisted agent",
    where="section 6.1, Figure 4",
    kind=BETTER,
    threshold="PI-R < UQL in mean steps over all episodes and over the last tenth",
)
def _ppr_uql(r: Runs) -> list[Test]:
    return [r.less("PI-R", "UQL", "steps"), r.less("PI-R", "UQL", "steps_late")]


@claim(
    "ppr-hurts-accurate-advice",
    "PI-O",
    "PI-O-NOPPR",
    text="With 100% accurate advice, PPR may lower the agent's performance against always following it",
    where="section 6.1",
    kind=BETTER,
    threshold="PI-O-NOPPR < PI-O in mean steps over all episodes (needs a PI-O-NOPPR experiment: "
    "agent pi-noppr, user informative-optimistic)",
)
def _ppr_hurts(r: Runs) -> list[Test]:
    return [r.less("PI-O-NOPPR", "PI-O", "steps")]
