"""Why always following kept advice beats PPR in Mountain Car: the Q-values of advised states.

Runs PI-R (PPR) and PI-R-NOPPR (always follow) through the reference ``Trainer`` and, at the
end of every episode, looks at the states the agent holds advice for: the Q-value of the
advised action, the best Q-value of the other actions, and the chance that the greedy choice
(ties broken uniformly, as ``epsilon_greedy`` does) is the advised action. PPR hands the
choice to the greedy policy as its reuse probability fades; whether that works depends on
whether the greedy policy then agrees with the advice. A third reading, PI-R with every Q-value
started at -10 (-1 / (1 - gamma)) instead of 0, shows what changes when untried actions are not
optimistic.

    python -m rdrkit.experiments.why --out experiments/why --runs 10
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from .store import inside, write_atomic_bytes, write_atomic_text

__all__ = ["READINGS", "advised_state_trace", "main", "trace_runs"]

#: (label, experiment name, spec fields changed from the paper's PI-R)
READINGS: tuple[tuple[str, str, dict[str, Any]], ...] = (
    ("PI-R (PPR), Q0 = 0", "PI-R", {}),
    ("PI-R-NOPPR (always follow), Q0 = 0", "PI-R-NOPPR", {}),
    ("PI-R (PPR), Q0 = -10", "PI-R", {"q_init": -10.0}),
)
MEASURES = ("steps", "advised_q", "other_q", "greedy_follows", "advised_states", "reuse")


def advised_state_trace(trainer: Any) -> dict[str, float]:
    """The Q-values of the trainer's advised states now, and how often greedy would follow them."""
    advised = np.flatnonzero(trainer.retained_action >= 0)
    if advised.size == 0:
        return {"advised_q": 0.0, "other_q": 0.0, "greedy_follows": 0.0, "advised_states": 0.0}
    q = trainer.q[advised]
    action = trainer.retained_action[advised]
    mine = q[np.arange(advised.size), action]
    others = q.copy()
    others[np.arange(advised.size), action] = -np.inf
    best = q.max(axis=1)
    ties = (q == best[:, None]).sum(axis=1)
    follows = np.where(mine == best, 1.0 / ties, 0.0)  # the greedy choice is uniform over the ties
    return {
        "advised_q": float(mine.mean()),
        "other_q": float(others.max(axis=1).mean()),
        "greedy_follows": float(follows.mean()),
        "advised_states": float(advised.size),
    }


def trace_runs(name: str, changes: dict[str, Any], runs: int, episodes: int) -> dict[str, list[float]]:
    """Per episode, the mean over ``runs`` runs of every measure in ``MEASURES``."""
    from rdrkit.agents.reference import make_trainer
    from rdrkit.experiments.paper import paper_specs

    spec = next(s for s in paper_specs() if s.name == name)
    spec = replace(spec, episodes=episodes, runs=runs, **changes)
    table = np.zeros((runs, episodes, len(MEASURES)))
    for run in range(runs):
        trainer = make_trainer(spec, run)
        for episode in range(episodes):
            reuse = trainer.ppr_probability()
            steps, _ = trainer.run_episode()
            row = advised_state_trace(trainer) | {"steps": float(steps), "reuse": reuse}
            table[run, episode] = [row[m] for m in MEASURES]
        trainer.env.close()
    means = table.mean(axis=0)
    return {m: [round(float(v), 4) for v in means[:, i]] for i, m in enumerate(MEASURES)}


def _figure(traces: dict[str, dict[str, list[float]]], runs: int) -> bytes:
    import io

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(13, 3.9), layout="constrained")
    FigureCanvasAgg(fig)
    steps_ax, q_ax, follow_ax = fig.subplots(1, 3)
    colors = ("tab:orange", "tab:red", "tab:purple")
    for (label, trace), color in zip(traces.items(), colors, strict=False):
        episodes = np.arange(1, len(trace["steps"]) + 1)
        steps_ax.plot(episodes, trace["steps"], color=color, label=label)
        gap = np.asarray(trace["advised_q"]) - np.asarray(trace["other_q"])
        q_ax.plot(episodes, gap, color=color, label=label)
        follow_ax.plot(episodes, trace["greedy_follows"], color=color, label=label)
    first = next(iter(traces.values()))
    follow_ax.plot(episodes, first["reuse"], color="grey", linestyle=":", label="PPR reuse probability")
    q_ax.axhline(0.0, color="black", linewidth=0.6)
    for ax, title, ylabel in (
        (steps_ax, "(a) Steps per episode", "Steps"),
        (q_ax, "(b) Advised action's Q minus the best other's", "mean over advised states"),
        (follow_ax, "(c) Greedy choice = advised action", "share of advised states"),
    ):
        ax.set_title(title, fontsize=11, loc="left")
        ax.set_xlabel("Episode")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3, linewidth=0.6)
        ax.legend(fontsize=7, framealpha=0.85)
    fig.suptitle(
        f"Why always following kept advice beats PPR (Mountain Car, realistic informative user; "
        f"mean over {runs} runs, reference Trainer)",
        fontsize=10,
    )
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120)
    return buffer.getvalue()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m rdrkit.experiments.why", description=__doc__.splitlines()[0]
    )
    parser.add_argument(
        "--out", type=Path, required=True, help="directory for q_values.json and q_values.png"
    )
    parser.add_argument("--runs", type=int, default=10, help="runs per reading (default 10)")
    parser.add_argument("--episodes", type=int, default=100, help="episodes per run (default 100)")
    parser.add_argument("--replot", action="store_true", help="redraw q_values.png from DIR/q_values.json")
    args = parser.parse_args(argv)
    if not (1 <= args.runs <= 1000 and 1 <= args.episodes <= 10000):
        print("rdrkit: error: --runs is 1 to 1000, --episodes 1 to 10000", file=sys.stderr)
        return 2
    if args.replot:
        from rdrkit.fileio import read_bytes

        document = json.loads(read_bytes(inside(args.out, "q_values.json")).decode("utf-8"))
    else:
        traces = {
            label: trace_runs(name, changes, args.runs, args.episodes) for label, name, changes in READINGS
        }
        document = {
            "runs": args.runs,
            "episodes": args.episodes,
            "measures": list(MEASURES),
            "readings": traces,
        }
        write_atomic_text(inside(args.out, "q_values.json"), json.dumps(document, indent=1) + "\n")
    write_atomic_bytes(inside(args.out, "q_values.png"), _figure(document["readings"], document["runs"]))
    print(f"wrote {args.out}/q_values.json and q_values.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
