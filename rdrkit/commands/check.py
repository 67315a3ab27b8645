"""``rdrkit check FILE...``: parse and build rule files, report each error located.

Exit 0 when every file is valid, 1 when any is not, 2 when a file cannot be read. ``-``
reads standard input. The helpers here (``read_kb``, ``report_error``) are shared by the
other commands that read one rule file (fmt, show, classify).
"""

from __future__ import annotations

import argparse
import sys
from typing import TextIO

from rdrkit.errors import RdrkitError, RdrSyntaxError
from rdrkit.kb import KnowledgeBase

__all__ = [
    "HELP",
    "add_arguments",
    "run",
    "read_bytes",
    "report_read_error",
    "read_kb",
    "report_error",
    "settle",
    "use_color",
]

HELP = "parse and build .rdr files; report every error with its location"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="+", metavar="FILE", help=".rdr files (- for standard input)")
    parser.add_argument("-q", "--quiet", action="store_true", help="print nothing for valid files")
    parser.add_argument(
        "--color",
        choices=("auto", "always", "never"),
        default="auto",
        help="colour the error messages (default: when writing to a terminal)",
    )


def use_color(args: argparse.Namespace, stream: TextIO) -> bool:
    choice = getattr(args, "color", "auto")
    return choice == "always" or (choice == "auto" and stream.isatty())


def read_bytes(path: str) -> bytes:
    """The bytes of ``path``, or of standard input for ``-`` (OSError when unreadable).

    Regular files only, within the input size limit (``rdrkit.fileio.read_bytes``).
    """
    from rdrkit.fileio import read_bytes as bounded

    return bounded(path)


def report_read_error(name: str, exc: OSError) -> None:
    """``rdrkit: error: cannot read NAME: why`` (one style for every command)."""
    from rdrkit.fileio import InputRefused

    if isinstance(exc, InputRefused):
        print(f"rdrkit: error: {exc}", file=sys.stderr)
    else:
        print(f"rdrkit: error: cannot read {name}: {exc.strerror or exc}", file=sys.stderr)


def report_error(err: RdrkitError, color: bool = False) -> None:
    from rdrkit.syntax import render_syntax_error

    if isinstance(err, RdrSyntaxError):
        print(render_syntax_error(err, color=color), file=sys.stderr)
    else:
        print(str(err), file=sys.stderr)


def read_kb(path: str, color: bool = False) -> tuple[KnowledgeBase | None, int]:
    """(the knowledge base in ``path``, 0), or (None, exit code) after reporting why not."""
    from rdrkit.fileio import decode_source
    from rdrkit.syntax import parse

    name = "<stdin>" if path == "-" else path
    try:
        data = read_bytes(path)
    except OSError as exc:
        report_read_error(name, exc)
        return None, 2
    try:
        kb = parse(decode_source(data, name), name)
    except RdrkitError as err:
        report_error(err, color)
        return None, 1
    settle()
    return kb, 0


def settle() -> None:
    """Exempt what exists now from garbage collection, for the rest of this (short) process.

    A large knowledge base is a million objects with no cycles; without this, the collector
    would walk them all a few times while the command runs (a third of ``check``'s time on
    16,000 rules).
    """
    import gc

    gc.freeze()


def run(args: argparse.Namespace) -> int:
    color = use_color(args, sys.stderr)
    status = 0
    for path in args.files:
        kb, code = read_kb(path, color)
        status = max(status, code)
        if kb is not None and not args.quiet:
            rules = len(kb)
            what = f"{rules} rule{'s' if rules != 1 else ''}, depth {kb.depth()}" if rules else "no rules yet"
            print(f"{kb.source}: ok ({what})")
    return status
