"""``rdrkit fmt [--check|--diff] FILE...``: rewrite rule files in the canonical layout.

A file is rewritten (atomically, by ``rdrkit.rewrite.write_verified``) only when its bytes
change, and only after the formatted text has been parsed back and found to be the same tree
with every comment (``format_checked``). Line ends (CRLF stays CRLF) and a byte-order mark
are kept. ``-`` reads standard input and writes standard output.
Exit 0 when done (or, with --check/--diff, nothing would change), 1 when a file is invalid
or would change, 2 when a file cannot be read or written, or the rewrite is refused.
"""

from __future__ import annotations

import argparse
import difflib
import sys

from rdrkit.cli import add_color_option
from rdrkit.commands.check import read_bytes, report_error, report_read_error, settle, use_color
from rdrkit.errors import RdrkitError

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="+", metavar="FILE", help=".rdr files (- for standard input)")
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="write nothing; exit 1 if a file would change")
    mode.add_argument("--diff", action="store_true", help="write nothing; print the changes as a diff")
    add_color_option(parser)


def _format(path: str, args: argparse.Namespace, color: bool) -> int:
    from rdrkit.fileio import decode_source
    from rdrkit.rewrite import RewriteRefused, encode_like, write_verified
    from rdrkit.syntax import format_checked, parse_counting_comments

    name = "<stdin>" if path == "-" else path
    try:
        data = read_bytes(path)
    except OSError as exc:
        report_read_error(name, exc)
        return 2
    try:
        original = decode_source(data, name)
        kb, comments = parse_counting_comments(original, name)
        settle()
        text = format_checked(kb, comments)
    except RdrkitError as err:
        report_error(err, color)
        return 1
    changed = encode_like(text, data) != data
    if args.diff:
        if changed:
            sys.stdout.writelines(
                difflib.unified_diff(
                    original.splitlines(keepends=True),
                    text.splitlines(keepends=True),
                    fromfile=f"{name} (original)",
                    tofile=f"{name} (formatted)",
                )
            )
        return 1 if changed else 0
    if args.check:
        if changed:
            print(f"would reformat {name}", file=sys.stderr)
        return 1 if changed else 0
    if path == "-":
        sys.stdout.buffer.write(encode_like(text, data))
        sys.stdout.flush()
        return 0
    if changed:
        try:
            write_verified(path, text, original=data, expect=kb)
        except RewriteRefused as err:
            print(f"rdrkit: error: {err}", file=sys.stderr)
            return 2
        except OSError as exc:
            print(f"rdrkit: error: cannot write {name}: {exc.strerror or exc}", file=sys.stderr)
            return 2
        print(f"reformatted {name}", file=sys.stderr)
    return 0


def run(args: argparse.Namespace) -> int:
    color = use_color(args, sys.stderr)
    return max(_format(path, args, color) for path in args.files)
