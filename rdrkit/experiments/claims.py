"""The paper's claims as checks on a summary: which of them our numbers show.

Every check and its threshold were written from the paper's wording before the study's runs
were looked at, and are not tuned afterwards. The paper reports no variance and no test, so
"faster", "worse" and "fewer" are comparisons of means over runs, "the same" is a relative
difference of at most ``ALIKE`` (10%), and "does not solve" is a mean of at least
``UNSOLVED`` (90%) of the step cap. Each check runs only when every experiment it needs is
in the summary, so a single config gets the claims that apply to it.

Steps are per episode and averaged over runs; "all episodes" is the mean of the per-episode
means, "early" the first fifth of the episodes, "late" the last tenth (at least one each).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from .paper import USER_AVAILABILITY

__all__ = ["ALIKE", "CLAIM_IDS", "UNSOLVED", "Claim", "check_claims"]

ALIKE = 0.10  # "the same", "similar", "no significant difference": within 10% of the larger
UNSOLVED = 0.90  # "not able to solve": late mean steps at >= 90% of the step cap
AVAILABILITY_GAP = 2.0  # percentage points
PERSISTENT_RATIO = 0.25  # persistent / non-persistent interaction percentage
FEW_RULES = 10  # "a handful" of interactions per run
MANY_TIMES = 5  # state-based users need at least this many times more
UNDER_PCT = 1.0  # "less than 1% of steps"
PAPER_RULE_COUNTS = {"MCRDR-FULL": 2, "MCRDR-HALF": 3, "MCRDR-QUAR": 3, "MCRDR-MID": 3, "SC-RDR": 2}
COUNT_TOLERANCE = 0.5


@dataclass(frozen=True)
class Claim:
    """One of the paper's claims: where it is made, whether our results show it, and why."""

    id: str
    text: str
    holds: bool
    measure: dict[str, float] = field(default_factory=dict)
    threshold: str = ""

    def detail(self) -> str:
        """The numbers compared and the rule, on one line."""
        numbers = ", ".join(f"{k} {_show(v)}" for k, v in self.measure.items())
        return f"{numbers}; {self.threshold}" if numbers else self.threshold


def _show(value: float) -> str:
    return f"{value:.3f}" if abs(value) < 10 else f"{value:.1f}"


def _all(e: dict[str, Any]) -> float:
    steps = e["mean_steps"]
    return sum(steps) / len(steps)


def _early(e: dict[str, Any]) -> float:
    steps = e["mean_steps"]
    head = steps[: max(1, len(steps) // 5)]
    return sum(head) / len(head)


def _late(e: dict[str, Any]) -> float:
    return float(e["mean_steps_last_10pct"])


def _reward(e: dict[str, Any]) -> float:
    return sum(e["mean_reward"]) / len(e["mean_reward"])


def _cap(e: dict[str, Any]) -> int:
    return e["spec"].get("max_steps") or (3000 if "SelfDriving" in e["env"] else 1000)


def _alike(a: float, b: float) -> bool:
    return abs(a - b) <= ALIKE * max(abs(a), abs(b), 1e-9)


Check = Callable[[dict[str, dict[str, Any]]], Claim | None]
_CHECKS: list[tuple[str, tuple[str, ...], Check]] = []


def _claim(claim_id: str, *needs: str) -> Callable[[Check], Check]:
    def register(check: Check) -> Check:
        _CHECKS.append((claim_id, needs, check))
        return check

    return register


NON_PERSISTENT = ("NPE-O", "NPE-R", "NPE-P", "NPI-O", "NPI-R", "NPI-P")
PERSISTENT = ("PE-O", "PE-R", "PE-P", "PI-O", "PI-R", "PI-P")
LIMITS = ("FULL", "HALF", "QUAR", "MID")


@_claim("np-interact-at-availability", *NON_PERSISTENT)
def _availability(e: dict) -> Claim:
    gaps = {
        n: e[n]["interaction_pct"] - USER_AVAILABILITY[e[n]["user"].split("+")[0]] for n in NON_PERSISTENT
    }
    return Claim(
        "",
        "For non-persistent agents the interaction percentage equals the user's availability (section 7.2, Table 5)",
        all(abs(g) <= AVAILABILITY_GAP for g in gaps.values()),
        {f"{n} gap": round(g, 3) for n, g in gaps.items()},
        f"every gap between interaction % and availability within {AVAILABILITY_GAP} points",
    )


@_claim("persistent-interact-less", *NON_PERSISTENT, *PERSISTENT)
def _persistent_less(e: dict) -> Claim:
    ratios = {p: e[p]["interaction_pct"] / max(e[f"N{p}"]["interaction_pct"], 1e-9) for p in PERSISTENT}
    return Claim(
        "",
        "Persistent agents require substantially fewer interactions than non-persistent ones (section 7.2, Table 5)",
        all(r <= PERSISTENT_RATIO for r in ratios.values()),
        {f"{p}/N{p}": round(r, 4) for p, r in ratios.items()},
        f"every persistent/non-persistent interaction % ratio <= {PERSISTENT_RATIO}",
    )


@_claim("persistent-under-1pct", *PERSISTENT)
def _under_one(e: dict) -> Claim:
    return Claim(
        "",
        "All persistent agents interact on less than 1% of their steps (section 7.2)",
        all(e[p]["interaction_pct"] < UNDER_PCT for p in PERSISTENT),
        {p: e[p]["interaction_pct"] for p in PERSISTENT},
        f"every persistent agent's interaction % < {UNDER_PCT}",
    )


@_claim("interactions-rise-as-availability-falls", *NON_PERSISTENT)
def _inverse(e: dict) -> Claim:
    counts = {n: e[n]["mean_interactions"] for n in NON_PERSISTENT}
    rising = all(counts[f"NP{k}-O"] < counts[f"NP{k}-R"] < counts[f"NP{k}-P"] for k in "EI")
    return Claim(
        "",
        "For non-persistent agents, interactions increase as the user's availability decreases (section 7.2)",
        rising,
        counts,
        "mean interactions per run O < R < P, for evaluative and for informative",
    )


def _mc_rules(scope: str) -> tuple[str, ...]:
    return (
        tuple(f"{p}-{k}" for p in ("MCP", "MCRDR") for k in LIMITS)
        if scope == "mc"
        else ("SC-STATE", "SC-RDR")
    )


for _scope, _where, _state, _rules in (
    ("mc", "Mountain Car, Table 6", [f"MCP-{k}" for k in LIMITS], [f"MCRDR-{k}" for k in LIMITS]),
    ("car", "self-driving car, Table 7", ["SC-STATE"], ["SC-RDR"]),
):

    def _few(e: dict, where: str = _where, state: list = _state, rules: list = _rules) -> Claim:
        s = min(e[n]["mean_interactions"] for n in state)
        r = max(e[n]["mean_interactions"] for n in rules)
        return Claim(
            "",
            f"Rule-based users need far fewer interactions than state-based users ({where})",
            r <= FEW_RULES and s >= MANY_TIMES * r,
            {"rule-based, most": r, "state-based, fewest": s},
            f"rule-based <= {FEW_RULES} per run and state-based >= {MANY_TIMES}x that",
        )

    _claim(f"rules-few-interactions-{_scope}", *_state, *_rules)(_few)


@_claim("rule-counts-match-paper", *PAPER_RULE_COUNTS)
def _counts(e: dict) -> Claim:
    ours = {n: e[n]["mean_interactions"] for n in PAPER_RULE_COUNTS}
    return Claim(
        "",
        "Rule-based agents need 2/3/3/3 interactions (Mountain Car FULL/HALF/QUARTER/MIDDLE) and 2 (car) (Tables 6, 7)",
        all(abs(ours[n] - c) <= COUNT_TOLERANCE for n, c in PAPER_RULE_COUNTS.items()),
        ours,
        f"each within {COUNT_TOLERANCE} of the paper's count",
    )


@_claim("pi-r-faster-early", "UQL", "PI-R")
def _early_lead(e: dict) -> Claim:
    a, b = _early(e["PI-R"]), _early(e["UQL"])
    return Claim(
        "",
        "Both persistent informative agents immediately outperform unassisted Q-learning (section 7.1, Figure 4)",
        a < b,
        {"PI-R early": a, "UQL early": b},
        "PI-R < UQL, mean steps over the first fifth of episodes",
    )


@_claim("ppr-ends-better", "PI-R", "PI-R-NOPPR")
def _ppr(e: dict) -> Claim:
    a, b = _late(e["PI-R"]), _late(e["PI-R-NOPPR"])
    return Claim(
        "",
        "PPR continues to outperform always following retained advice, which degrades (section 7.1, Figure 4)",
        a < b,
        {"PI-R late": a, "PI-R-NOPPR late": b},
        "PI-R < PI-R-NOPPR, mean steps over the last tenth of episodes",
    )


@_claim("ppr-beats-uql-throughout", "UQL", "PI-R")
def _ppr_uql(e: dict) -> Claim:
    a, b = _all(e["PI-R"]), _all(e["UQL"])
    la, lb = _late(e["PI-R"]), _late(e["UQL"])
    return Claim(
        "",
        "The PPR agent continues to outperform the unassisted agent (section 7.1, Figure 4)",
        a < b and la <= lb,
        {"PI-R all": a, "UQL all": b, "PI-R late": la, "UQL late": lb},
        "PI-R < UQL over all episodes, and PI-R <= UQL over the last tenth",
    )


@_claim("persistence-improves-steps", "NPE-R", "PE-R", "NPI-R", "PI-R")
def _persistence(e: dict) -> Claim:
    m = {n: _all(e[n]) for n in ("NPE-R", "PE-R", "NPI-R", "PI-R")}
    return Claim(
        "",
        "Persistent agents learn in fewer steps than non-persistent ones with a sufficiently accurate "
        "user (abstract, section 7.2, Figure 5: PE-R vs NPE-R, PI-R vs NPI-R)",
        m["PE-R"] < m["NPE-R"] and m["PI-R"] < m["NPI-R"],
        m,
        "PE-R < NPE-R and PI-R < NPI-R, mean steps over all episodes",
    )


@_claim("pe-r-beats-uql", "UQL", "PE-R")
def _pe_r(e: dict) -> Claim:
    a, b = _all(e["PE-R"]), _all(e["UQL"])
    return Claim(
        "",
        "PE-R learns the solution faster than unassisted Q-learning (section 7.2, Figure 5b)",
        a < b,
        {"PE-R all": a, "UQL all": b},
        "PE-R < UQL, mean steps over all episodes",
    )


@_claim("npi-o-equals-pi-o", "NPI-O", "PI-O")
def _npi_o(e: dict) -> Claim:
    a, b = _all(e["NPI-O"]), _all(e["PI-O"])
    return Claim(
        "",
        "NPI-O and PI-O learn the solution in the same amount of time (section 7.2)",
        _alike(a, b),
        {"NPI-O all": a, "PI-O all": b},
        f"within {ALIKE:.0%} of each other, mean steps over all episodes",
    )


@_claim("pi-p-worse-than-npi-p", "NPI-P", "PI-P")
def _pi_p(e: dict) -> Claim:
    a, b = _all(e["PI-P"]), _all(e["NPI-P"])
    return Claim(
        "",
        "With the pessimistic user the non-persistent informative agent outperforms the persistent one (section 7.2)",
        a > b,
        {"PI-P all": a, "NPI-P all": b},
        "PI-P > NPI-P, mean steps over all episodes",
    )


@_claim("pessimistic-evaluative-unsolved", "NPE-P", "PE-P")
def _unsolved(e: dict) -> Claim:
    late = {n: _late(e[n]) for n in ("NPE-P", "PE-P")}
    return Claim(
        "",
        "Neither agent advised by the pessimistic evaluative user (NPE-P, PE-P) solves the task (section 7.2)",
        all(late[n] >= UNSOLVED * _cap(e[n]) for n in late),
        {f"{n} late": v for n, v in late.items()},
        f"both >= {UNSOLVED:.0%} of the step cap, mean steps over the last tenth",
    )


@_claim("state-rule-alike-mc", *_mc_rules("mc"))
def _alike_mc(e: dict) -> Claim:
    m = {n: _all(e[n]) for n in _mc_rules("mc")}
    return Claim(
        "",
        "State-based and rule-based agents perform alike in Mountain Car (section 7.3.1, Figure 6)",
        all(_alike(m[f"MCP-{k}"], m[f"MCRDR-{k}"]) for k in LIMITS),
        m,
        f"each MCP-X within {ALIKE:.0%} of MCRDR-X, mean steps over all episodes",
    )


@_claim("state-rule-alike-car", "SC-STATE", "SC-RDR")
def _alike_car(e: dict) -> Claim:
    s, r = e["SC-STATE"], e["SC-RDR"]
    m = {
        "SC-STATE steps": _all(s),
        "SC-RDR steps": _all(r),
        "SC-STATE reward": _reward(s),
        "SC-RDR reward": _reward(r),
    }
    return Claim(
        "",
        "State-based and rule-based car agents run a similar number of steps and collect a similar reward (section 7.3.2, Figure 7)",
        _alike(m["SC-STATE steps"], m["SC-RDR steps"]) and _alike(m["SC-STATE reward"], m["SC-RDR reward"]),
        m,
        f"steps and reward each within {ALIKE:.0%}, means over all episodes",
    )


@_claim("mid-worse-than-uql", "UQL", "MCP-MID", "MCRDR-MID")
def _mid(e: dict) -> Claim:
    m = {n: _late(e[n]) for n in ("UQL", "MCP-MID", "MCRDR-MID")}
    return Claim(
        "",
        "The minimal-advice agents (MCP-MID, MCRDR-MID) end up with a worse behaviour than unassisted Q-learning (section 7.3.1)",
        m["MCP-MID"] > m["UQL"] and m["MCRDR-MID"] > m["UQL"],
        m,
        "MCP-MID > UQL and MCRDR-MID > UQL, mean steps over the last tenth",
    )


@_claim("car-rules-more-reward", "SC-UQL", "SC-RDR")
def _car_reward(e: dict) -> Claim:
    a, b = _reward(e["SC-RDR"]), _reward(e["SC-UQL"])
    return Claim(
        "",
        "The rule-assisted car earns more reward than unassisted Q-learning (section 7.3.2, Figure 7b)",
        a > b,
        {"SC-RDR reward": a, "SC-UQL reward": b},
        "SC-RDR > SC-UQL, mean reward per episode",
    )


@_claim("car-assisted-beat-uql", "SC-UQL", "SC-STATE", "SC-RDR")
def _car(e: dict) -> Claim:
    m = {
        f"{n} {what}": f(e[n])
        for n in ("SC-UQL", "SC-STATE", "SC-RDR")
        for what, f in (("steps", _all), ("reward", _reward))
    }
    return Claim(
        "",
        "Both assisted car agents outperform unassisted Q-learning in steps and reward (section 7.3.2, Figure 7)",
        all(m[f"{n} {w}"] > m[f"SC-UQL {w}"] for n in ("SC-STATE", "SC-RDR") for w in ("steps", "reward")),
        m,
        "SC-STATE and SC-RDR > SC-UQL in mean steps and in mean reward over all episodes",
    )


#: Every claim's id, in the order they are checked and listed.
CLAIM_IDS: tuple[str, ...] = tuple(claim_id for claim_id, _, _ in _CHECKS)


def check_claims(entries: dict[str, dict[str, Any]]) -> list[Claim]:
    """The claims the present experiments can decide, in ``CLAIM_IDS`` order."""
    out = []
    for claim_id, needs, check in _CHECKS:
        if all(n in entries for n in needs):
            claim = check(entries)
            if claim is not None:
                measure = {k: round(float(v), 4) for k, v in claim.measure.items()}
                out.append(Claim(claim_id, claim.text, bool(claim.holds), measure, claim.threshold))
    return out
