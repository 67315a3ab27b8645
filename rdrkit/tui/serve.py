"""``rdrkit teach ... --serve``: the same teaching session, in a web browser (textual-serve).

The server runs one ``rdrkit teach`` session and relays its terminal to the page; a reload,
or another tab, attaches to the same running session (``serve_attach.py``). It listens on
127.0.0.1 unless ``--host`` says otherwise: the session writes files, so it is not for an
open network.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

__all__ = ["serve", "session_command"]


def session_command(args: argparse.Namespace) -> list[str]:
    """The ``rdrkit teach`` command line each browser tab runs (``args`` less the serving)."""
    argv = [sys.executable, "-m", "rdrkit", "teach", str(Path(args.kb).resolve())]
    for flag, value in (
        ("--env", args.env),
        ("--agent", args.agent),
        ("--seed", args.seed),
        ("--retention", args.retention),
        ("--demo", args.demo),
        ("--record", args.record),
        ("--replay", args.replay),
        ("--user", args.user),
        ("--speed", args.speed),
        ("--demo-speed", args.demo_speed),
    ):
        if value is not None:
            argv += [flag, str(value)]
    for cond in args.breaks:
        argv += ["--break", cond]
    argv += [
        f
        for f, on in (
            ("--new", args.new),
            ("--paused", args.paused),
            ("--no-baseline", not args.baseline),
            ("--in-thread", args.in_thread),
        )
        if on
    ]
    return argv


def _refused(args: argparse.Namespace, path: Path) -> int | None:
    """The exit code when the session would refuse to start (after saying why), else None.

    The session runs in a process of the server's, where its errors reach no one: a page
    opened on a file that does not parse stayed blank. So what the session checks first is
    checked here, before anything is served.
    """
    if path.exists():
        from rdrkit.commands.check import read_kb

        kb, code = read_kb(str(path), schema=False)
        if kb is None:
            return code
    if args.record and Path(args.record).exists():
        print(f"rdrkit: error: {args.record} exists; give a new file name for the recording", file=sys.stderr)
        return 2
    return None


def serve(args: argparse.Namespace) -> int:
    try:
        from rdrkit.tui.serve_attach import AttachingServer
    except ImportError:
        print(
            "rdrkit: error: --serve needs textual-serve\n  hint: pip install 'rdrkit[serve]'",
            file=sys.stderr,
        )
        return 2
    path = Path(args.kb)
    refused = _refused(args, path)
    if refused is not None:
        return refused
    if not path.exists() and not (args.new and args.env):
        print(
            f"rdrkit: error: {path} does not exist\n  hint: give --new and --env ID to create it "
            "(a browser tab cannot answer the question a terminal would be asked)",
            file=sys.stderr,
        )
        return 2
    if not 0 < args.port < 65536:
        print(f"rdrkit: error: --port {args.port} is not a port number (1-65535)", file=sys.stderr)
        return 2
    command = shlex.join(session_command(args))
    print(f"serving rdrkit teach on http://{args.host}:{args.port} (ctrl+c stops)", file=sys.stderr)
    AttachingServer(command, host=args.host, port=args.port, title=f"rdrkit teach {path.name}").serve()
    return 0
