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

from rdrkit.cli import add_color_option

__all__ = [
    "add_arguments",
    "run",
    "add_lint_options",
    "lint_paths",
    "report",
    "expand",
    "check_options",
    "fixable_line",
]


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
    add_color_option(parser, "colour the text output (default: on a terminal, unless NO_COLOR is set)")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_lint_options(parser)


def expand(paths: list[str]) -> list[str]:
    """Files to lint: each argument, or every ``*.rdr`` below a folder (sorted).

    Symbolic links to folders are not followed (a link loop cannot trap the walk); links to
    files are linted as the files they name.
    """
    out: list[str] = []
    for p in paths:
        if p != "-" and os.path.isdir(p):
            found: list[str] = []
            for folder, dirs, files in os.walk(p, followlinks=False):
                dirs.sort()
                found.extend(os.path.join(folder, f) for f in files if f.endswith(".rdr"))
            out.extend(sorted(found))  # a FIFO or a broken link is reported when it is read
            if not found and len(paths) > 1:  # (one folder alone: lint_paths says so)
                print(f"rdrkit: warning: no .rdr files found in {p}", file=sys.stderr)
        else:
            from rdrkit.commands.check import resolve_kb_name

            out.append(resolve_kb_name(p))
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


def check_options(args: argparse.Namespace) -> None:
    """Refuse option combinations that would be ignored (before anything is read or written)."""
    from rdrkit.errors import RdrValueError

    if getattr(args, "unsafe_fixes", False) and not getattr(args, "fix", False):
        raise RdrValueError("--unsafe-fixes only takes effect with --fix (add --fix, or drop it)")
    if getattr(args, "fix", False) and args.files.count("-") > 1:
        raise RdrValueError("- (standard input) can be given once")
    if getattr(args, "statistics", False) and getattr(args, "format", "text") not in (
        "text",
        "full",
        "concise",
    ):
        raise RdrValueError(
            f"--statistics prints a table of counts, not --format {args.format}: drop one of the two"
        )


def lint_paths(args: argparse.Namespace, env_id: str | None = None):
    """Lint every file: (findings, {file: lines}, configs by file, number of I/O errors)."""
    from rdrkit.errors import RdrSyntaxError
    from rdrkit.lint.runner import lint_file, lint_text
    from rdrkit.syntax import source_lines

    check_options(args)
    findings, sources, configs, errors = [], {}, {}, 0
    paths = expand(args.files)
    if not paths:
        print("rdrkit: warning: no .rdr files found in " + ", ".join(args.files), file=sys.stderr)
    # Every configuration is read (and refused, if wrong) before any file is linted or fixed.
    names = {p: (args.stdin_filename or "<stdin>") if p == "-" else p for p in paths}
    all_configs = {p: _config(args, names[p]) for p in paths}
    for path in paths:
        name = names[path]
        config = all_configs[path]
        try:
            if path == "-":
                from rdrkit.fileio import decode_source, read_bytes

                data = read_bytes("-")
                try:
                    text, found = decode_source(data, name), None
                except RdrSyntaxError as exc:
                    text, found = data.decode("utf-8", errors="replace"), exc
                result = lint_text(text, name, env_id=env_id, config=config, error=found)
                if getattr(args, "fix", False):
                    before = text
                    text, result, code = _fix(name, text, result, env_id, config, args.unsafe_fixes, data)
                    errors += code
                    from rdrkit.rewrite import encode_like

                    # The fixed text, or the bytes as they came when nothing was fixed or the
                    # fixes were refused: an editor that pipes its buffer through this never loses it.
                    fixed = not code and text != before
                    sys.stdout.buffer.write(encode_like(text, data) if fixed else data)
                    sys.stdout.flush()
            else:
                text, result = lint_file(path, env_id=env_id, config=config)
                if getattr(args, "fix", False) and any(f.fix is not None for f in result):
                    text, result, code = _fix(path, text, result, env_id, config, args.unsafe_fixes)
                    errors += code
        except OSError as exc:
            from rdrkit.fileio import InputRefused

            verb = "write" if getattr(args, "fix", False) and os.path.isfile(path) else "read"
            why = (
                str(exc) if isinstance(exc, InputRefused) else f"cannot {verb} {name}: {exc.strerror or exc}"
            )
            print(f"rdrkit: error: {why}", file=sys.stderr)
            errors += 1
            continue
        findings.extend(result)
        sources[name] = source_lines(text)
        configs[name] = config
    return findings, sources, configs, errors


def _fix(path: str, text: str, result, env_id, config, unsafe: bool, data: bytes | None = None):
    """Apply the fixes, verified, to ``path`` (``-``: only computed): (text, findings, errors 0/1).

    The fixed text is written only by ``rdrkit.rewrite.write_verified``: it must parse, keep
    every comment and the header, and answer every case as before, up to the names and
    Boolean readings the applied fixes declare. Otherwise nothing is written (exit 2).
    """
    if any(f.code == "RDR001" for f in result):
        return text, result, 0  # never rewrite a file that does not parse
    import hashlib

    from rdrkit.fileio import decode_source, read_bytes
    from rdrkit.lint.fixes import fix_outcome
    from rdrkit.lint.runner import context_for, lint_text
    from rdrkit.rewrite import RewriteRefused, verify, with_booleans, write_verified

    stdin = data is not None
    if data is None:
        data = read_bytes(path)
        if decode_source(data, path) != text:
            print(f"rdrkit: error: {path} changed while it was linted; not fixing it", file=sys.stderr)
            return text, result, 1
    out = fix_outcome(text, lambda t: lint_text(t, path, env_id=env_id, config=config), unsafe=unsafe)
    if not out.applied or out.text == text:
        return text, result, 0
    ctx = context_for(text, path, env_id)
    domain = with_booleans(ctx.domain, out.booleans)
    try:
        if stdin:
            verify(out.text, path, same_answers_as=ctx.kb, domain=domain, renames=out.renames)
        else:
            write_verified(
                path,
                out.text,
                original=data,
                expected_sha256=hashlib.sha256(data).hexdigest(),
                same_answers_as=ctx.kb,
                domain=domain,
                renames=out.renames,
            )
    except RewriteRefused as err:
        print(f"rdrkit: error: {err} (the fixes were not applied)", file=sys.stderr)
        return text, result, 1
    n = len(out.applied)
    print(f"rdrkit: {path}: applied {n} fix{'es' if n != 1 else ''}", file=sys.stderr)
    return out.text, out.remaining, 0


def _color(args: argparse.Namespace) -> bool:
    if args.color == "always":
        return True
    return args.color == "auto" and sys.stdout.isatty() and not os.environ.get("NO_COLOR")


def fixable_line(findings, unsafe: bool = False) -> str:
    """``[*] 2 fixable with the --fix option (1 hidden fix can be enabled with --unsafe-fixes).``"""
    from rdrkit.lint.fixes import fix_counts

    safe, hidden = fix_counts(findings)
    if unsafe:
        safe, hidden = safe + hidden, 0
    if not safe and not hidden:
        return ""
    hide = f"{hidden} hidden fix{'es' if hidden != 1 else ''} can be enabled with the --unsafe-fixes option"
    if not safe:
        return f"No fixes available ({hide}).\n"
    line = f"[*] {safe} fixable with the --fix option"
    return line + (f" ({hide}).\n" if hidden else ".\n")


def report(args: argparse.Namespace, findings, sources, configs, errors: int) -> int:
    """Print the findings in the chosen format; the exit code."""
    from rdrkit.lint import output

    if args.statistics:
        sys.stdout.write(output.render_statistics(findings))
    elif args.format == "json":
        sys.stdout.write(output.render_json(findings))
    elif args.format == "sarif":
        from rdrkit.cli import version
        from rdrkit.lint.sarif import render_sarif

        sys.stdout.write(render_sarif(findings, version()))
    elif args.format == "github":
        sys.stdout.write(output.render_github(findings))
    elif args.format == "concise":
        sys.stdout.write(output.render_concise(findings))
    elif findings or (sources and not errors):
        text = output.render_text(findings, sources, color=_color(args), n_files=len(sources))
        stream = sys.stderr if getattr(args, "fix", False) and "-" in args.files else sys.stdout
        stream.write(text + fixable_line(findings, unsafe=getattr(args, "unsafe_fixes", False)))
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
