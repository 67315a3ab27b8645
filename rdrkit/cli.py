"""The ``rdrkit`` command line: a thin dispatcher over one module per command.

Each command lives in ``rdrkit/commands/<name>.py`` and provides ``add_arguments(parser)``
and ``run(args) -> int``; its one-line summary is ``SUMMARIES[name]`` here (the one source, so
that ``rdrkit --help`` imports no command module). Command modules are imported only when
their command runs, so ``rdrkit check`` and ``rdrkit lint`` never pay for numpy, gymnasium
or textual. ``rdrkit help [COMMAND]`` is ``--help``; a misspelt command gets did-you-mean,
and a bad option shows the usage of the command it was given to.

Exit codes: 0 success, 1 the command's negative answer (invalid file, findings), 2 usage or
I/O error. Errors read ``rdrkit: error: ...`` (or ``FILE:LINE:COL: error: ...``). No input
ever produces a Python traceback; an internal error says so in one line.
"""

from __future__ import annotations

import argparse
import importlib
import math
import os
import sys
from collections.abc import Callable
from typing import NoReturn

__all__ = [
    "main",
    "parse",
    "COMMANDS",
    "SUMMARIES",
    "version",
    "count",
    "bounded",
    "rate",
    "add_color_option",
]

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
    "test": "test",
    "diff": "diff",
    "fit": "fit",
    "correct": "correct",
    "schema": "schema",
    "lsp": "lsp",
    "sweep": "sweep",
}

# The one-line summary of each command (``rdrkit --help``, ``rdrkit COMMAND --help``).
SUMMARIES: dict[str, str] = {
    "check": "parse and build .rdr files; report every error with its location",
    "fmt": "rewrite .rdr files in the canonical layout (--check, --diff, - for stdin)",
    "show": "print a knowledge base as a readable tree",
    "classify": "classify one case and show the trace through the tree",
    "lint": "find mistakes in rule bases (unreachable rules, unknown features, ...)",
    "validate": "lint against an environment's live feature space, with a coverage report",
    "rule": "print the documentation of a lint rule",
    "teach": "open the interactive teaching session (Textual TUI)",
    "experiment": "run the experiments of a TOML config and write their tables and figures",
    "reproduce": "run all of the paper's experiments and write its tables and figures",
    "test": "run a knowledge base's cornerstones and case files as tests",
    "diff": "show where two knowledge bases classify differently, with a witness case each",
    "fit": "build or extend a knowledge base from labelled cases, the RDR way",
    "correct": "correct one case's conclusions in a @kind multiple knowledge base, with cornerstone review",
    "schema": "print a knowledge-base header (features, conclusions, bins) for a gymnasium environment",
    "lsp": "run the language server for .rdr files (stdio; needs the extra rdrkit[lsp])",
    "sweep": "run the paper's experiments in every setting of a sweep config and check its claims",
}


def count(text: str) -> int:
    """An argparse type: a whole number, 0 or more (seeds, sample sizes)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be 0 or more, got {value}")
    return value


def add_color_option(
    parser: argparse.ArgumentParser,
    help: str = "colour the error messages (default: when writing to a terminal)",
) -> None:
    """``--color {auto,always,never}``, the same in every command that colours its messages."""
    parser.add_argument("--color", choices=("auto", "always", "never"), default="auto", help=help)


def bounded(low: int, high: int, what: str | None = None, where: str = "") -> Callable[[str], int]:
    """An argparse type: a whole number from ``low`` to ``high`` (ports, sample sizes, passes).

    With ``what`` (``"a run count"``) the messages name it, and ``where`` (a doc) follows the
    upper bound: ``a run count is at most 99999 (docs/experiments.md), not 100000``.
    """
    subject, found = (f"{what} is", "not") if what else ("must be", "got")
    note = f" ({where})" if where else ""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, {found} {text!r}") from None
        if value < low:
            raise argparse.ArgumentTypeError(f"{subject} at least {low}, {found} {value}")
        if value > high:
            raise argparse.ArgumentTypeError(f"{subject} at most {high}{note}, {found} {value}")
        return value

    return parse


def rate(zero_ok: bool) -> Callable[[str], float]:
    """An argparse type: a finite number above 0 (or 0 or more when ``zero_ok``): speeds."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not math.isfinite(value) or value < 0 or (value == 0 and not zero_ok):
            raise argparse.ArgumentTypeError(
                f"must be a number {'0 or more' if zero_ok else 'above 0'}, got {text}"
            )
        return value

    return parse


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # exit 2 with a one-line message and usage
        self.print_usage(sys.stderr)
        self.exit(2, f"rdrkit: error: {message}\n")

    def check_options(self, words: list[str]) -> None:
        """Refuse a long option this command does not have, with did-you-mean, before anything else.

        argparse would first complain of a missing FILE (``rdrkit check --quite``) or list the
        word among "unrecognized arguments" without a guess.
        """
        from rdrkit.errors import did_you_mean

        known = [s for action in self._actions for s in action.option_strings if s.startswith("--")]
        for word in words:
            if word == "--":
                return
            name = word.split("=", 1)[0]
            if not name.startswith("--") or any(k.startswith(name) for k in known):  # argparse takes prefixes
                continue
            guess = did_you_mean(name, known)
            self.error(f"unrecognized option {name}" + (f"; did you mean {guess}?" if guess else ""))

    def parse_intermixed_with_dashes(self, words: list[str]) -> tuple[argparse.Namespace, list[str]]:
        """Intermixed parsing, where a word after ``--`` is a positional even if it starts with ``-``.

        argparse's intermixed parsing (Python 3.11, 3.12) drops the ``--`` between its two
        passes, so ``rdrkit check -- -odd.rdr`` said "the following arguments are required:
        FILE". Each such word stands in as a placeholder without a dash through both passes.
        """
        if "--" not in words:
            return self.parse_known_intermixed_args(words)
        at = words.index("--")
        stand_ins = {f"\0{n}": word for n, word in enumerate(words[at + 1 :]) if word.startswith("-")}
        back = {word: held for held, word in stand_ins.items()}
        args, extra = self.parse_known_intermixed_args(words[:at] + [back.get(w, w) for w in words[at + 1 :]])

        def restore(value: object, convert: Callable[[str], object] | None) -> object:
            if isinstance(value, list):
                return [restore(v, convert) for v in value]
            word = stand_ins.get(str(value))  # a stand-in went through the action's type
            return value if word is None else word if convert is None else convert(word)

        for action in self._get_positional_actions():
            if hasattr(args, action.dest):
                convert = action.type if callable(action.type) else None
                setattr(args, action.dest, restore(getattr(args, action.dest), convert))
        return args, [stand_ins.get(w, w) for w in extra]


def _build_parser(command: str | None) -> tuple[argparse.ArgumentParser, argparse.ArgumentParser | None]:
    parser = _Parser(
        prog="rdrkit",
        description="Ripple-down rules for interactive reinforcement learning.",
        epilog="rdrkit help COMMAND (or rdrkit COMMAND --help) shows a command's options.",
    )
    parser.add_argument("--version", action=_VersionAction, nargs=0, help="show rdrkit's version and exit")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    chosen = None
    for name, summary in SUMMARIES.items():
        p = sub.add_parser(name, help=summary, description=summary)
        if name == command:
            _module(name).add_arguments(p)
            chosen = p
    sub.add_parser("help", help="show the help of rdrkit or of one command")
    return parser, chosen


class _VersionAction(argparse.Action):
    """``--version``, looked up only when asked for (importlib.metadata costs ~10 ms a start)."""

    def __call__(self, parser, namespace, values, option_string=None):
        print(f"rdrkit {version()}")
        parser.exit(0)


def _module(name: str):
    return importlib.import_module(f"rdrkit.commands.{COMMANDS[name]}")


def version() -> str:
    """rdrkit's installed version (``0+unknown`` when run from a tree that is not installed)."""
    try:
        from importlib.metadata import version as installed

        return installed("rdrkit")
    except Exception:
        return "0+unknown"


def _unknown_command(word: str) -> int:
    from rdrkit.errors import suggestion

    print(
        f"rdrkit: error: unknown command {word!r}{suggestion(word, [*COMMANDS, 'help'], 'commands')}",
        file=sys.stderr,
    )
    return 2


def _help(argv: list[str]) -> int:
    rest = [a for a in argv[argv.index("help") + 1 :] if not a.startswith("-")]
    if not rest:
        _build_parser(None)[0].print_help()
        return 0
    if rest[0] not in COMMANDS:
        return _unknown_command(rest[0])
    chosen = _build_parser(rest[0])[1]
    assert chosen is not None  # a known command's parser is always built
    chosen.print_help()
    return 0


def parse(argv: list[str], command: str | None) -> argparse.Namespace:
    """The arguments of ``rdrkit [COMMAND] ...``; usage errors exit 2 with the command's usage.

    Every command takes its options anywhere among its positionals (``rdrkit test KB --output
    F CASES``, ``rdrkit check a.rdr --quiet b.rdr``): argparse's intermixed parsing, which
    refuses a parser with ``nargs=REMAINDER`` or subcommands, so no command may use them
    (tests/test_cli_intermixed.py holds every command to it).
    """
    parser, chosen = _build_parser(command)
    if chosen is None:  # no command: rdrkit, rdrkit --version, rdrkit -h
        args, extra = parser.parse_known_args(argv)
    else:
        at = argv.index(str(command))
        parser.parse_args(argv[:at])  # the options before the command: --version, -h
        assert isinstance(chosen, _Parser)
        chosen.check_options(argv[at + 1 :])
        args, extra = chosen.parse_intermixed_with_dashes(argv[at + 1 :])
        args.command = command
    if extra:
        (chosen or parser).error(f"unrecognized arguments: {' '.join(extra)}")
    return args


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit code (the console script exits with it)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    command = next((a for a in argv if not a.startswith("-")), None)
    if command == "help":
        return _help(argv)
    if command is not None and command not in COMMANDS:
        return _unknown_command(command)
    try:
        args = parse(argv, command)
    except SystemExit as exc:
        return int(exc.code or 0)
    if args.command is None:
        _build_parser(None)[0].print_help()
        return 2
    from rdrkit.envs.modules import name_on_command_line
    from rdrkit.errors import RdrkitError

    # The one way a module gets imported for an env: the user names it here (--env module:Id).
    name_on_command_line(getattr(args, "env", None))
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
        print(f"rdrkit: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        where = f" {exc.filename}" if exc.filename else ""
        print(f"rdrkit: error: cannot use{where}: {exc.strerror or exc}", file=sys.stderr)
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
