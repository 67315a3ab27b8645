"""``rdrkit reproduce [--quick] --out DIR``: every experiment of the paper, its tables and figures."""

from __future__ import annotations

import argparse
import sys

from rdrkit.commands.experiment import add_run_arguments, apply_overrides, run_and_report

# Named settings of the study (REPRODUCTION.md): the paper's literal environment details.
from rdrkit.experiments.sweep_config import NAMED_SETTINGS as SETTINGS

__all__ = ["add_arguments", "run"]


def _setting(text: str) -> str:
    """An argparse type: a setting (an empty one would silently mean the paper's own)."""
    if not text.strip(" ,"):
        raise argparse.ArgumentTypeError(f"give KEY=VALUE pairs or one of: {', '.join(SETTINGS)}")
    return text


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """``rdrkit reproduce``'s arguments (the same run options as ``experiment``, and ``--setting``)."""
    add_run_arguments(parser)
    parser.add_argument(
        "--setting",
        metavar="KEY=VALUE,...",
        type=_setting,
        help="run the paper's experiments in another setting of the study's axes "
        f"(ExperimentSpec fields or sweep knobs), or a named one: {', '.join(SETTINGS)}",
    )


def run(args: argparse.Namespace) -> int:
    """Run the paper's 25 experiments and PI-O-NOPPR (each once) into ``--out``.

    With ``--strict``, 1 if a claim does not hold.
    """
    from rdrkit.experiments import paper_specs

    specs = apply_overrides(paper_specs(quick=args.quick), args)
    if args.setting:
        from rdrkit.experiments import ConfigError
        from rdrkit.experiments.sweep_config import parse_setting, setting_specs

        try:
            specs = setting_specs(specs, parse_setting(SETTINGS.get(args.setting, args.setting)))
        except ConfigError as exc:
            for _, message in exc.problems:
                print(f"rdrkit: error: --setting: {message}", file=sys.stderr)
            return 2
        except ValueError as exc:
            print(f"rdrkit: error: --setting: {exc}", file=sys.stderr)
            return 2
    return run_and_report(specs, args)
