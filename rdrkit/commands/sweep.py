"""``rdrkit sweep CONFIG --out DIR [--jobs N] [--scheduler ADDRESS]``: the paper in many settings."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from rdrkit.commands.experiment import _count, _jobs, _out_dir, report_config_error, size_line
from rdrkit.experiments.runner import DEFAULT_BATCH_RUNS, DEFAULT_CHUNK_RUNS

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """``rdrkit sweep``'s arguments."""
    parser.add_argument("config", metavar="CONFIG", type=Path, help="sweep config (.toml)")
    parser.add_argument(
        "--out", required=True, metavar="DIR", type=_out_dir, help="results directory; re-running resumes"
    )
    parser.add_argument(
        "--jobs", type=_jobs, metavar="N", help="local worker processes (default: one per core)"
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="a running Dask scheduler (tcp://HOST:PORT) to run the tasks on instead (needs rdrkit[dask])",
    )
    parser.add_argument(
        "--chunk-runs", type=_count, metavar="N", default=DEFAULT_CHUNK_RUNS, help=argparse.SUPPRESS
    )
    parser.add_argument(
        "--batch-runs", type=_count, metavar="N", default=DEFAULT_BATCH_RUNS, help=argparse.SUPPRESS
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="replace settings of another config in DIR (matching runs are kept)",
    )
    parser.add_argument(
        "--large",
        action="store_true",
        help="build a sweep of more than 10,000 settings (refused otherwise: docs/experiments.md)",
    )


def _estimate(config) -> None:
    """Say how big the sweep is before anything runs: settings, experiments, runs and episodes."""
    specs = [spec for setting in config.settings for spec in setting.specs]
    settings = f"{len(config.settings):,} setting{'s' if len(config.settings) != 1 else ''} ({config.design})"
    print(
        size_line(config.source, specs, settings) + " (settings that share an experiment share its runs)",
        file=sys.stderr,
    )


def run(args: argparse.Namespace) -> int:
    """Load the sweep, compute it into ``--out``, print how many claims hold in each setting."""
    from rdrkit.experiments import ConfigError
    from rdrkit.experiments.pipeline import default_jobs
    from rdrkit.experiments.store import ManifestError
    from rdrkit.experiments.sweep import run_sweep
    from rdrkit.experiments.sweep_config import MAX_SETTINGS, load_sweep

    if args.scheduler is not None and not args.scheduler.startswith(
        ("tcp://", "tls://", "inproc://", "ws://")
    ):
        print(
            f"rdrkit sweep: error: --scheduler expects tcp://HOST:PORT, not {args.scheduler!r}",
            file=sys.stderr,
        )
        return 2
    try:
        config = load_sweep(args.config, max_settings=None if args.large else MAX_SETTINGS)
    except ConfigError as exc:
        return report_config_error(exc)
    _estimate(config)
    try:
        outcome = run_sweep(
            config,
            args.out,
            jobs=args.jobs or default_jobs(),
            scheduler=args.scheduler,
            force=args.force,
            chunk_runs=args.chunk_runs,
            batch_runs=args.batch_runs,
        )
    except ManifestError as exc:
        print(exc, file=sys.stderr)
        return 2
    print(f"{len(config.settings)} settings; claims that hold in each:")
    for setting in outcome.document["settings"]:
        failing = [c["id"] for c in setting["claims"] if not c["holds"]]
        tail = f" (not: {', '.join(failing)})" if failing else ""
        print(f"  {setting['name']}: {setting['claims_hold']}{tail}")
    print(f"Results in {outcome.out}/: sweep.json, timings.json, figures/claims.png and curves-*.png")
    print(
        f"Done in {outcome.seconds:.1f} s ({outcome.computed_runs} runs computed, {outcome.reused_runs} reused). "
        "REPRODUCTION.md discusses where each claim holds."
    )
    return 0
