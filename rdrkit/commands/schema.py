"""``rdrkit schema --env ID [--names FILE]``: print the header of a knowledge base for an environment.

One ``@feature`` per observation component (type and range from the space), one
``@conclusion`` per action, the no-advice conclusion and the tabular bins: paste it at the
top of a new ``.rdr`` file, or redirect it into one (``rdrkit schema --env CartPole-v1 >
cartpole.rdr``), and ``rdrkit teach`` takes it from there.
"""

from __future__ import annotations

import argparse
import sys

__all__ = ["add_arguments", "run"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--env", required=True, metavar="ID", help="a gymnasium id, e.g. CartPole-v1")
    p.add_argument(
        "--names",
        metavar="FILE",
        help="a TOML file naming the features and actions, with working ranges and bins (docs/environments.md)",
    )


def run(args: argparse.Namespace) -> int:
    from rdrkit.envs.schemas import PAPER_ENV_IDS, schema_for
    from rdrkit.kb import KnowledgeBase
    from rdrkit.syntax import format_kb

    if args.names and args.env in PAPER_ENV_IDS:
        print(f"rdrkit: error: {args.env} has a built-in schema; --names does not apply", file=sys.stderr)
        return 2
    if args.names:
        from rdrkit.envs.spaces import load_names, schema_from_env

        schema = schema_from_env(args.env, load_names(args.names))
    else:
        schema = schema_for(args.env)
    sys.stdout.write(format_kb(KnowledgeBase(header=schema.header())))
    return 0
