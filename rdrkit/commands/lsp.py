"""``rdrkit lsp``: run the language server for ``.rdr`` files over standard input and output.

Editors start it and talk the Language Server Protocol to it (docs/lsp.md). It needs the
optional extra ``rdrkit[lsp]`` (pygls); without it, the command says what to install and
exits 2. Nothing but protocol messages is written to standard output.
"""

from __future__ import annotations

import argparse
import sys

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--stdio",
        action="store_true",
        help="talk over standard input and output (the default and only transport; editors often pass it)",
    )


def run(args: argparse.Namespace) -> int:
    try:
        import lsprotocol  # noqa: F401
        import pygls  # noqa: F401
    except ImportError as exc:
        print(
            f"rdrkit lsp: error: the language server needs the extra rdrkit[lsp] ({exc.name} is not installed)\n"
            "  hint: pip install 'rdrkit[lsp]'",
            file=sys.stderr,
        )
        return 2
    from rdrkit.lsp.server import make_server

    make_server().start_io()
    return 0
