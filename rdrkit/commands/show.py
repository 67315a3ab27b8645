"""``rdrkit show FILE``: a knowledge base as a readable tree (one rule a line, with its line).

``--format dot`` writes Graphviz (TRUE/FALSE edges labelled; ``--case k=v,...`` colours the
path that case takes); ``--format json`` the tree as nested data.

Each rule shows which slot of its parent it fills (TRUE: the exception, tried when the parent
held; FALSE: the alternative), its condition, its conclusion, and its cornerstone case when
it has one. Under ``@kind multiple`` a rule's children are all its exceptions, drawn under it
without a slot. Drawn with box characters, or ASCII where the terminal cannot show them. On a
terminal the conditions and cases are highlighted as ``.rdr`` (``NO_COLOR`` or ``--color
never`` turns it off; piped output is plain).
"""

from __future__ import annotations

import argparse
import os
import sys

from rdrkit.cli import add_color_option
from rdrkit.commands.check import read_kb, use_color
from rdrkit.kb import KnowledgeBase

__all__ = ["add_arguments", "run", "render_tree", "tree_pieces"]

_BOX = ("├─ ", "└─ ", "│  ", "   ", "→")
_ASCII = ("|- ", "`- ", "|  ", "   ", "->")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", metavar="FILE", help=".rdr file (- for standard input)")
    parser.add_argument("--ascii", action="store_true", help="draw with ASCII characters only")
    parser.add_argument(
        "--format", choices=("text", "dot", "json"), default="text", help="output format (default: text)"
    )
    parser.add_argument(
        "--case", metavar="K=V,...", help="with --format dot: colour the path this case takes"
    )
    add_color_option(
        parser, "colour the tree and the error messages (default: on a terminal, unless NO_COLOR is set)"
    )


# A line of the tree as pieces: (text, how to colour it). "rdr" and "case" are read by the
# highlighting lexer (a condition, a cornerstone case); the others are plain styles.
Piece = tuple[str, str]
_STYLE = {"art": "dim", "slot": "bold", "line": "dim", "title": "bold", "conclusion": "bold blue"}


def render_tree(kb: KnowledgeBase, ascii_only: bool = False) -> list[str]:
    """The lines ``rdrkit show`` prints for ``kb`` (iterative: any depth)."""
    return ["".join(text for text, _ in line) for line in tree_pieces(kb, ascii_only)]


def tree_pieces(kb: KnowledgeBase, ascii_only: bool = False) -> list[list[Piece]]:
    """``render_tree``'s lines, each cut into pieces that say how to colour them."""
    from rdrkit.syntax import format_case, format_condition

    tee, elbow, pipe, space, arrow = _ASCII if ascii_only else _BOX
    h = kb.header
    kind = "multiple classification" if h.multiple else None
    about = [x for x in (h.env, kind, f"{len(kb)} rules", f"depth {kb.depth()}") if x]
    out: list[list[Piece]] = [[(h.title or kb.source, "title"), (f"  ({', '.join(about)})", "line")]]
    if kb.root is None:
        out.append([("(no rules)", "line")])
        return out
    # (node, prefix for its own line, prefix for its children, slot label)
    stack = [(kb.root, "", "", "")]
    while stack:
        node, lead, rest, label = stack.pop()
        where = f"  [line {node.line}]" if node.line else ""
        out.append(
            [
                (lead, "art"),
                (label, "slot"),
                (f"IF {format_condition(node.condition)}", "rdr"),
                (f" {arrow} ", "art"),
                (node.conclusion, "conclusion"),
                (where, "line"),
            ]
        )
        if h.multiple:
            from rdrkit.multiple import children as exceptions

            children = [("", c) for c in exceptions(node)]
        else:
            children = [(s, c) for s, c in (("TRUE  ", node.true), ("FALSE ", node.false)) if c is not None]
        if node.cornerstone is not None:
            bar = pipe if children else space
            out.append(
                [
                    (f"{rest}{bar}  ", "art"),
                    ("cornerstone: ", "line"),
                    (format_case(node.cornerstone), "case"),
                ]
            )
        for i in reversed(range(len(children))):
            slot, child = children[i]
            last = i == len(children) - 1
            stack.append((child, rest + (elbow if last else tee), rest + (space if last else pipe), slot))
    return out


def _write_coloured(lines: list[list[Piece]]) -> None:
    """The tree with its conditions and cases highlighted as ``.rdr`` (on a terminal)."""
    from rdrkit.highlight.terminal import ansi, ansi_styled

    for line in lines:
        out = []
        for piece, how in line:
            if how in ("rdr", "case"):
                out.append(ansi(piece, "case" if how == "case" else "root"))
            else:
                out.append(ansi_styled(piece, _STYLE.get(how, "")))
        sys.stdout.write("".join(out) + "\n")


def _colour_stdout(args: argparse.Namespace) -> bool:
    """Colour on a terminal unless ``NO_COLOR`` is set, or as ``--color`` says."""
    choice = getattr(args, "color", "auto")
    return choice == "always" or (choice == "auto" and sys.stdout.isatty() and not os.environ.get("NO_COLOR"))


def run(args: argparse.Namespace) -> int:
    kb, code = read_kb(args.file, use_color(args, sys.stderr))
    if kb is None:
        return code
    fmt = getattr(args, "format", "text")
    if fmt != "text" or getattr(args, "case", None):
        return _picture(kb, fmt, getattr(args, "case", None), use_color(args, sys.stderr))
    ascii_only = args.ascii
    if not ascii_only:
        try:
            "".join(_BOX).encode(sys.stdout.encoding or "ascii")
        except (UnicodeEncodeError, LookupError):
            ascii_only = True
    lines = tree_pieces(kb, ascii_only)
    if _colour_stdout(args):
        _write_coloured(lines)
    else:
        sys.stdout.write("\n".join("".join(text for text, _ in line) for line in lines) + "\n")
    return 0


def _picture(kb: KnowledgeBase, fmt: str, case_text: str | None, color: bool) -> int:
    from rdrkit.authoring.picture import to_dot, to_json

    if case_text and fmt != "dot":
        print("rdrkit: error: --case colours the path in --format dot only", file=sys.stderr)
        return 2
    if fmt == "json":
        sys.stdout.write(to_json(kb))
        return 0
    result = case = None
    if case_text:
        from rdrkit.commands.check import report_error
        from rdrkit.commands.classify import case_for
        from rdrkit.engine import classify
        from rdrkit.errors import RdrkitError
        from rdrkit.multiple import classify_all

        try:
            case = case_for(kb, case_text)
            result = classify_all(kb, case) if kb.header.multiple else classify(kb, case)
        except RdrkitError as err:
            report_error(err, color)
            return 2
    sys.stdout.write(to_dot(kb, result, case))
    return 0
