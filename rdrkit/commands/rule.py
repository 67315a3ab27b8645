"""``rdrkit rule NAME``: print a lint rule's documentation; ``rdrkit rule --list``: all rules."""

from __future__ import annotations

import argparse
import sys

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "name", nargs="?", metavar="NAME", help="a rule code (RDR104) or name (redundant-exception)"
    )
    parser.add_argument("--list", action="store_true", help="list every rule: code, name, severity, summary")


def run(args: argparse.Namespace) -> int:
    from rdrkit.errors import did_you_mean
    from rdrkit.lint.docs import rule_markdown
    from rdrkit.lint.rules import RULES, rule_by

    if args.list or not args.name:
        if not args.list:
            print("rdrkit: error: give a rule code or name, or --list", file=sys.stderr)
            return 2
        width = max(len(r.name) for r in RULES)
        for r in RULES:
            flag = "" if r.default else "  (off by default)"
            print(f"{r.code}  {r.name:<{width}}  {r.severity:<7}  {r.summary}{flag}")
        return 0
    rule = rule_by(args.name)
    if rule is None:
        hint = did_you_mean(args.name, [r.name for r in RULES] + [r.code for r in RULES])
        msg = f"rdrkit: error: no rule {args.name!r}"
        msg += f"; did you mean {hint!r}?" if hint else " (rdrkit rule --list shows them all)"
        print(msg, file=sys.stderr)
        return 2
    sys.stdout.write(rule_markdown(rule))
    return 0
