"""``rdrkit teach KB.rdr --env ID``: the interactive teaching session (a Textual TUI)."""

from __future__ import annotations

import argparse
import getpass
import sys
from pathlib import Path

HELP = "open the interactive teaching session (Textual TUI)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "kb", metavar="KB.rdr", help="the knowledge base to teach (created, after asking, if missing)"
    )
    p.add_argument("--env", metavar="ID", help="environment id (default: the KB header's env)")
    p.add_argument(
        "--agent",
        default="rdr",
        choices=["rdr"],
        help="learning agent: rdr, Q-learning with the KB as its advice model",
    )
    p.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
    p.add_argument("--demo", metavar="USER", help="let a simulated user answer, e.g. rules:mc_full")
    p.add_argument("--record", metavar="FILE", help="record the session's answers to FILE (a new file)")
    p.add_argument("--replay", metavar="FILE", help="replay a recorded session")
    p.add_argument("--user", default=None, help="your name in the rules' provenance (default: login name)")
    p.add_argument("--new", action="store_true", help="create a missing KB without asking")
    p.add_argument("--paused", action="store_true", help="start with training paused")
    p.add_argument("--speed", type=float, default=100, help="steps per second (0: as fast as possible)")


def _fail(message: str) -> int:
    print(f"rdrkit teach: {message}", file=sys.stderr)
    return 2


def _ask_create(path: Path, env: str) -> bool:
    if not sys.stdin.isatty():
        return False
    answer = input(f"{path} does not exist. Create a new knowledge base for {env}? [y/N] ")
    return answer.strip().lower() in ("y", "yes")


def run(args: argparse.Namespace) -> int:
    from rdrkit.envs import register_envs
    from rdrkit.envs.schemas import schema_for
    from rdrkit.errors import RdrSyntaxError
    from rdrkit.syntax import parse, render_syntax_error
    from rdrkit.tui.recording import Recorder, read_recording
    from rdrkit.tui.session import TeachSession

    register_envs()
    path = Path(args.kb)
    user = args.user or _login()
    recording = read_recording(Path(args.replay)) if args.replay else None
    env = args.env or (recording.env if recording else None)
    try:
        if recording is not None:
            env = env or recording.env
            if env != recording.env:
                return _fail(f"the recording is for {recording.env}, not {env}")
            if path.exists() and path.read_text(encoding="utf-8") != recording.kb_text:
                return _fail(
                    f"{path} differs from the KB the recording started from; "
                    "replay into a new file name (it will be created) so nothing is overwritten"
                )
            if not path.exists():
                from rdrkit.fileio import write_atomic

                parse(recording.kb_text, source=str(path))  # refuse a damaged recording before writing
                write_atomic(path, recording.kb_text)
        if path.exists():
            session = TeachSession.open(path, user=user)
            env = env or session.kb.header.env
            if env is None:
                return _fail(f"{path} names no environment in its header: give --env ID")
            if session.kb.header.env and session.kb.header.env != env:
                return _fail(f"{path} is a knowledge base for {session.kb.header.env}, not {env}")
            _register_header_schema(session.kb, env)
            schema_for(env)
        else:
            if env is None:
                return _fail(f"{path} does not exist: give --env ID to start a new knowledge base")
            schema_for(env)
            if not (args.new or _ask_create(path, env)):
                return _fail(f"{path} does not exist (use --new to create it without asking)")
            session = TeachSession.create(path, env, user=user)
            print(f"created {path}: IF TRUE : {session.kb.no_advice}", file=sys.stderr)
    except RdrSyntaxError as err:
        print(render_syntax_error(err, color=sys.stderr.isatty()), file=sys.stderr)
        return 1
    demo_user = None
    if args.demo:
        from rdrkit.tui.training import make_demo_user

        demo_user = make_demo_user(args.demo, env, args.seed)
    recorder = None
    if args.record:
        if Path(args.record).exists():
            return _fail(f"{args.record} exists; give a new file name for the recording")
        recorder = Recorder(
            Path(args.record),
            env=env,
            agent=args.agent,
            seed=args.seed,
            kb_text=path.read_text(encoding="utf-8"),
        )
    from rdrkit.tui.app import TeachApp

    app = TeachApp(
        session,
        env,
        agent=recording.agent if recording else args.agent,
        seed=recording.seed if recording else args.seed,
        running=not args.paused,
        speed=None if args.speed <= 0 else args.speed,
        demo_user=demo_user,
        recorder=recorder,
        replay=recording.events if recording else None,
    )
    code = app.run()
    if session.dirty:
        print(
            f"rdrkit teach: {path} was not written to (changed on disk); see the messages above",
            file=sys.stderr,
        )
    print(f"{path}: {len(session.kb)} rule(s), {session.committed} added in this session", file=sys.stderr)
    return int(code or 0)


def _register_header_schema(kb, env: str) -> None:
    """For an env other than the paper's, the header's features and actions are its schema."""
    from rdrkit.envs.schemas import PAPER_ENV_IDS, register_schema, schema_from_header

    if env not in PAPER_ENV_IDS and kb.header.features:
        register_schema(schema_from_header(kb.header, env))


def _login() -> str:
    try:
        return getpass.getuser()
    except Exception:
        return "teacher"
