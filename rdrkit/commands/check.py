"""``rdrkit check FILE...``: parse and build rule files, report each error located.

A file is valid when it parses and uses only the features, conclusions and types its schema
(the header, or the environment ``@env`` names) declares, with cornerstones that fit it
(``SCHEMA_RULES``): the file ``check`` accepts is one every command accepts.

Exit 0 when every file is valid, 1 when any is not, 2 when a file cannot be read. ``-``
reads standard input. The helpers here (``read_kb``, ``report_error``) are shared by the
other commands that read one rule file (fmt, show, classify).
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import TextIO

from rdrkit.errors import RdrkitError, RdrSyntaxError
from rdrkit.kb import KnowledgeBase

__all__ = [
    "add_arguments",
    "run",
    "read_bytes",
    "report_read_error",
    "read_kb",
    "report_error",
    "settle",
    "use_color",
]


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


def resolve_kb_name(path: str) -> str:
    """``path``, or the bundled file it names when no such file exists (``mc_full``, ``rules:mc_full``).

    So the README's commands work after ``pip install`` too, outside a checkout.
    """
    if path == "-" or os.path.exists(path):
        return path
    from rdrkit.errors import RdrValueError
    from rdrkit.syntax.bundled import bundled_path

    name = path.removeprefix("rules:").removeprefix("knowledge_bases/")
    if os.sep in name or "/" in name:
        return path
    try:
        return str(bundled_path(name))
    except RdrValueError:
        return path


def report_read_error(name: str, exc: OSError) -> None:
    """``rdrkit: error: cannot read NAME: why`` (one style for every command)."""
    from rdrkit.fileio import InputRefused

    if isinstance(exc, InputRefused):
        print(f"rdrkit: error: {exc}", file=sys.stderr)
    else:
        hint = ""
        if isinstance(exc, FileNotFoundError) and "/" not in name:
            from rdrkit.errors import did_you_mean
            from rdrkit.syntax.bundled import BUNDLED

            guess = did_you_mean(name.removeprefix("rules:").removesuffix(".rdr"), BUNDLED)
            hint = f"\nhint: did you mean the bundled knowledge base {guess!r}?" if guess else ""
        print(f"rdrkit: error: cannot read {name}: {exc.strerror or exc}{hint}", file=sys.stderr)


def report_error(err: RdrkitError, color: bool = False) -> None:
    """``FILE:LINE:COL: error: ...`` with the line and a caret, or ``rdrkit: error: ...``."""
    from rdrkit.syntax import render_syntax_error

    if isinstance(err, RdrSyntaxError):
        text = render_syntax_error(err, color=color)
        prefix = f"{err.location}: "
        if text.startswith(prefix) and not text.startswith(prefix + "error:"):
            text = prefix + "error: " + text[len(prefix) :]
        print(text, file=sys.stderr)
    else:
        print(f"rdrkit: error: {err}", file=sys.stderr)


#: The lint rules whose findings are errors of the file itself, not of style: a file with one
#: of them is rejected by ``check`` and by every command that reads a knowledge base, so that
#: a file ``check`` accepts is one that ``classify``, ``teach`` and the rest can use.
SCHEMA_RULES = ("RDR201", "RDR202", "RDR203", "RDR304")


def schema_errors(kb: KnowledgeBase, text: str) -> list:
    """The schema findings (``SCHEMA_RULES``) of a parsed file, suppressions applied."""
    from rdrkit.lint.config import LintConfig
    from rdrkit.lint.context import LintContext, schema_of
    from rdrkit.lint.rules import RULES
    from rdrkit.lint.suppress import suppressions_of

    ctx = LintContext(file=kb.source, text=text, kb=kb, schema=schema_of(kb))
    config = LintConfig(select=SCHEMA_RULES)
    quiet = suppressions_of(ctx.lines)
    found = [f for r in RULES if config.enabled(r) for f in r.check(ctx) if f.severity == "error"]
    # RDR205: a header that contradicts its @env (one verdict with lint); its "unknown
    # environment" is decided by unopenable_env, which resolves the id as teach would.
    found += [f for f in _env_rule().check(ctx) if not f.message.startswith("unknown environment")]
    found += unopenable_env(ctx)
    return sorted((f for f in found if not quiet.silences(f)), key=lambda f: f.sort_key)


def _env_rule():
    from rdrkit.lint.rules.schema_mismatch import RULE

    return RULE


def unopenable_env(ctx) -> list:
    """RDR205's "unknown environment", when no command could open the ``@env`` either.

    Lint knows only the bundled and catalogued ids by heart, so for another id it cannot tell
    a typo from a gymnasium id (or a ``module:Id`` env of one's own); ``teach`` and
    ``validate`` resolve it. ``check`` resolves it the same way (importing gymnasium only
    for such a header), so that a file it accepts is one they open.
    """
    from dataclasses import replace

    from rdrkit.envs.schemas import schema_for
    from rdrkit.lint.context import runs_code
    from rdrkit.lint.rules.schema_mismatch import RULE as ENV_RULE

    header = ctx.kb.header
    if not header.env or header.features or runs_code(header.env):
        return []  # (a module named in the file is not imported: that would run its code)
    unknown = [f for f in ENV_RULE.check(ctx) if f.message.startswith("unknown environment")]
    if not unknown:
        return []
    try:
        schema_for(header.env)
    except RdrkitError as err:  # what teach would say: unknown, or known but not one rules can use
        return [replace(unknown[0], message=str(err), help=None)]
    return []


def report_finding(f, lines: list[str]) -> None:
    """A schema finding in the same ``FILE:LINE:COL: error: ...`` form as a syntax error."""
    from rdrkit.errors import caret_line

    out = [f"{f.file}:{f.line}:{f.column}: error: {f.message} [{f.code} {f.name}]"]
    if 0 < f.line <= len(lines):
        source = lines[f.line - 1]
        end = f.end_column if f.end_line == f.line else len(source) + 1
        out += [f"    {source}", "    " + caret_line(source, f.column, end)]
    if f.help:
        out.append(f"hint: {f.help}")
    print("\n".join(out), file=sys.stderr)


def read_kb(path: str, color: bool = False, schema: bool = True) -> tuple[KnowledgeBase | None, int]:
    """(the knowledge base in ``path``, 0), or (None, exit code) after reporting why not.

    With ``schema`` (the default) the file must also pass ``SCHEMA_RULES``.
    """
    from rdrkit.fileio import decode_source
    from rdrkit.syntax import parse, source_lines

    path = resolve_kb_name(path)
    name = "<stdin>" if path == "-" else path
    try:
        data = read_bytes(path)
    except OSError as exc:
        report_read_error(name, exc)
        return None, 2
    try:
        text = decode_source(data, name)
        kb = parse(text, name)
    except RdrkitError as err:
        report_error(err, color)
        return None, 1
    settle()  # before the schema check, which allocates per use of a feature
    if schema:
        errors = schema_errors(kb, text)
        if errors:
            lines = source_lines(text)
            for f in errors:
                report_finding(f, lines)
            return None, 1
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
