"""``rdrkit test KB [CASES ...]``: cornerstones and case files as regression tests.

Every rule's cornerstone must still reach its rule and get its conclusion; every row of each
CSV case file must get its ``expected`` conclusion. A failure prints
``CASES:ROW: expected GO RIGHT, got GO LEFT (rule at KB:LINE)`` and the trace. Exit 0 when
all pass, 1 on failures, 2 on usage or input errors. ``--format junit`` is JUnit XML for CI.
"""

from __future__ import annotations

import argparse
import sys

from rdrkit.cli import add_color_option
from rdrkit.commands.check import read_kb, report_error, use_color
from rdrkit.errors import RdrkitError

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", metavar="KB", help=".rdr file (- for standard input)")
    parser.add_argument(
        "cases",
        nargs="*",
        metavar="CASES",
        help="CSV case files: feature columns, 'expected', optional 'name'",
    )
    parser.add_argument(
        "--format", choices=("text", "json", "junit"), default="text", help="report format (default: text)"
    )
    parser.add_argument(
        "--output", "-o", metavar="FILE", help="write the report to FILE instead of standard output"
    )
    parser.add_argument(
        "--env", metavar="ID", help="type the case files by this environment's schema instead of the header's"
    )
    add_color_option(parser)


def run(args: argparse.Namespace) -> int:
    from rdrkit.authoring.cases import read_cases
    from rdrkit.authoring.report import as_json, as_junit, as_text
    from rdrkit.authoring.schema import schema_of
    from rdrkit.authoring.testing import run_tests
    from rdrkit.fileio import refuse_overwriting_inputs

    color = use_color(args, sys.stderr)
    if args.file == "-" and "-" in args.cases:
        print("rdrkit test: error: only one of KB and CASES can be standard input", file=sys.stderr)
        return 2
    refuse_overwriting_inputs(args.output, [args.file, *args.cases])  # before anything is read
    kb, code = read_kb(args.file, color)
    if kb is None:
        return 2 if code else code
    try:
        schema = schema_of(kb, args.env)
        cases = []
        for path in args.cases:
            cases.extend(read_cases(path, schema.features, schema.conclusions))
    except OSError as exc:
        from rdrkit.commands.check import report_read_error

        report_read_error(str(exc.filename or path), exc)
        return 2
    except RdrkitError as err:
        report_error(err, color)
        return 2
    from rdrkit.authoring.cases import warn_outside_working_ranges

    warn_outside_working_ranges(cases, schema.features)
    outcomes = run_tests(kb, cases)
    if not outcomes:  # nothing ran: not a pass
        given = "the CASES files hold no rows" if args.cases else "no CASES file was given"
        print(
            f"rdrkit test: error: nothing to test: {kb.source} has no @cornerstone and {given} "
            "(rdrkit test KB CASES.csv)",
            file=sys.stderr,
        )
        return 2
    if args.format == "json":
        text = as_json(outcomes, kb.source)
    elif args.format == "junit":
        text = as_junit(outcomes, kb.source)
    else:
        text = as_text(outcomes)
    if args.output:
        from rdrkit.fileio import write_atomic

        try:
            write_atomic(args.output, text)
        except OSError as exc:
            print(f"rdrkit: error: cannot write {args.output}: {exc.strerror or exc}", file=sys.stderr)
            return 2
        if args.format != "text":
            sys.stdout.write(as_text(outcomes).splitlines()[-1] + "\n")
    else:
        sys.stdout.write(text)
    return 1 if any(not o.passed for o in outcomes) else 0
