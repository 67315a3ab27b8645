"""``summary.json`` and the tidy ``episodes.csv``: the numbers of every experiment.

Definitions (docs/experiments.md gives the reasons):

- ``mean_interactions``: the interactions of one run (all its episodes), averaged over runs;
- ``interaction_pct``: 100 x all interactions / all steps, pooled over runs and episodes
  (the paper's "% interactions / total steps");
- ``mean_steps``, ``mean_reward``: per episode, the mean over runs;
- ``steps_ci95`` / ``reward_ci95``: per episode, the 95% confidence interval of that mean
  (mean +- 1.96 standard errors), the band drawn in the figures;
- ``per_run``: one number per run for each measure the paper's claims compare (``PER_RUN``),
  computed from the stored runs: the claims' tests compare runs, not episodes.
"""

from __future__ import annotations

import dataclasses
import io
import json
import math
from pathlib import Path
from typing import Any

from .paper import PAPER_INTERACTIONS
from .store import inside, write_atomic_text

__all__ = [
    "PER_RUN",
    "REQUIRED_KEYS",
    "per_run_measures",
    "summarise",
    "summary_document",
    "write_episodes_csv",
    "write_summary",
]

REQUIRED_KEYS = (
    "runs",
    "episodes",
    "mean_interactions",
    "interaction_pct",
    "mean_steps",
    "mean_reward",
    "per_run",
)
Z95 = 1.959963984540054


def _round(values: Any, digits: int = 4) -> list[float]:
    return [round(float(v), digits) for v in values]


def _band(values: Any) -> tuple[Any, Any]:
    """The per-episode mean and the half-width of its 95% confidence interval, over runs."""
    import numpy as np

    mean = values.mean(axis=0)
    runs = values.shape[0]
    if runs < 2:
        return mean, np.zeros_like(mean)
    return mean, Z95 * values.std(axis=0, ddof=1) / math.sqrt(runs)


#: The per-run measures, each a number per run (``summarise`` writes them as ``per_run``).
PER_RUN = {
    "steps": "mean steps per episode, all episodes",
    "steps_early": "mean steps per episode, first fifth of the episodes",
    "steps_first_tenth": "mean steps per episode, first tenth of the episodes",
    "steps_late": "mean steps per episode, last tenth of the episodes",
    "reward": "mean reward per episode, all episodes",
    "total_steps": "steps of the whole run",
    "max_steps": "steps of the run's longest episode",
    "interactions": "interactions of the whole run",
    "interaction_pct": "100 x interactions / steps, over the run",
    "advice_first_tenth": "share of the run's interactions given in its first tenth of episodes (0 if none)",
    "converged_episode": "first episode from which 5 episodes average within 10% of the run's last-tenth level",
}
CONVERGE_WINDOW = 5
CONVERGE_WITHIN = 0.10


def per_run_measures(steps: Any, reward: Any, interactions: Any) -> dict[str, Any]:
    """``PER_RUN``'s measures from arrays of runs x episodes, each an array with one value per run."""
    import numpy as np

    episodes = steps.shape[1]
    fifth, tenth = max(1, episodes // 5), max(1, episodes // 10)
    late = steps[:, -tenth:].mean(axis=1)
    total = steps.sum(axis=1)
    given = interactions.sum(axis=1)
    early_given = interactions[:, :tenth].sum(axis=1)
    window = min(CONVERGE_WINDOW, episodes)
    smooth = np.lib.stride_tricks.sliding_window_view(steps, window, axis=1).mean(axis=2)
    reached = smooth <= (1 + CONVERGE_WITHIN) * late[:, None]
    # a run whose windows never come that close converges at its last window (argmax gives 0)
    first = np.where(reached.any(axis=1), reached.argmax(axis=1), smooth.shape[1] - 1) + 1
    return {
        "steps": steps.mean(axis=1),
        "steps_early": steps[:, :fifth].mean(axis=1),
        "steps_first_tenth": steps[:, :tenth].mean(axis=1),
        "steps_late": late,
        "reward": reward.mean(axis=1),
        "total_steps": total,
        "max_steps": steps.max(axis=1),
        "interactions": given,
        "interaction_pct": 100.0 * given / np.maximum(total, 1.0),
        "advice_first_tenth": np.divide(early_given, given, out=np.zeros_like(given), where=given > 0),
        "converged_episode": first.astype(float),
    }


def summarise(spec: Any, results: Any) -> dict[str, Any]:
    """The summary entry of one experiment from its RunResults (arrays of runs x episodes)."""
    steps = results.steps.astype(float)
    reward = results.reward.astype(float)
    interactions = results.interactions.astype(float)
    mean_steps, steps_half = _band(steps)
    mean_reward, reward_half = _band(reward)
    per_run = interactions.sum(axis=1)
    total_steps = float(steps.sum())
    tail = max(1, spec.episodes // 10)
    entry: dict[str, Any] = {
        "env": spec.env,
        "agent": spec.agent,
        "user": spec.user,
        "runs": int(steps.shape[0]),
        "episodes": int(steps.shape[1]),
        "mean_interactions": round(float(per_run.mean()), 3),
        "interaction_pct": round(100.0 * float(interactions.sum()) / total_steps, 5) if total_steps else 0.0,
        "mean_steps": _round(mean_steps),
        "mean_reward": _round(mean_reward),
        "steps_ci95": [_round(mean_steps - steps_half), _round(mean_steps + steps_half)],
        "reward_ci95": [_round(mean_reward - reward_half), _round(mean_reward + reward_half)],
        "mean_interactions_per_episode": _round(interactions.mean(axis=0)),
        "std_interactions": round(float(per_run.std(ddof=1)) if len(per_run) > 1 else 0.0, 3),
        "mean_total_steps": round(total_steps / steps.shape[0], 3),
        "mean_steps_last_10pct": round(float(mean_steps[-tail:].mean()), 3),
        "mean_reward_last_10pct": round(float(mean_reward[-tail:].mean()), 3),
        "run_mean_steps_se": round(float(steps.mean(axis=1).std(ddof=1) / math.sqrt(steps.shape[0])), 3)
        if steps.shape[0] > 1
        else 0.0,
        "spec": dataclasses.asdict(spec),
        "per_run": {k: _round(v) for k, v in per_run_measures(steps, reward, interactions).items()},
    }
    if spec.name in PAPER_INTERACTIONS:
        count, pct = PAPER_INTERACTIONS[spec.name]
        entry["paper"] = {"mean_interactions": count, "interaction_pct": pct}
    return entry


def summary_document(entries: dict[str, dict[str, Any]], claims: list[Any]) -> dict[str, Any]:
    """The whole ``summary.json`` object (no timestamps: the same seeds give the same bytes).

    ``claims`` are the counted claims, each with its estimate, 95% interval, p-value (raw and
    Holm-corrected), verdict and tests; ``matched_by_construction`` are reported, not counted;
    ``not_run`` lack an experiment; ``not_decided`` cannot be decided from these data.
    """
    from .claims import NOT_DECIDED, construction_claims, missing_claims

    return {
        "format": 2,  # 2: claims decided by tests, with per_run measures
        "band": "95% confidence interval of the mean over runs (mean +- 1.96 standard errors)",
        "experiments": entries,
        "claims_decided_by": "one-sided Welch t-test (better/worse; paired within a run), TOST with a "
        "+-10% margin (similar), stated tolerance (counts); p-values Holm-corrected across the claims "
        "of this setting, level 0.05; every test on per-run means (experiments.*.per_run)",
        "claims": [dataclasses.asdict(c) for c in claims],
        "claims_hold": f"{sum(c.holds for c in claims)} of {len(claims)}",
        "matched_by_construction": [dataclasses.asdict(c) for c in construction_claims(entries)],
        "not_run": [{"id": i, "text": t, "needs": list(n)} for i, t, n in missing_claims(entries)],
        "not_decided": [dataclasses.asdict(d) for d in NOT_DECIDED],
    }


def write_summary(out: Path, document: dict[str, Any]) -> Path:
    """Write ``DIR/summary.json``; returns its path."""
    path = inside(out, "summary.json")
    write_atomic_text(path, json.dumps(document, indent=1, allow_nan=False) + "\n")  # strict JSON
    return path


def _number(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else format(float(value), ".10g")


def write_episodes_csv(out: Path, results: dict[str, Any]) -> Path:
    """Write ``DIR/episodes.csv``: one row per experiment, run and episode."""
    buffer = io.StringIO()
    buffer.write("experiment,run,episode,steps,reward,interactions\n")
    for name, result in results.items():
        for row, run in enumerate(result.runs):
            steps = result.steps[row].tolist()
            reward = result.reward[row].tolist()
            inter = result.interactions[row].tolist()
            buffer.writelines(
                f"{name},{run},{episode + 1},{steps[episode]},{_number(reward[episode])},{inter[episode]}\n"
                for episode in range(len(steps))
            )
    path = inside(out, "episodes.csv")
    write_atomic_text(path, buffer.getvalue())
    return path
