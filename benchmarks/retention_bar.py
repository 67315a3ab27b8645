"""The retention bar (issue 21, item 2): does a retention keep good advice and shed bad advice?

Fixed before any run of the strategy it judges. Mountain Car, 100 episodes, at least 60 paired
runs (run ``i`` of every experiment has the same streams, so runs are compared pairwise), mean
steps per episode, each with its 95% confidence interval:

- *good advice is kept*: MCRDR-FULL and PI-R: every 10-episode block after the first at or under
  300 steps, and the whole-run mean within 1.3x of the same agent without PPR (PI-R-NOPPR;
  MCRDR-FULL with retention ``always``);
- *bad advice is shed*: PE-P, PI-P, MCRDR-MID and MCRDR-REVERSED (the bundled user with the
  reversed rules): last-tenth mean at or under 1.1x UQL's last tenth;
- *mixed advice, reported beside the bar* (no threshold): MCRDR-MIXED (``velocity < 0: GO LEFT``
  right, ``velocity >= 0: GO LEFT`` wrong): whole-run and last-tenth means against UQL's;
- *the car*: SC-RDR's last-tenth steps at least SC-UQL's (more is better there);
- *the teaching session*: two rules taught before the first step (``velocity < 0: GO LEFT``,
  ``velocity >= 0: GO RIGHT``), seeds 0-9, each run through the session's own trainer
  (``rdrkit.tui.trainer_factory.make_trainer``): no 10-episode block worse (more steps, mean
  over the seeds) than the no-rules run of the same seeds, and blocks 2-10 at or under 300.

How a line is decided (fixed with the thresholds): a line *holds* when its estimate (the mean
over runs, or the ratio of two means) meets the threshold, and *fails* otherwise; the bar holds
when every line holds. Beside each verdict the 95% interval says whether the run count decides
it: ``clear`` when the whole interval lies on the verdict's side of the threshold, ``noise``
when it straddles it.
Intervals: Student's t for a mean over runs and for a paired difference; for a ratio of two
means, the percentile interval of 2000 paired bootstrap resamples of the runs (seeded, so the
table is the same on every machine).

    python benchmarks/retention_bar.py                       # the default strategy, 60 runs
    python benchmarks/retention_bar.py --retention ppr,floor,trial --runs 100
    python benchmarks/retention_bar.py --engine reference --runs 10   # the per-run Trainer

The teaching-session line always runs the session's trainer (the reference ``Trainer``).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout, no install needed

MC = "rdrkit/MountainCar-v0"
BLOCK = 10
TEACH_SEEDS = tuple(range(10))
#: The strategy judged when ``--retention`` is not given.
DEFAULT_RETENTION = "trial"

# The thresholds, exactly as issue 21 states them.
BLOCK_CAP = 300.0  # steps, every 10-episode block after the first (good advice; the session)
NOPPR_RATIO = 1.3  # whole-run mean within 1.3x of the same agent without PPR
UQL_RATIO = 1.1  # last-tenth mean at or under 1.1x UQL's last tenth

GOOD = ("MCRDR-FULL", "PI-R")
BAD = ("PE-P", "PI-P", "MCRDR-MID", "MCRDR-REVERSED")
_T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262}
_T975 |= {10: 2.228, 12: 2.179, 15: 2.131, 20: 2.086, 25: 2.060, 30: 2.042, 40: 2.021, 60: 2.000}
_T975 |= {120: 1.980}


@dataclass(frozen=True)
class Line:
    """One line of the bar: what it measures, the estimate, its interval, and the verdict."""

    group: str
    what: str
    estimate: float
    low: float
    high: float
    threshold: str
    holds: bool | None  # None: reported only
    clear: bool | None
    by: str = ""  # how far a failing estimate lies past its threshold (reporting only)

    def row(self) -> str:
        verdict = "reported" if self.holds is None else ("holds" if self.holds else "**fails**")
        if self.holds is False and self.by:
            verdict += f" by {self.by}"
        if self.holds is not None:
            verdict += ", clear" if self.clear else ", noise"
        return (
            f"| {self.group} | {self.what} | {self.estimate:.3g} [{self.low:.3g}, {self.high:.3g}] "
            f"| {self.threshold} | {verdict} |"
        )


def t975(df: int) -> float:
    """Student's t, 97.5th percentile (the largest tabled df not above ``df``: conservative)."""
    return _T975[max(k for k in _T975 if k <= max(df, 1))] if df < 120 else (1.96 if df > 1000 else 1.98)


def mean_interval(x: np.ndarray) -> tuple[float, float, float]:
    """(mean, low, high): the 95% t-interval of the mean of ``x`` (one value per run)."""
    m = float(np.mean(x))
    if len(x) < 2:
        return m, m, m
    half = t975(len(x) - 1) * float(np.std(x, ddof=1)) / np.sqrt(len(x))
    return m, m - half, m + half


def ratio_interval(a: np.ndarray, b: np.ndarray) -> tuple[float, float, float]:
    """(mean(a) / mean(b), low, high): a paired bootstrap over runs (rows of a and b pair up)."""
    rng = np.random.default_rng(0)
    picks = rng.integers(0, len(a), size=(2000, len(a)))
    ratios = a[picks].mean(axis=1) / b[picks].mean(axis=1)
    low, high = np.percentile(ratios, [2.5, 97.5])
    return float(a.mean() / b.mean()), float(low), float(high)


def blocks(steps: np.ndarray) -> np.ndarray:
    """Per run, the mean steps of each 10-episode block: (runs, episodes // 10)."""
    runs, episodes = steps.shape
    return steps[:, : episodes // BLOCK * BLOCK].reshape(runs, -1, BLOCK).mean(axis=2)


def last_tenth(steps: np.ndarray) -> np.ndarray:
    return steps[:, -max(1, steps.shape[1] // 10) :].mean(axis=1)


def at_most(group: str, what: str, x: np.ndarray, cap: float) -> Line:
    m, lo, hi = mean_interval(x)
    by = f"{m - cap:.3g} steps"
    return Line(group, what, m, lo, hi, f"<= {cap:g}", m <= cap, hi <= cap if m <= cap else lo > cap, by)


def ratio_at_most(group: str, what: str, a: np.ndarray, b: np.ndarray, cap: float) -> Line:
    r, lo, hi = ratio_interval(a, b)
    by = f"{r - cap:.2g}x ({100 * (r / cap - 1):.0f}% over)"
    return Line(group, what, r, lo, hi, f"<= {cap:g}x", r <= cap, hi <= cap if r <= cap else lo > cap, by)


def good_lines(name: str, steps: np.ndarray, noppr: np.ndarray) -> list[Line]:
    out = []
    for k, column in enumerate(blocks(steps).T[1:], start=2):
        out.append(at_most("good advice kept", f"{name} block {k} steps", column, BLOCK_CAP))
    out.append(
        ratio_at_most(
            "good advice kept",
            f"{name} whole run / without PPR",
            steps.mean(axis=1),
            noppr.mean(axis=1),
            NOPPR_RATIO,
        )
    )
    return out


def specs(retention: str, runs: int, episodes: int, seed: int) -> dict[str, object]:
    """The experiments of the bar, in ``retention`` (the reference agents in their own)."""
    from rdrkit.agents import ExperimentSpec
    from rdrkit.experiments.paper import paper_specs

    paper = {s.name: s for s in paper_specs()}
    base = dict(runs=runs, episodes=episodes, seed=seed)
    out: dict[str, object] = {}
    for name in ("MCRDR-FULL", "PI-R", "PE-P", "PI-P", "MCRDR-MID", "SC-RDR"):
        out[name] = replace(paper[name], retention=retention, **base)
    out["MCRDR-REVERSED"] = ExperimentSpec(
        "MCRDR-REVERSED", MC, "rdr", "rules:mc_reversed", retention=retention, **base
    )
    out["MCRDR-MIXED"] = ExperimentSpec(
        "MCRDR-MIXED", MC, "rdr", "rules:mc_mixed", retention=retention, **base
    )
    return out


def references(runs: int, episodes: int, seed: int) -> dict[str, object]:
    """What the bar compares with: UQL, SC-UQL and the agents without PPR."""
    from rdrkit.experiments.paper import paper_specs

    paper = {s.name: s for s in paper_specs()}
    base = dict(runs=runs, episodes=episodes, seed=seed)
    return {
        "UQL": replace(paper["UQL"], **base),
        "SC-UQL": replace(paper["SC-UQL"], **base),
        "PI-R-NOPPR": replace(paper["PI-R-NOPPR"], **base),
        "MCRDR-FULL-NOPPR": replace(paper["MCRDR-FULL"], name="MCRDR-FULL-NOPPR", retention="always", **base),
    }


def run_all(named: dict[str, object], engine: str) -> dict[str, np.ndarray]:
    """Steps (runs, episodes) of every experiment in ``named``, by name."""
    if engine == "compiled":
        from rdrkit.agents import run_batches

        jobs = [(s, tuple(range(s.runs))) for s in named.values()]  # type: ignore[attr-defined]  # named holds ExperimentSpecs
        results = run_batches(jobs)
        return {n: r.steps for n, r in zip(named, results, strict=True)}
    from rdrkit.agents import run_reference

    out = {}
    for name, spec in named.items():
        rows = [run_reference(spec, r).steps[0] for r in range(spec.runs)]  # type: ignore[attr-defined]  # named holds ExperimentSpecs
        out[name] = np.array(rows)
    return out


def taught_kb(env_id: str):
    """The teaching session's KB with the two rules taught before the first step."""
    from rdrkit.agents.rdr_model import insert_rule
    from rdrkit.kb import Provenance
    from rdrkit.syntax import parse_condition
    from rdrkit.tui.session import new_kb

    kb = new_kb(env_id)
    for text, speed, conclusion in (("velocity < 0", -0.01, "GO LEFT"), ("velocity >= 0", 0.01, "GO RIGHT")):
        case = {"position": -0.5, "velocity": speed}
        provenance = Provenance(by="teacher", episode=0, step=0)
        kb, _ = insert_rule(kb, case, parse_condition(text), conclusion, provenance)
    return kb


def no_rules_kb(env_id: str):
    """The session's baseline: a new KB, no rules."""
    from rdrkit.tui.session import new_kb

    return new_kb(env_id)


def session_steps(retention: str, kb_of: Callable[[str], object], episodes: int) -> np.ndarray:
    """Steps (seeds, episodes) of the session's own trainer, seeds 0-9, nobody advising."""
    from rdrkit.tui.trainer_factory import make_trainer

    rows = []
    for seed in TEACH_SEEDS:
        trainer = make_trainer(MC, agent="rdr", advisor=None, seed=seed, kb=kb_of(MC), retention=retention)
        for _ in range(episodes):
            trainer.run_episode()  # type: ignore[attr-defined]  # make_trainer returns a Trainer
        rows.append(list(trainer.episode_steps))
    return np.array(rows)


def session_lines(taught: np.ndarray, none: np.ndarray) -> list[Line]:
    out = []
    bt, bn = blocks(taught), blocks(none)
    for k in range(bt.shape[1]):
        m, lo, hi = mean_interval(bt[:, k] - bn[:, k])
        out.append(
            Line(
                "teaching session",
                f"block {k + 1}: taught - no rules",
                m,
                lo,
                hi,
                "<= 0",
                m <= 0,
                hi <= 0 if m <= 0 else lo > 0,
                f"{m:.3g} steps",
            )
        )
    for k in range(1, bt.shape[1]):
        out.append(at_most("teaching session", f"block {k + 1} steps", bt[:, k], BLOCK_CAP))
    return out


def bar(
    steps: dict[str, np.ndarray], refs: dict[str, np.ndarray], session: Sequence[np.ndarray]
) -> list[Line]:
    lines: list[Line] = []
    lines += good_lines("MCRDR-FULL", steps["MCRDR-FULL"], refs["MCRDR-FULL-NOPPR"])
    lines += good_lines("PI-R", steps["PI-R"], refs["PI-R-NOPPR"])
    uql = last_tenth(refs["UQL"])
    for name in BAD:
        lines.append(
            ratio_at_most(
                "bad advice shed", f"{name} last tenth / UQL's", last_tenth(steps[name]), uql, UQL_RATIO
            )
        )
    mixed = steps["MCRDR-MIXED"]
    for what, a, b in (
        ("whole run", mixed.mean(axis=1), refs["UQL"].mean(axis=1)),
        ("last tenth", last_tenth(mixed), uql),
    ):
        r, lo, hi = ratio_interval(a, b)
        lines.append(Line("mixed advice", f"MCRDR-MIXED {what} / UQL's", r, lo, hi, "(reported)", None, None))
    m, lo, hi = mean_interval(last_tenth(steps["SC-RDR"]) - last_tenth(refs["SC-UQL"]))
    lines.append(
        Line(
            "the car",
            "SC-RDR - SC-UQL last-tenth steps",
            m,
            lo,
            hi,
            ">= 0",
            m >= 0,
            lo >= 0 if m >= 0 else hi < 0,
            f"{-m:.3g} steps",
        )
    )
    if session[0].size:
        lines += session_lines(*session)
    return lines


def means_table(steps: dict[str, np.ndarray]) -> list[str]:
    """Every experiment's whole-run, first-fifth and last-tenth means, with 95% intervals."""
    rows = ["| experiment | whole run | first fifth | last tenth |", "|---|---|---|---|"]
    for name, s in steps.items():
        cells = []
        for x in (s.mean(axis=1), s[:, : max(1, s.shape[1] // 5)].mean(axis=1), last_tenth(s)):
            m, lo, hi = mean_interval(x)
            cells.append(f"{m:.0f} [{lo:.0f}, {hi:.0f}]")
        rows.append(f"| {name} | " + " | ".join(cells) + " |")
    return rows


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--retention", default=DEFAULT_RETENTION, help="comma-separated retentions to judge")
    ap.add_argument("--runs", type=int, default=60, help="paired runs per experiment (the bar: 60 or more)")
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--engine", choices=("compiled", "reference"), default="compiled")
    ap.add_argument("--no-session", action="store_true", help="skip the teaching-session line")
    args = ap.parse_args(argv)
    if args.runs < 60 or args.episodes != 100:
        print(
            f"note: {args.runs} runs x {args.episodes} episodes is not the bar (60+ x 100): design runs only"
        )
    started = time.time()
    refs = run_all(references(args.runs, args.episodes, args.seed), args.engine)
    print("## References\n")
    print("\n".join(means_table(refs)))
    none = None if args.no_session else session_steps("ppr", no_rules_kb, args.episodes)
    holds_all = True
    for retention in args.retention.split(","):
        steps = run_all(specs(retention, args.runs, args.episodes, args.seed), args.engine)
        print(f"\n## retention = {retention}\n")
        print("\n".join(means_table(steps)))
        session = (np.zeros((0, 0)), np.zeros((0, 0)))
        if none is not None:
            taught = session_steps(retention, taught_kb, args.episodes)
            session = (taught, none)
            print("\nteaching session, mean steps per 10-episode block (seeds 0-9):")
            print("  taught:   " + ", ".join(f"{v:.0f}" for v in blocks(taught).mean(axis=0)))
            print("  no rules: " + ", ".join(f"{v:.0f}" for v in blocks(none).mean(axis=0)))
        lines = bar(steps, refs, session)
        print("\n| line | measure | estimate [95% interval] | threshold | verdict |\n|---|---|---|---|---|")
        print("\n".join(line.row() for line in lines))
        failed = [line for line in lines if line.holds is False]
        holds_all &= not failed
        print(
            f"\nretention {retention}: the bar "
            + (
                "holds"
                if not failed
                else f"fails on {len(failed)} lines: " + "; ".join(line.what for line in failed)
            )
        )
    print(
        f"\n({time.time() - started:.0f} s, {args.runs} runs x {args.episodes} episodes, engine {args.engine})"
    )
    return 0 if holds_all else 1


if __name__ == "__main__":
    raise SystemExit(main())
