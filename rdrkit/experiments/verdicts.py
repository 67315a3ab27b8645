"""How the paper's claims are told: the closing lines of a run and the claims section of ``tables.md``.

Both say how many claims hold and how they were decided, which do not, which are matched
by construction (never counted), which these results cannot decide; and, when the results
are smaller than the paper's (``--quick``), that their counts are not the paper's.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .claims import ALPHA, NOT_DECIDED, construction_claims, missing_claims

__all__ = [
    "GUIDE",
    "claims_lines",
    "claims_markdown",
    "guide_path",
    "number_text",
    "p_text",
    "scope_notes",
    "table_row",
]

GUIDE = "REPRODUCTION.md"
PAPER_RUNS = 100
PAPER_EPISODES = 100
NOISY_RUNS = 30  # fewer runs than this: a figure's bands are wide


def guide_path() -> Path | None:
    """REPRODUCTION.md: shipped inside the package (a wheel), or the checkout's copy."""
    package = Path(__file__).resolve().parent.parent
    for candidate in (package / GUIDE, package.parent / GUIDE):
        if candidate.is_file():
            return candidate
    return None


def scope_notes(entries: dict[str, Any]) -> list[str]:
    """What these results are not, when they are smaller than the paper's 100 runs x 100 episodes."""
    if not entries:
        return []
    episodes = sorted({int(e["episodes"]) for e in entries.values()})
    runs = sorted({int(e["runs"]) for e in entries.values()})
    notes = []
    if episodes != [PAPER_EPISODES]:
        shown = "/".join(map(str, episodes))
        notes.append(
            f"These results cover {shown} episodes per run, not the paper's {PAPER_EPISODES}: their "
            "interaction counts are not comparable to the paper's tables, and their verdicts are not the "
            "full run's: the full run (rdrkit reproduce without --quick) holds a different set of claims, some "
            f"that fail here and not all that hold here ({GUIDE}, 'Quick mode', lists which)."
        )
    noisy = sorted(n for n, e in entries.items() if int(e["runs"]) < NOISY_RUNS)
    if noisy:
        notes.append(
            f"{', '.join(noisy)}: fewer than {NOISY_RUNS} runs ({'/'.join(map(str, runs))} here), so their "
            "figures' bands are wide and their tests weak."
        )
    return notes


def _decided_by() -> str:
    return (
        f"one-sided Welch (better/worse) or TOST +-10% (similar) tests at {ALPHA} on per-run means, "
        "Holm-corrected across this setting; counts by their stated tolerance"
    )


def claims_lines(claims: list[Any], entries: dict[str, Any] | None = None) -> list[str]:
    """The closing lines: how many hold and how decided, which do not, what else is reported."""
    lines = [f"{sum(c.holds for c in claims)} of {len(claims)} claims hold ({_decided_by()})."]
    failing = [c.id for c in claims if not c.holds]
    if failing:
        lines.append(f"Not holding: {', '.join(failing)}.")
    if entries:
        built = construction_claims(entries)
        if built:
            lines.append(f"Matched by construction, not counted: {', '.join(c.id for c in built)}.")
        lines += scope_notes(entries)
    guide = guide_path()
    where = str(guide) if guide is not None else f"{GUIDE} in rdrkit's source distribution"
    lines.append(f"Every claim, what it needs and why each fails: {where}")
    return lines


def p_text(value: float | None) -> str:
    """A p-value as the tables print it ("-" when there is none)."""
    if value is None:
        return "-"
    return "<0.0001" if value < 1e-4 else f"{value:.4f}"


def number_text(value: float) -> str:
    """An estimate or a bound as the tables print it: three significant digits under 10."""
    return f"{value:.3g}" if abs(value) < 10 else f"{value:.1f}"


def table_row(cells: list[str]) -> str:
    """One Markdown table row (a "|" inside a cell written as "/")."""
    return "| " + " | ".join(cell.replace("|", "/") for cell in cells) + " |"


def claims_markdown(claims: list[Any], entries: dict[str, Any]) -> list[str]:
    """The claims section of tables.md: a table of every claim decided, then the rest."""
    lines = ["## The paper's claims in these results", ""]
    lines += [f"{sum(c.holds for c in claims)} of {len(claims)} claims hold. Decided by {_decided_by()}.", ""]
    lines += [
        "The estimate is the deciding comparison's difference (or count), in its measure's units, "
        "with its 95% interval.",
        "",
        table_row(["claim", "where", "verdict", "deciding comparison", "estimate [95% CI]", "p", "p (Holm)"]),
        table_row(["---"] * 7),
    ]
    for c in claims:
        deciding = c.deciding().label
        interval = f"{number_text(c.estimate)} [{number_text(c.ci95[0])}, {number_text(c.ci95[1])}]"
        verdict = "holds" if c.holds else "**does not hold**"
        lines.append(
            table_row(
                [f"`{c.id}`", c.where, verdict, deciding, interval, p_text(c.p_value), p_text(c.p_holm)]
            )
        )
    lines += ["", "Each claim's words and threshold:", ""]
    lines += [f"- `{c.id}`: {c.text}. Holds when {c.threshold}." for c in claims]
    built = construction_claims(entries)
    if built:
        lines += ["", "### Matched by construction (reported, not counted)", ""]
        lines += [f"- `{c.id}` ({c.where}): {c.text}. {c.detail()}" for c in built]
    missing = missing_claims(entries)
    if missing:
        lines += ["", "### Not run here (an experiment they need is missing)", ""]
        lines += [f"- `{i}`: {text}. Needs {', '.join(names)}." for i, text, names in missing]
    lines += ["", "### Not decided by these results", ""]
    lines += [f"- `{d.id}` ({d.where}): {d.text}. Needs {d.needs}." for d in NOT_DECIDED]
    return lines + [""]
