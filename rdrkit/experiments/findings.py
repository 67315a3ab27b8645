"""The paper's findings as checks on a summary: which of them our numbers show.

Each check runs only when the experiments it needs are in the summary, so a single config
(``experiments/ppr.toml``) gets the findings that apply to it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .paper import USER_AVAILABILITY

__all__ = ["Finding", "check_findings"]


@dataclass(frozen=True)
class Finding:
    """One of the paper's claims, whether our results show it, and the numbers that decide."""

    claim: str
    holds: bool
    detail: str


def _early(entry: dict[str, Any]) -> float:
    """Mean steps over the first fifth of the episodes (at least 1)."""
    steps = entry["mean_steps"]
    head = steps[: max(1, len(steps) // 5)]
    return sum(head) / len(head)


def _total_reward(entry: dict[str, Any]) -> float:
    return sum(entry["mean_reward"]) / len(entry["mean_reward"])


def check_findings(entries: dict[str, dict[str, Any]]) -> list[Finding]:
    """The findings the present experiments can decide, in the paper's order."""
    out: list[Finding] = []
    have = entries.keys()

    def present(*names: str) -> bool:
        return all(n in have for n in names)

    nonpersistent = [n for n in ("NPE-O", "NPE-R", "NPE-P", "NPI-O", "NPI-R", "NPI-P") if n in have]
    if nonpersistent:
        gaps = {
            n: entries[n]["interaction_pct"] - USER_AVAILABILITY[entries[n]["user"]]
            for n in nonpersistent
            if entries[n]["user"] in USER_AVAILABILITY
        }
        worst = max(gaps.items(), key=lambda kv: abs(kv[1]))
        out.append(
            Finding(
                "non-persistent agents interact at the user's availability",
                all(abs(g) <= 2.0 for g in gaps.values()),
                f"largest gap {worst[1]:+.2f} points ({worst[0]}); tolerance 2 points",
            )
        )
    pairs = [(f"NP{k}-{s}", f"P{k}-{s}") for k in "EI" for s in "ORP"]
    pairs = [p for p in pairs if present(*p)]
    if pairs:
        ratios = {
            p: entries[p]["interaction_pct"] / max(entries[np_]["interaction_pct"], 1e-9) for np_, p in pairs
        }
        worst = max(ratios.items(), key=lambda kv: kv[1])
        out.append(
            Finding(
                "persistent agents interact on a small fraction of the non-persistent agents' steps",
                worst[1] <= 0.25,
                f"largest ratio of interaction percentages, persistent/non-persistent: {worst[1]:.3f} "
                f"({worst[0]}); threshold 0.25",
            )
        )
    for env, state, rules in (
        (
            "Mountain Car",
            [f"MCP-{k}" for k in ("FULL", "HALF", "QUAR", "MID")],
            [f"MCRDR-{k}" for k in ("FULL", "HALF", "QUAR", "MID")],
        ),
        ("the car", ["SC-STATE"], ["SC-RDR"]),
    ):
        if any(n in have for n in state) and any(n in have for n in rules):
            s = min(entries[n]["mean_interactions"] for n in state if n in have)
            r = max(entries[n]["mean_interactions"] for n in rules if n in have)
            out.append(
                Finding(
                    f"rule-based users need a handful of interactions where state-based users need many ({env})",
                    r <= 10 and s >= 5 * r,
                    f"rule-based at most {r:.1f}, state-based at least {s:.1f} interactions per run",
                )
            )
    if present("UQL", "PI-R"):
        a, b = _early(entries["PI-R"]), _early(entries["UQL"])
        out.append(
            Finding(
                "PI-R learns faster than unassisted Q-learning early on",
                a < b,
                f"mean steps over the first fifth of episodes: PI-R {a:.1f}, UQL {b:.1f}",
            )
        )
    if present("PI-R", "PI-R-NOPPR"):
        a, b = entries["PI-R"]["mean_steps_last_10pct"], entries["PI-R-NOPPR"]["mean_steps_last_10pct"]
        out.append(
            Finding(
                "PPR ends better than always following retained advice (PI-R vs PI-R-NOPPR)",
                a < b,
                f"mean steps over the last tenth of episodes: PI-R {a:.1f}, PI-R-NOPPR {b:.1f}",
            )
        )
    if present("SC-UQL", "SC-RDR"):
        a, b = _total_reward(entries["SC-RDR"]), _total_reward(entries["SC-UQL"])
        out.append(
            Finding(
                "the rule-assisted car earns more reward than unassisted Q-learning",
                a > b,
                f"mean reward per episode: SC-RDR {a:.1f}, SC-UQL {b:.1f}",
            )
        )
    return out
