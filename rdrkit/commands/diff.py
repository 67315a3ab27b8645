"""``rdrkit diff OLD NEW``: what changes in behaviour between two knowledge bases, not in text.

Exact over the feature space (the schema of the headers, or ``--env``): each region where the
two trees conclude differently, as a condition, with a witness case, the old and the new
conclusion and the rule lines responsible. Exit 0 when they classify every case alike, 1 when
they differ, 2 on errors. ``--git PATH OLD OHEX OMODE NEW NHEX NMODE`` is git's external diff
driver form: it prints the text diff, then the semantic one, and always exits 0 (git stops at
an external diff that fails).
"""

from __future__ import annotations

import argparse
import json
import sys

from rdrkit.cli import add_color_option
from rdrkit.commands.check import report_error, settle, use_color
from rdrkit.errors import RdrkitError
from rdrkit.kb import FeatureSpec, KnowledgeBase

__all__ = ["add_arguments", "run", "changes_json", "changes_text"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("old", metavar="OLD", help="the old .rdr file (- for standard input)")
    parser.add_argument("new", metavar="NEW", help="the new .rdr file (- for standard input)")
    parser.add_argument("rest", nargs="*", default=[], metavar="ARG", help=argparse.SUPPRESS)
    parser.add_argument(
        "--env", metavar="ID", help="reason over this environment's feature space instead of the headers'"
    )
    parser.add_argument(
        "--format", choices=("text", "json"), default="text", help="output format (default: text)"
    )
    parser.add_argument(
        "--git", action="store_true", help="act as a git external diff driver (see docs/authoring.md)"
    )
    add_color_option(parser)


def _load(path: str, label: str | None = None) -> KnowledgeBase:
    from rdrkit.authoring.inputs import read_input
    from rdrkit.fileio import decode_source
    from rdrkit.syntax import parse

    if label is None:  # a bundled knowledge base by name (mc_full), as show and test take it
        from rdrkit.commands.check import resolve_kb_name

        path = resolve_kb_name(path)
    name = label or ("<stdin>" if path == "-" else path)
    if path == "/dev/null":
        return KnowledgeBase(source=name)
    try:
        data = read_input(path)
    except OSError as exc:
        raise _Unreadable(name, exc) from None
    return parse(decode_source(data, name), name)


class _Unreadable(Exception):
    def __init__(self, name: str, exc: OSError) -> None:
        super().__init__(name)
        self.name, self.exc = name, exc

    def report(self) -> None:
        from rdrkit.commands.check import report_read_error

        report_read_error(self.name, self.exc)

    def __str__(self) -> str:
        return f"cannot read {self.name}: {self.exc.strerror or self.exc}"


def _shown(v: float | bool | str) -> str:
    """A witness value as the shortest text that reads back as it (``0.1234568``, not ``0.123457``)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return v  # a category value, by name
    text = repr(float(v))
    return text[:-2] if text.endswith(".0") else text


def changes_json(changes: list) -> dict:
    return {
        "equivalent": not changes,
        "changes": [
            {
                "region": c.region,
                "witness": {k: v if isinstance(v, (bool, str)) else float(v) for k, v in c.witness.items()},
                "old": c.old,
                "new": c.new,
                "old_line": c.old_line,
                "new_line": c.new_line,
            }
            for c in changes
        ],
    }


def changes_text(old: KnowledgeBase, new: KnowledgeBase, changes: list) -> list[str]:
    if not changes:
        return [f"{old.source} and {new.source} are equivalent: they classify every case alike"]
    n = len(changes)
    out = [f"{old.source} -> {new.source}: {n} region{'s' if n != 1 else ''} classified differently"]
    for c in changes:
        o = f"{old.source}:{c.old_line}" if c.old_line else "no rule held"
        w = f"{new.source}:{c.new_line}" if c.new_line else "no rule held"
        out.append(f"  where {c.region}")
        was = c.old + (" = no advice" if c.old == old.no_advice else "")
        now = c.new + (" = no advice" if c.new == new.no_advice else "")
        out.append(f"    old {was} ({o}), new {now} ({w})")
        out.append(f"    e.g. {', '.join(f'{k}={_shown(v)}' for k, v in c.witness.items())}")
    return out


def _git(args: argparse.Namespace) -> int:
    import difflib

    from rdrkit.authoring.schema import schema_of
    from rdrkit.authoring.semdiff import semantic_diff

    files = [args.old, args.new, *args.rest]
    if len(files) != 7:
        print(
            "rdrkit diff: error: --git takes git's 7 arguments (PATH OLD OHEX OMODE NEW NHEX NMODE), "
            f"got {len(files)}",
            file=sys.stderr,
        )
        return 2
    path, old_file, _, _, new_file, _, _ = files
    from rdrkit.authoring.inputs import read_input

    texts = []
    for f in (old_file, new_file):
        try:  # the one bounded, regular-file read (git gives temporary files and /dev/null)
            texts.append("" if f == "/dev/null" else read_input(f).decode("utf-8", errors="replace"))
        except OSError:
            texts.append("")
    a = "/dev/null" if old_file == "/dev/null" else f"a/{path}"
    b = "/dev/null" if new_file == "/dev/null" else f"b/{path}"
    sys.stdout.write(f"diff --rdrkit {a} {b}\n")
    sys.stdout.writelines(difflib.unified_diff(texts[0].splitlines(True), texts[1].splitlines(True), a, b))
    if texts[1] and not texts[1].endswith("\n"):
        sys.stdout.write("\n\\ No newline at end of file\n")
    try:
        old = _load(old_file, f"a/{path}")
        new = _load(new_file, f"b/{path}")
        changes = semantic_diff(old, new, schema_of(None, args.env).features if args.env else ())
    except (RdrkitError, _Unreadable) as err:
        from rdrkit.errors import RdrSyntaxError
        from rdrkit.syntax import render_syntax_error

        text = render_syntax_error(err) if isinstance(err, RdrSyntaxError) else str(err)
        sys.stdout.write(f"semantic diff: not computed: {text}\n")
        return 0
    except Exception as exc:  # git stops at a driver that fails: say so and exit 0 all the same
        sys.stdout.write(
            f"semantic diff: not computed: internal error of rdrkit: {type(exc).__name__}: {exc}\n"
        )
        return 0
    sys.stdout.write("semantic diff: " + "\n".join(changes_text(old, new, changes)) + "\n")
    return 0


def _same_environment(old: KnowledgeBase, new: KnowledgeBase, env: str | None) -> None:
    """Refuse a comparison over no one environment: two files for different ones, or a file not for ``--env``."""
    from rdrkit.errors import RdrValueError

    for kb in (old, new):
        if env and kb.header.env and kb.header.env != env:
            raise RdrValueError(
                f"{kb.source} is a knowledge base for {kb.header.env}, not {env}: "
                "diff compares files over one environment's cases"
            )
    if not env and old.header.env and new.header.env and old.header.env != new.header.env:
        raise RdrValueError(
            f"{old.source} is for {old.header.env} and {new.source} for {new.header.env}: "
            "diff compares two knowledge bases of one environment, whose cases they share"
        )


def run(args: argparse.Namespace) -> int:
    from rdrkit.authoring.semdiff import semantic_diff

    if args.git:
        return _git(args)
    color = use_color(args, sys.stderr)
    if args.rest:
        print(f"rdrkit diff: error: give two files, OLD and NEW (got {2 + len(args.rest)})", file=sys.stderr)
        print("hint: as a git diff driver, pass --git and git's 7 arguments", file=sys.stderr)
        return 2
    if args.old == args.new == "-":
        print("rdrkit diff: error: only one of OLD and NEW can be standard input", file=sys.stderr)
        return 2
    try:
        old = _load(args.old)
        new = _load(args.new)
        settle()
        features: tuple[FeatureSpec, ...] = ()
        if args.env:
            from rdrkit.authoring.schema import schema_of

            features = schema_of(None, args.env).features  # an unknown id first, with did-you-mean
        _same_environment(old, new, args.env)
        changes = semantic_diff(old, new, features)
    except _Unreadable as err:
        err.report()
        return 2
    except RdrkitError as err:
        report_error(err, color)
        return 2
    if args.format == "json":
        print(json.dumps(changes_json(changes), indent=2))
    else:
        print("\n".join(changes_text(old, new, changes)))
    return 1 if changes else 0
