"""The ``rdrkit`` command line: a thin dispatcher over one module per command.

Each command lives in ``rdrkit/commands/<name>.py`` and provides ``HELP`` (one line),
``add_arguments(parser)`` and ``run(args) -> int``. Command modules are imported only when
their command runs, so ``rdrkit check`` and ``rdrkit lint`` never pay for numpy, gymnasium
or textual.

Exit codes: 0 success, 1 the command's negative answer (invalid file, findings), 2 usage or
I/O error. No input ever produces a Python traceback; an internal error says so in one line.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

__all__ = ["main", "COMMANDS"]

# command name -> module under rdrkit.commands (module names avoid Python keywords).
COMMANDS: dict[str, str] = {
    "check": "check",
    "fmt": "fmt",
    "show": "show",
    "classify": "classify",
    "lint": "lint",
    "validate": "validate",
    "rule": "rule",
    "teach": "teach",
    "experiment": "experiment",
    "reproduce": "reproduce",
    "sweep": "sweep",
}

# One-line help per command, kept here so that ``rdrkit --help`` imports no command module.
SUMMARIES: dict[str, str] = {
    "check": "parse and build .rdr files; report every error with its location",
    "fmt": "rewrite .rdr files in the canonical layout (--check, --diff, - for stdin)",
    "show": "print a knowledge base as a readable tree",
    "classify": "classify one case and show the trace through the tree",
    "lint": "find mistakes in rule bases (unreachable rules, unknown features, ...)",
    "validate": "lint against an environment's live feature space, with a coverage report",
    "rule": "print the documentation of a lint rule",
    "teach": "open the interactive teaching session (Textual TUI)",
    "experiment": "run one experiment from a TOML config",
    "reproduce": "run all of the paper's experiments and write its tables and figures",
    "sweep": "run the paper's experiments in every setting of a sweep config and check its claims",
}


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # exit 2 with a one-line message and usage
        self.print_usage(sys.stderr)
        self.exit(2, f"{self.prog}: error: {message}\n")


def _build_parser(command: str | None) -> argparse.ArgumentParser:
    parser = _Parser(
        prog="rdrkit",
        description="Ripple-down rules for interactive reinforcement learning.",
    )
    parser.add_argument("--version", action=_VersionAction, nargs=0, help="show rdrkit's version and exit")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, summary in SUMMARIES.items():
        p = sub.add_parser(name, help=summary, description=summary)
        if name == command:
            _module(name).add_arguments(p)
    return parser


class _VersionAction(argparse.Action):
    """``--version``, looked up only when asked for (importlib.metadata costs ~10 ms a start)."""

    def __call__(self, parser, namespace, values, option_string=None):
        print(f"rdrkit {_version()}")
        parser.exit(0)


def _module(name: str):
    return importlib.import_module(f"rdrkit.commands.{COMMANDS[name]}")


def _version() -> str:
    try:
        from importlib.metadata import version

        return version("rdrkit")
    except Exception:
        return "0+unknown"


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit code (the console script exits with it)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    command = next((a for a in argv if not a.startswith("-")), None)
    if command not in COMMANDS:
        command = None
    parser = _build_parser(command)
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    if args.command is None:
        parser.print_help()
        return 2
    from rdrkit.errors import RdrkitError

    try:
        return int(_module(args.command).run(args) or 0)
    except KeyboardInterrupt:
        print("rdrkit: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader went away (``rdrkit show big.rdr | head``): not an error of ours.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except RdrkitError as exc:
        print(f"rdrkit {args.command}: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(
            f"rdrkit {args.command}: {exc.strerror or exc}: {exc.filename or ''}".rstrip(": "),
            file=sys.stderr,
        )
        return 2
    except Exception as exc:
        if os.environ.get("RDRKIT_DEBUG"):
            raise
        print(
            f"rdrkit {args.command}: internal error: {type(exc).__name__}: {exc}\n"
            "  (this is a bug in rdrkit; run with RDRKIT_DEBUG=1 for the traceback)",
            file=sys.stderr,
        )
        return 2


if __name__ == "__main__":
    sys.exit(main())
