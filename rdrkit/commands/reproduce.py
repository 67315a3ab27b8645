"""``rdrkit reproduce [--quick] --out DIR``: every experiment of the paper, its tables and figures."""

from __future__ import annotations

import argparse
import sys

from rdrkit.commands.experiment import add_run_arguments, apply_overrides, report

__all__ = ["HELP", "add_arguments", "run"]

HELP = "run all of the paper's experiments and write its tables and figures"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """``rdrkit reproduce``'s arguments (the same run options as ``experiment``)."""
    add_run_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Run the paper's 25 experiments (each once) into ``--out``; 1 if a claim does not hold."""
    from rdrkit.experiments import paper_specs, run_experiments

    specs = apply_overrides(paper_specs(quick=args.quick), args)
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
    return 1 if any(not c.holds for c in outcome.claims) else 0
