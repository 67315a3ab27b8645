"""``rdrkit validate FILE... [--env ID]``: lint against an environment's live feature space, with coverage.

The rules run against the environment's schema (its features, types, ranges and
conclusions, whatever the header says; ``schema-mismatch`` reports where the header
disagrees), and each file that parses gets a coverage report over states sampled from the
live environment with a seeded random policy. Exit codes as ``rdrkit lint``.
"""

from __future__ import annotations

import argparse
import json
import sys

from rdrkit.cli import bounded, count, version
from rdrkit.commands.lint import add_lint_options, lint_paths, report

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_lint_options(parser)
    parser.add_argument(
        "--env",
        metavar="ID",
        help="environment id, e.g. rdrkit/MountainCar-v0 (default: the files' @env header line)",
    )
    parser.add_argument(
        "--states",
        type=bounded(0, 1_000_000),
        default=2000,
        metavar="N",
        help="states to sample for the coverage report (default 2000, at most 1000000; 0: no report)",
    )
    parser.add_argument(
        "--seed", type=count, default=0, help="seed of the sampling rollout (0 or more; default 0)"
    )


def _header_env(args: argparse.Namespace) -> str:
    """The one environment the files' headers name (``--env`` not given)."""
    from rdrkit.commands.lint import expand
    from rdrkit.errors import RdrkitError, RdrValueError
    from rdrkit.fileio import read_source
    from rdrkit.syntax import parse

    envs: dict[str, list[str]] = {}
    for path in expand(args.files):
        if path == "-":
            raise RdrValueError("give --env ID to validate standard input")
        try:
            env = parse(read_source(path), path).header.env
        except RdrkitError:
            continue  # reported as a syntax-error finding by the lint run
        if env is None:
            raise RdrValueError(f"{path} names no environment in its header (@env ID): give --env ID")
        envs.setdefault(env, []).append(path)
    if len(envs) > 1:
        raise RdrValueError(
            "the files are for different environments ("
            + "; ".join(f"{e}: {', '.join(p)}" for e, p in envs.items())
            + "): validate each group with its --env"
        )
    if not envs:
        raise RdrValueError("no file names its environment in its header (@env ID): give --env ID")
    return next(iter(envs))


def run(args: argparse.Namespace) -> int:
    from rdrkit.commands.lint import check_options
    from rdrkit.envs.modules import import_for
    from rdrkit.envs.schemas import schema_for

    check_options(args)
    if args.env is None:
        args.env = _header_env(args)
    import_for(args.env)  # a file's @env module:Id imports only a module named on the command line
    _header_schema(args)
    schema_for(args.env)  # an unknown id is a usage error (exit 2, with did-you-mean)
    findings, sources, configs, errors = lint_paths(args, env_id=args.env)
    reports = _coverage(args, sources, findings) if args.states else {}
    if args.format == "json":
        from rdrkit.lint.output import render_json

        data = {
            "findings": json.loads(render_json(findings)),
            "coverage": {f: c.to_dict() for f, c in reports.items()},
        }
        sys.stdout.write(json.dumps(data, indent=2, ensure_ascii=False) + "\n")
        code = 2 if errors else (1 if any(configs[f.file].fails(f.severity) for f in findings) else 0)
        return code
    if args.format == "sarif":
        from rdrkit.lint.sarif import to_sarif

        log = to_sarif(findings, version())
        log["runs"][0]["properties"] = {"coverage": {f: c.to_dict() for f, c in reports.items()}}
        sys.stdout.write(json.dumps(log, indent=2, ensure_ascii=False) + "\n")
        return 2 if errors else (1 if any(configs[f.file].fails(f.severity) for f in findings) else 0)
    code = report(args, findings, sources, configs, errors)
    for file, cov in reports.items():
        if args.format == "github":
            print(
                f"::notice file={file}::{cov.advised} of {cov.states} sampled states of {cov.env_id} "
                f"get advice ({100 * cov.advice_share:.1f}%)"
            )
        else:
            from rdrkit.lint.coverage import render_coverage

            sys.stdout.write("\n" + render_coverage(cov, file))
    return code


def _coverage(args: argparse.Namespace, sources: dict, findings) -> dict:
    from rdrkit.lint.coverage import coverage
    from rdrkit.syntax import parse

    broken = {f.file for f in findings if f.code == "RDR001"}
    out = {}
    for file, lines in sources.items():
        if file in broken:
            continue
        kb = parse("\n".join(lines) + "\n", source=file)
        if kb.header.multiple:  # the coverage report counts single-classification routes
            print(f"{file}: note: no coverage report for a @kind multiple knowledge base", file=sys.stderr)
            continue
        out[file] = coverage(kb, args.env, args.states, args.seed)
    return out


def _header_schema(args: argparse.Namespace) -> None:
    """For an env other than the paper's, the first file's own header names its schema.

    (Its features and actions are then checked against the live spaces by the coverage
    report's observation-space check.)
    """
    from rdrkit.envs.schemas import PAPER_ENV_IDS, register_header_schema
    from rdrkit.errors import RdrkitError
    from rdrkit.syntax import parse_file

    if args.env in PAPER_ENV_IDS:
        return
    for path in args.files:
        if path == "-":
            return  # standard input is read once, by lint
        try:
            header = parse_file(path).header
        except (RdrkitError, OSError):
            continue  # lint reports it
        if header.env in (None, args.env):
            register_header_schema(header, args.env)
        return
