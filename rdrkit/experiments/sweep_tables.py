"""A sweep's ``tables.md``: which claims hold in which setting, and each claim's test in each.

Read from ``sweep.json`` alone (``sweep_markdown``), so ``rdrkit sweep`` writes it with its
other outputs and ``python -m rdrkit.experiments.sweep_tables DIR`` writes it again for a
sweep directory written before it existed (nothing is recomputed, ``timings.json`` is left
as it is).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from .store import inside, write_atomic_text
from .verdicts import number_text, p_text, table_row

__all__ = ["sweep_markdown", "write_sweep_tables"]


def _matrix(document: dict[str, Any]) -> list[str]:
    """Claims x settings: "yes", "**no**", or "-" where the claim is not decided there."""
    settings = document["settings"]
    lines = [
        table_row(["claim", *(f"`{s['name']}`" for s in settings)]),
        table_row(["---"] * (len(settings) + 1)),
    ]
    verdicts = [{c["id"]: c["holds"] for c in s["claims"]} for s in settings]
    for claim_id in document["claim_ids"]:
        cells = ["-" if claim_id not in v else ("yes" if v[claim_id] else "**no**") for v in verdicts]
        lines.append(table_row([f"`{claim_id}`", *cells]))
    lines.append(table_row(["holding", *(s["claims_hold"] for s in settings)]))
    return lines


def _setting(setting: dict[str, Any]) -> list[str]:
    """One setting's claims: verdict, estimate with its 95% interval, p and Holm's p."""
    lines = [f"### `{setting['name']}`: {setting['claims_hold']} claims hold", ""]
    lines += [table_row(["claim", "verdict", "estimate [95% CI]", "p", "p (Holm)"]), table_row(["---"] * 5)]
    for c in setting["claims"]:
        low, high = c["ci95"]
        interval = f"{number_text(c['estimate'])} [{number_text(low)}, {number_text(high)}]"
        verdict = "holds" if c["holds"] else "**does not hold**"
        lines.append(
            table_row([f"`{c['id']}`", verdict, interval, p_text(c["p_value"]), p_text(c["p_holm"])])
        )
    return [*lines, ""]


def sweep_markdown(document: dict[str, Any]) -> str:
    """``tables.md`` of a sweep document (``sweep.json``)."""
    config = document["config"]
    sweep = config["sweep"]
    runs, episodes = sweep.get("runs", "the paper's"), sweep.get("episodes", "the paper's")
    lines = [
        "# The paper's claims in every setting of the sweep",
        "",
        f"{len(document['settings'])} settings ({config['design']}), {runs} runs x {episodes} episodes per "
        "experiment. A claim holds when its one-sided Welch (better/worse) or TOST +-10% (similar) "
        "test rejects at 0.05 after Holm's correction across the claims of its setting; counts by "
        "their stated tolerance. The estimate is the deciding comparison's difference (or count), "
        "in its measure's units, with its 95% interval; each claim's threshold is in sweep.json.",
        "",
        "## Which claims hold where",
        "",
        *_matrix(document),
        "",
        "## Each setting's tests",
        "",
    ]
    for setting in document["settings"]:
        lines += _setting(setting)
    return "\n".join(lines)


def write_sweep_tables(out: Path, document: dict[str, Any]) -> Path:
    """``DIR/tables.md`` from the sweep document."""
    path = inside(out, "tables.md")
    write_atomic_text(path, sweep_markdown(document))
    return path


def main(argv: list[str] | None = None) -> int:
    """``python -m rdrkit.experiments.sweep_tables DIR``: DIR/tables.md from DIR/sweep.json."""
    from rdrkit.fileio import read_text

    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m rdrkit.experiments.sweep_tables DIR", file=sys.stderr)
        return 2
    out = Path(args[0])
    try:
        document = json.loads(read_text(inside(out, "sweep.json")))
    except (OSError, ValueError) as exc:
        print(f"rdrkit: error: {out / 'sweep.json'}: {exc}", file=sys.stderr)
        return 2
    print(write_sweep_tables(out, document))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
