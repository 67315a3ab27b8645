"""``rdrkit experiment CONFIG --out DIR``: run the experiments of one TOML config."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from rdrkit.experiments.config import MAX_EPISODES, MAX_JOBS, MAX_RUNS, MAX_SEED
from rdrkit.experiments.runner import DEFAULT_BATCH_RUNS, DEFAULT_CHUNK_RUNS

__all__ = [
    "add_arguments",
    "add_run_arguments",
    "apply_overrides",
    "report",
    "report_config_error",
    "run",
    "run_and_report",
    "size_line",
]


def _between(low: int, high: int, what: str):
    """``cli.bounded`` for a limit docs/experiments.md documents, its messages naming ``what``."""
    from rdrkit.cli import bounded

    return bounded(low, high, what, "docs/experiments.md")


_runs = _between(1, MAX_RUNS, "a run count")
_episodes = _between(1, MAX_EPISODES, "an episode count")
_jobs = _between(1, MAX_JOBS, "a number of processes")
_count = _between(1, MAX_RUNS, "a run count")  # --chunk-runs, --batch-runs: runs at most
_seed = _between(0, MAX_SEED, "a seed")


def _out_dir(text: str) -> Path:
    """An argparse type: a results directory (an empty one would silently mean ``.``)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("give a directory for the results")
    return Path(text)


def add_run_arguments(parser: argparse.ArgumentParser) -> None:
    """The options ``experiment`` and ``reproduce`` share."""
    parser.add_argument(
        "--out",
        required=True,
        metavar="DIR",
        type=_out_dir,
        help="results directory; re-running into it resumes unfinished runs",
    )
    parser.add_argument(
        "--quick",
        action="store_true",
        help="the smaller run and episode counts of each config's [quick] table",
    )
    parser.add_argument(
        "--strict",
        action="store_true",
        help="exit 1 when a claim of the paper does not hold in the results (without it: exit 0 once "
        "the results are written; the claims are results, and the last lines name those that fail)",
    )
    parser.add_argument("--runs", type=_runs, metavar="N", help="runs per experiment (overrides the config)")
    parser.add_argument(
        "--episodes", type=_episodes, metavar="N", help="episodes per run (overrides the config)"
    )
    parser.add_argument("--seed", type=_seed, metavar="N", help="base seed of every experiment")
    parser.add_argument("--jobs", type=_jobs, metavar="N", help="worker processes (default: one per core)")
    parser.add_argument(
        "--chunk-runs",
        type=_count,
        metavar="N",
        default=DEFAULT_CHUNK_RUNS,
        help=f"runs per saved chunk, the unit of resume (default {DEFAULT_CHUNK_RUNS}); "
        "results do not depend on it",
    )
    parser.add_argument(
        "--batch-runs",
        type=_count,
        metavar="N",
        default=DEFAULT_BATCH_RUNS,
        help=f"runs stepped together at most, across experiments (default {DEFAULT_BATCH_RUNS}); "
        "results do not depend on it",
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="replace different results already in DIR (matching finished runs are kept)",
    )


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """``rdrkit experiment``'s arguments."""
    parser.add_argument("config", metavar="CONFIG", type=Path, help="experiment config (.toml)")
    parser.add_argument("--only", metavar="NAMES", help="run only these experiments (comma-separated names)")
    add_run_arguments(parser)


def apply_overrides(specs: tuple[Any, ...], args: argparse.Namespace) -> tuple[Any, ...]:
    """The specs with ``--runs``, ``--episodes`` and ``--seed`` applied."""
    changes = {k: getattr(args, k) for k in ("runs", "episodes", "seed") if getattr(args, k) is not None}
    return tuple(replace(spec, **changes) for spec in specs)


def report(outcome: Any) -> None:
    """Print the claims checked, where the outputs are, then the closing lines (how many claims hold)."""
    if outcome.claims:
        print("The paper's claims in these results:")
        for claim in outcome.claims:
            print(f"  [{'x' if claim.holds else ' '}] {claim.id}: {claim.detail()}")
    figures = [p for p in outcome.outputs if p.suffix == ".png"]
    print(f"Results in {outcome.out}/:")
    for path in outcome.outputs:
        if path.suffix != ".png":
            print(f"  {path}")
    if figures:
        print(f"  {figures[0].parent}/: {', '.join(p.name for p in figures)}")
    print(
        f"Done in {outcome.seconds:.1f} s ({outcome.computed_runs} runs computed, "
        f"{outcome.reused_runs} reused)."
    )
    for line in outcome.closing:
        print(line)


def _select(specs: tuple[Any, ...], only: str | None) -> tuple[Any, ...]:
    if not only:
        return specs
    from rdrkit.errors import RdrValueError, suggestion

    known = [s.name for s in specs]
    wanted = [n.strip() for n in only.split(",") if n.strip()]
    for name in wanted:
        if name not in known:
            raise RdrValueError(
                f"--only: no experiment {name!r} in the config{suggestion(name, known, 'it has')}"
            )
    return tuple(s for s in specs if s.name in wanted)


def size_line(source: object, specs: Sequence[Any], what: str = "") -> str:
    """How big a run is, said before anything runs: ``SOURCE: [WHAT, ]N experiments, R runs, E
    episodes at most`` (an experiment's episodes, every one of its runs to its last episode)."""
    runs = sum(spec.runs for spec in specs)
    episodes = sum(spec.runs * spec.episodes for spec in specs)
    named = f"{len(specs):,} experiment{'s' if len(specs) != 1 else ''}"
    return f"{source}: {what + ', ' if what else ''}{named}, {runs:,} runs, {episodes:,} episodes at most"


def report_config_error(exc: Any) -> int:
    """Print each problem of a ``ConfigError`` as ``FILE:LINE:COL: error: ...``; the exit code, 2."""
    for location, message in exc.problems:
        print(f"{location}: error: {message}", file=sys.stderr)
    return 2


def run(args: argparse.Namespace) -> int:
    """Load the config, run its experiments into ``--out``, print where the results are."""
    from rdrkit.experiments import ConfigError, load_config

    try:
        config = load_config(args.config)
    except ConfigError as exc:
        return report_config_error(exc)
    specs = config.specs
    if args.quick:
        quick = {k: v for k, v in (("runs", config.quick.runs), ("episodes", config.quick.episodes)) if v}
        specs = tuple(replace(s, **quick) for s in specs)
    specs = apply_overrides(_select(specs, args.only), args)
    print(size_line(args.config, specs), file=sys.stderr)
    return run_and_report(specs, args)


def run_and_report(specs: tuple, args: argparse.Namespace) -> int:
    """Run ``specs`` into ``--out`` with the run options and report; 0 once the results are
    written (a claim that fails is a result, not an error), with ``--strict`` 1 if one does not hold."""
    from rdrkit.experiments import run_experiments
    from rdrkit.experiments.store import ManifestError

    try:
        outcome = run_experiments(
            specs,
            args.out,
            jobs=args.jobs,
            force=args.force,
            chunk_runs=args.chunk_runs,
            batch_runs=args.batch_runs,
        )
    except ManifestError as exc:  # FILE:LINE:COL: error: ..., as every located error
        print(exc, file=sys.stderr)
        return 2
    report(outcome)
    return 1 if args.strict and any(not c.holds for c in outcome.claims) else 0
