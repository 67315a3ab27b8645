"""``rdrkit lint FILE...``: find mistakes in rule bases; findings with stable codes.

Exit 0 when no finding reaches ``--fail-level``, 1 when one does, 2 on a usage or I/O error
(an unreadable file is reported and the other files are still linted). Directories are
searched for ``*.rdr``; ``-`` reads standard input. The option handling and reporting here are
shared with ``rdrkit validate``.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

__all__ = ["HELP", "add_arguments", "run", "add_lint_options", "lint_paths", "report", "expand"]

HELP = "find mistakes in rule bases (unreachable rules, unknown features, ...)"

FORMATS = ("text", "concise", "json", "sarif", "github")


def _selectors(text: str) -> tuple[str, ...]:
    return tuple(t.strip() for t in text.split(",") if t.strip())


def add_lint_options(parser: argparse.ArgumentParser) -> None:
    """The options lint and validate share."""
    parser.add_argument(
        "files", nargs="+", metavar="FILE", help=".rdr files or folders (- for standard input)"
    )
    parser.add_argument(
        "--format",
        choices=FORMATS,
        default="text",
        help="text (with source lines), concise (one line each), json, sarif or github",
    )
    parser.add_argument(
        "--statistics", action="store_true", help="print how many findings each rule gave, not the findings"
    )
    parser.add_argument(
        "--select",
        type=_selectors,
        metavar="RULES",
        help="comma-separated codes, prefixes (RDR1), names or ALL: run only these",
    )
    parser.add_argument("--extend-select", type=_selectors, metavar="RULES", help="run these as well")
    parser.add_argument("--ignore", type=_selectors, metavar="RULES", help="do not run these")
    parser.add_argument(
        "--fail-level",
        choices=("info", "warning", "error"),
        help="lowest severity that makes the exit code 1 (default: info, any finding)",
    )
    parser.add_argument(
        "--no-config", action="store_true", help="ignore [tool.rdrkit.lint] in pyproject.toml"
    )
    parser.add_argument(
        "--fix", action="store_true", help="apply the safe fixes to the files, then report what is left"
    )
    parser.add_argument(
        "--unsafe-fixes", action="store_true", help="with --fix: also apply guesses (did-you-mean names)"
    )
    parser.add_argument("--stdin-filename", metavar="NAME", help="the name to report for standard input")
    parser.add_argument(
        "--color",
        choices=("auto", "always", "never"),
        default="auto",
        help="colour the text output (default: on a terminal, unless NO_COLOR is set)",
    )


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_lint_options(parser)


def expand(paths: list[str]) -> list[str]:
    """Files to lint: each argument, or every ``*.rdr`` below a folder (sorted)."""
    out: list[str] = []
    for p in paths:
        if p != "-" and os.path.isdir(p):
            out.extend(sorted(str(f) for f in Path(p).rglob("*.rdr")))
        else:
            out.append(p)
    return out


def _config(args: argparse.Namespace, file: str):
    from rdrkit.lint.config import LintConfig, check_selectors, find_config

    base = LintConfig() if args.no_config else find_config(file)
    for option in ("select", "extend_select", "ignore"):
        if getattr(args, option):
            check_selectors(getattr(args, option), f"--{option.replace('_', '-')}")
    extend = (base.extend_select + args.extend_select) if args.extend_select else None
    return base.override(
        select=args.select, extend_select=extend, ignore=args.ignore, fail_level=args.fail_level
    )


def lint_paths(args: argparse.Namespace, env_id: str | None = None):
    """Lint every file: (findings, {file: lines}, configs by file, number of I/O errors)."""
    from rdrkit.errors import RdrSyntaxError
    from rdrkit.lint.runner import lint_file, lint_text

    findings, sources, configs, errors = [], {}, {}, 0
    paths = expand(args.files)
    if not paths:
        print("rdrkit: warning: no .rdr files found in " + ", ".join(args.files), file=sys.stderr)
    for path in paths:
        name = (args.stdin_filename or "<stdin>") if path == "-" else path
        config = _config(args, name if path == "-" else path)
        try:
            if path == "-":
                from rdrkit.fileio import decode_source

                data = sys.stdin.buffer.read()
                try:
                    text, found = decode_source(data, name), None
                except RdrSyntaxError as exc:
                    text, found = data.decode("utf-8", errors="replace"), exc
                result = lint_text(text, name, env_id=env_id, config=config, error=found)
            else:
                text, result = lint_file(path, env_id=env_id, config=config)
                if getattr(args, "fix", False) and any(f.fix is not None for f in result):
                    text, result = _fix(path, text, result, env_id, config, args.unsafe_fixes)
        except OSError as exc:
            verb = "write" if getattr(args, "fix", False) and os.path.isfile(path) else "read"
            print(f"rdrkit: cannot {verb} {name}: {exc.strerror or exc}", file=sys.stderr)
            errors += 1
            continue
        findings.extend(result)
        sources[name] = text.splitlines()
        configs[name] = config
    return findings, sources, configs, errors


def _fix(path: str, text: str, result, env_id, config, unsafe: bool):
    """Apply the fixes to ``path`` (atomically, only when something changed): (text, findings)."""
    if any(f.code == "RDR001" for f in result):
        return text, result  # never rewrite a file that does not parse
    from rdrkit.fileio import write_atomic
    from rdrkit.lint.fixes import fix_text
    from rdrkit.lint.runner import lint_text

    new, applied, remaining = fix_text(
        text, lambda t: lint_text(t, path, env_id=env_id, config=config), unsafe=unsafe
    )
    if applied and new != text:
        write_atomic(path, new)
        print(f"rdrkit: {path}: applied {applied} fix{'es' if applied != 1 else ''}", file=sys.stderr)
    return new, remaining


def _color(args: argparse.Namespace) -> bool:
    if args.color == "always":
        return True
    return args.color == "auto" and sys.stdout.isatty() and not os.environ.get("NO_COLOR")


def report(args: argparse.Namespace, findings, sources, configs, errors: int) -> int:
    """Print the findings in the chosen format; the exit code."""
    from rdrkit.lint import output

    if args.statistics:
        sys.stdout.write(output.render_statistics(findings))
    elif args.format == "json":
        sys.stdout.write(output.render_json(findings))
    elif args.format == "sarif":
        from rdrkit.cli import _version
        from rdrkit.lint.sarif import render_sarif

        sys.stdout.write(render_sarif(findings, _version()))
    elif args.format == "github":
        sys.stdout.write(output.render_github(findings))
    elif args.format == "concise":
        sys.stdout.write(output.render_concise(findings))
    elif findings or (sources and not errors):
        sys.stdout.write(output.render_text(findings, sources, color=_color(args), n_files=len(sources)))
    if errors:
        return 2
    failing = any(configs[f.file].fails(f.severity) for f in findings if f.file in configs)
    return 1 if failing else 0


def run(args: argparse.Namespace) -> int:
    import gc

    # A lint run is short and builds large acyclic trees; the cyclic collector only slows it
    # (by about a third on a 16,000-rule file). The process exits right after.
    gc.disable()
    try:
        return report(args, *lint_paths(args))
    finally:
        gc.enable()
