"""``tables.md``: the paper's interaction tables with our numbers beside the paper's."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .paper import PAPER_INTERACTIONS, TABLES
from .store import inside, write_atomic_text
from .verdicts import claims_lines, claims_markdown, scope_notes

__all__ = ["claims_lines", "render_tables", "write_tables", "format_interactions"]


def format_interactions(count: float, pct: float) -> str:
    """``58,355 (100.00%)`` in the paper's style; small counts keep one decimal."""
    number = f"{count:,.0f}" if count >= 100 else f"{count:,.1f}"
    share = "<0.01%" if 0 < pct < 0.01 else f"{pct:.2f}%"
    return f"{number} ({share})"


def _ours(entries: dict[str, Any], name: str) -> str:
    if name not in entries:
        return "not run"
    entry = entries[name]
    return format_interactions(entry["mean_interactions"], entry["interaction_pct"])


def _paper(name: str) -> str:
    if name not in PAPER_INTERACTIONS:
        return "-"
    count, pct = PAPER_INTERACTIONS[name]
    return f"{count:,} ({pct})"


def _row(cells: list[str]) -> str:
    return "| " + " | ".join(cells) + " |"


def _paper_table(title: str, columns: tuple[str, ...], rows: Any, entries: dict[str, Any]) -> list[str]:
    head = ["Agent / user"] + [f"{c}: {who}" for c in columns for who in ("ours", "paper")]
    lines = [f"## {title}", "", _row(head), _row(["---"] * len(head))]
    for row in rows:
        cells = [row.label]
        for name in row.names:
            cells += [_ours(entries, name), _paper(name)]
        lines.append(_row(cells))
    return lines + [""]


def _all_table(entries: dict[str, Any]) -> list[str]:
    head = [
        "Experiment",
        "agent",
        "user",
        "runs",
        "episodes",
        "steps, first 10%",
        "steps, last 10%",
        "reward, last 10%",
        "interactions (ours)",
        "interactions (paper)",
    ]
    lines = ["## Every experiment", "", _row(head), _row(["---"] * len(head))]
    for name, e in entries.items():
        steps = e["mean_steps"]
        head_n = max(1, len(steps) // 10)
        lines.append(
            _row(
                [
                    name,
                    e["agent"],
                    e["user"] or "-",
                    str(e["runs"]),
                    str(e["episodes"]),
                    f"{sum(steps[:head_n]) / head_n:.1f}",
                    f"{e['mean_steps_last_10pct']:.1f}",
                    f"{e['mean_reward_last_10pct']:.1f}",
                    _ours(entries, name),
                    _paper(name),
                ]
            )
        )
    return lines + [""]


def render_tables(entries: dict[str, Any], claims: list[Any]) -> str:
    """The Markdown of ``tables.md``: paper tables first, then every experiment, then claims."""
    lines = [
        "# Results beside the paper's",
        "",
        "Interactions: mean per run (all episodes of a run); the percentage is all interactions",
        "over all steps. The paper's numbers are as printed in its tables.",
        "",
        *(f"**{note}**\n" for note in scope_notes(entries)),
    ]
    for title, columns, rows in TABLES:
        if any(name in entries for row in rows for name in row.names):
            lines += _paper_table(title, columns, rows, entries)
    lines += _all_table(entries)
    if claims:
        lines += claims_markdown(claims, entries)
    return "\n".join(lines)


def write_tables(out: Path, entries: dict[str, Any], claims: list[Any]) -> Path:
    """Write ``DIR/tables.md``; returns its path."""
    path = inside(out, "tables.md")
    write_atomic_text(path, render_tables(entries, claims))
    return path
