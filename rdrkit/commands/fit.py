"""``rdrkit fit KB --cases CASES.csv``: build or extend a knowledge base from labelled cases.

Each case the tree gets wrong goes to an expert (``--expert``: ``auto``, the built-in one, by
default; ``rules:mc_full`` or a simulated user's name), whose rule is added the RDR way with
``@added`` provenance. Reports rules added, accuracy on the cases and the tree's depth. The
rules are written into the file's own text (every other line unchanged) through the verified
writer (``rdrkit.rewrite.write_verified``: it must read back as the new tree, keeps line ends
and byte-order mark, refuses when the file changed meanwhile); a new file gets the ``--env``
schema as its header. A ``@kind multiple`` file (or a new one with ``--kind multiple``) is fitted
by MCRDR practice with the built-in expert (``rdrkit.authoring.fit_multiple``): an ``expected``
cell lists a case's conclusions, ``A|B``. Exit 0 when every case is right, 1 when some are still
wrong, 2 on usage or input errors.
"""

from __future__ import annotations

import argparse
import os
import sys

from rdrkit.commands.check import report_error, use_color
from rdrkit.errors import RdrkitError, RdrValueError

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", metavar="KB", help=".rdr file to extend (created when it does not exist)")
    parser.add_argument(
        "--cases", required=True, metavar="CASES.csv", help="labelled cases: feature columns and 'expected'"
    )
    parser.add_argument(
        "--expert",
        default="auto",
        metavar="ORACLE",
        help="auto (default), rules:NAME|PATH.rdr, or a simulated user's name",
    )
    parser.add_argument(
        "--env", metavar="ID", help="the environment's schema (for a new file, or to type the cases)"
    )
    from rdrkit.cli import add_color_option, bounded, count

    parser.add_argument(
        "--seed", type=count, default=0, help="seed of a state-based simulated user's draws (default 0)"
    )
    parser.add_argument(
        "--max-passes",
        type=bounded(1, 10_000),
        default=20,
        metavar="N",
        help="passes over the cases at most (1 to 10000; default 20)",
    )
    parser.add_argument(
        "--output", "-o", metavar="FILE", help="write the result to FILE and leave KB unchanged"
    )
    parser.add_argument(
        "--kind",
        choices=("single", "multiple"),
        help="for a new KB: single (default) or multiple classification (MCRDR, expected cells A|B)",
    )
    parser.add_argument("--dry-run", action="store_true", help="report, write nothing")
    add_color_option(parser)


def _new_text(old_kb, new_kb, source: str | None) -> str:
    from rdrkit.authoring.splice import splice_rules
    from rdrkit.syntax import format_checked

    if source is not None:
        spliced = splice_rules(source, old_kb, new_kb)
        if spliced is not None:
            return spliced
        print(
            f"{old_kb.source}: note: the new rules could not be placed in the file's own layout; writing the canonical layout (rdrkit fmt)",
            file=sys.stderr,
        )
    return format_checked(new_kb)


def run(args: argparse.Namespace) -> int:
    from rdrkit.authoring.cases import read_cases
    from rdrkit.authoring.fit import fit
    from rdrkit.authoring.inputs import read_input
    from rdrkit.authoring.schema import schema_of
    from rdrkit.authoring.simulated import expert_for
    from rdrkit.fileio import decode_source
    from rdrkit.kb import KnowledgeBase
    from rdrkit.syntax import parse

    color = use_color(args, sys.stderr)
    if args.file == "-":
        print("rdrkit fit: error: fit rewrites KB, so it must be a file, not standard input", file=sys.stderr)
        print("hint: use --output FILE to write the result elsewhere", file=sys.stderr)
        return 2
    from rdrkit.fileio import refuse_overwriting_inputs

    expert_file = args.expert[len("rules:") :] if args.expert.startswith("rules:") else None
    # Without --output fit rewrites KB in place. --output promises to leave KB unchanged, so it
    # may not name KB itself (or a link to it), nor any other input.
    refuse_overwriting_inputs(args.output, [args.file, args.cases, expert_file])
    original: bytes | None = None
    source: str | None = None
    try:
        if os.path.exists(args.file):
            original = read_input(args.file)
            source = decode_source(original, args.file)
            kb = parse(source, args.file)
        else:
            header = schema_of(None, args.env).header if args.env else None
            kb = KnowledgeBase(header=header, source=args.file) if header else KnowledgeBase(source=args.file)
            if args.kind == "multiple":
                from dataclasses import replace

                kb = replace(kb, header=replace(kb.header, kind="multiple"))
        if args.kind is not None and original is not None and (args.kind == "multiple") != kb.header.multiple:
            raise RdrValueError(
                f"--kind {args.kind}: {args.file} exists and is @kind {'multiple' if kb.header.multiple else 'single'}; "
                "--kind is for a new file"
            )
        if kb.header.multiple and args.expert != "auto":
            raise RdrValueError(
                f"--expert {args.expert}: the simulated users answer single classification; "
                f"{args.file} is @kind multiple, which fit builds with the built-in expert (--expert auto)"
            )
        schema = schema_of(kb, args.env)
        cases = read_cases(args.cases, schema.features, schema.conclusions)
        expert = expert_for(args.expert, schema.env or kb.header.env, args.seed)
    except OSError as exc:
        from rdrkit.commands.check import report_read_error

        report_read_error(str(exc.filename or args.file), exc)
        return 2
    except RdrkitError as err:
        report_error(err, color)
        return 2
    if not cases:
        print(f"{args.cases}: error: the case file has a header but no cases", file=sys.stderr)
        return 2
    from rdrkit.authoring.cases import declared_features, warn_outside_working_ranges

    if not schema.features and any(isinstance(v, str) for lc in cases for v in lc.case.values()):
        # Named values make a category, which only a header can say: `outlook == rain` written
        # without one reads back as two features. Declare every column as the cases type it.
        from dataclasses import replace

        kb = replace(kb, header=replace(kb.header, features=declared_features(cases)))
        schema = schema_of(kb, args.env)
    warn_outside_working_ranges(cases, schema.features)
    if kb.header.multiple:
        from rdrkit.authoring.fit_multiple import fit_multiple

        report = fit_multiple(kb, cases, features=schema.features, max_passes=args.max_passes)
    else:
        report = fit(kb, cases, expert, features=schema.features, max_passes=args.max_passes)
    print(
        f"{args.file}: added {report.added} rule{'s' if report.added != 1 else ''} "
        f"({report.passes} pass{'es' if report.passes != 1 else ''}, expert {expert.name}); "
        f"accuracy {report.correct}/{report.total} ({100 * report.accuracy:.2f}%) on {args.cases}; "
        f"depth {report.kb.depth()} (was {kb.depth()}), {len(report.kb)} rules"
    )
    for lc, why in report.wrong[:10]:
        print(f"{lc.where}: still wrong: {why}")
    if len(report.wrong) > 10:
        print(f"... and {len(report.wrong) - 10} more")
    if not args.dry_run and report.added:
        import hashlib

        from rdrkit.rewrite import write_verified

        target = args.output or args.file
        try:
            text = _new_text(kb, report.kb, source)
            same_file = target == args.file or (
                os.path.exists(target) and os.path.exists(args.file) and os.path.samefile(target, args.file)
            )
            write_verified(
                target,
                text,
                original=original,
                expect=report.kb,
                # Refuse when someone changed the file on disk while fit was running.
                expected_sha256=hashlib.sha256(original).hexdigest()
                if same_file and original is not None
                else None,
            )
        except RdrkitError as err:
            report_error(err, color)
            return 2
        except OSError as exc:
            print(
                f"rdrkit: error: cannot write {target}: {exc.strerror or exc}; the rules above were not saved",
                file=sys.stderr,
            )
            return 2
    return 0 if not report.wrong else 1
