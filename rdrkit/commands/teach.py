"""``rdrkit teach KB.rdr --env ID``: the interactive teaching session (a Textual TUI)."""

from __future__ import annotations

import argparse
import getpass
import sys
from pathlib import Path

from rdrkit.agents.knobs import RETENTIONS, SESSION_RETENTION  # pure Python: no engine loads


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
    from rdrkit.cli import bounded, count, rate

    p.add_argument("--seed", type=count, default=0, help="random seed (0 or more; default: 0)")
    p.add_argument(
        "--retention",
        choices=RETENTIONS,
        default=None,
        help=f"how the agent keeps advice (default: {SESSION_RETENTION}; ppr is the paper's, floor "
        "never reuses below 0.2, trial follows each rule while following it pays off, "
        "trial-recheck is trial that keeps re-trying a rule whose lead is small, always never "
        "lets go; a replay uses the recording's)",
    )
    p.add_argument("--demo", metavar="USER", help="let a simulated user answer, e.g. rules:mc_full")
    p.add_argument("--record", metavar="FILE", help="record the session's answers to FILE (a new file)")
    p.add_argument("--replay", metavar="FILE", help="replay a recorded session")
    p.add_argument("--user", default=None, help="your name in the rules' provenance (default: login name)")
    p.add_argument("--new", action="store_true", help="create a missing KB without asking")
    p.add_argument(
        "--kind",
        choices=("single", "multiple"),
        default=None,
        help="a new KB's kind: single (default) or multiple (MCRDR: every rule that holds gives its "
        "conclusion, and the agent chooses among them by its Q-values); an existing KB's header says",
    )
    p.add_argument("--paused", action="store_true", help="start with training paused")
    p.add_argument(
        "--speed", type=rate(zero_ok=True), default=100, help="steps per second (0: as fast as possible)"
    )
    p.add_argument(
        "--break",
        dest="breaks",
        metavar="COND",
        action="append",
        default=[],
        help="pause into step-in when COND holds (a .rdr condition, 'line N', 'crash', 'steps N'); repeatable",
    )
    p.add_argument(
        "--demo-speed",
        type=rate(zero_ok=False),
        default=1.0,
        metavar="X",
        help="pace of the demonstration's step-ins (2: twice as fast)",
    )
    p.add_argument(
        "--in-thread",
        action="store_true",
        help="train in a thread of the UI's process instead of a process of its own (slower)",
    )
    p.add_argument(
        "--baseline",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="train the same seed without rules in a process of its own, drawn on the learning curve "
        "and compared episode by episode (default: on; --no-baseline turns it off)",
    )
    p.add_argument(
        "--serve", action="store_true", help="serve the session to a web browser (needs rdrkit[serve])"
    )
    p.add_argument(
        "--host", default="127.0.0.1", help="with --serve: the address to listen on (default: 127.0.0.1)"
    )
    p.add_argument(
        "--port", type=bounded(1, 65535), default=8000, help="with --serve: the port (default: 8000)"
    )


def _fail(message: str) -> int:
    print(f"rdrkit: error: {message}", file=sys.stderr)
    return 2


def _no_terminal() -> str | None:
    """Why the session cannot run here (no terminal to draw on), or None."""
    import os

    if sys.stdin.isatty() and sys.stdout.isatty():
        return None
    if os.environ.get("TEXTUAL_DRIVER", "").endswith(":WebDriver"):
        return None  # a browser tab of --serve: textual-serve relays the app over pipes
    return (
        "the teaching session is interactive and needs a terminal (standard input and output "
        "are not one); to train without one, use rdrkit experiment"
    )


def _ask_create(path: Path, env: str) -> bool:
    if not sys.stdin.isatty():
        return False
    answer = input(f"{path} does not exist. Create a new knowledge base for {env}? [y/N] ")
    return answer.strip().lower() in ("y", "yes")


def run(args: argparse.Namespace) -> int:
    from rdrkit.envs import register_envs
    from rdrkit.envs.modules import import_for
    from rdrkit.envs.schemas import schema_for
    from rdrkit.errors import RdrkitError, RdrSyntaxError
    from rdrkit.syntax import parse
    from rdrkit.tui.breakpoints import parse_breakpoint
    from rdrkit.tui.recording import Recorder, read_recording
    from rdrkit.tui.session import TeachSession

    if not args.demo_speed > 0:
        return _fail(
            f"--demo-speed {args.demo_speed:g}: give a pace above 0 (1 is the default, 2 twice as fast)"
        )
    if args.serve:
        from rdrkit.tui.serve import serve

        return serve(args)
    if args.record and Path(args.record).exists():  # refuse before anything is created
        return _fail(f"{args.record} exists; give a new file name for the recording")
    register_envs()
    path = Path(args.kb)
    user = args.user or _login()
    recording = read_recording(Path(args.replay)) if args.replay else None
    env = args.env or (recording.env if recording else None)
    retention = args.retention or SESSION_RETENTION
    if recording is not None:
        if args.retention is not None and args.retention != recording.retention:
            return _fail(
                f"the recording was made with --retention {recording.retention}, not {args.retention}"
            )
        retention = recording.retention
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

                if no_terminal := _no_terminal():
                    return _fail(no_terminal)
                parse(recording.kb_text, source=str(path))  # refuse a damaged recording before writing
                write_atomic(path, recording.kb_text)
        if path.exists():
            if args.kind is not None:
                return _fail(f"--kind is for a new file: {path} exists and its header gives its kind")
            session = TeachSession.open(path, user=user)
            if session.kb.header.multiple and args.demo:
                return _fail(
                    f"--demo: {path} is @kind multiple, and the simulated users teach single "
                    "classification; teach it yourself (the step-in stops, replaces or adds a conclusion)"
                )
            from rdrkit.commands.check import report_finding, schema_errors
            from rdrkit.fileio import read_source
            from rdrkit.syntax import source_lines

            text = read_source(path)
            problems = schema_errors(session.kb, text)
            if problems:  # the verdict of rdrkit check: a file it rejects is not taught either
                for f in problems:
                    report_finding(f, source_lines(text))
                return 1
            env = env or session.kb.header.env
            if env is None:
                return _fail(f"{path} names no environment in its header: give --env ID")
            if session.kb.header.env and session.kb.header.env != env:
                return _fail(f"{path} is a knowledge base for {session.kb.header.env}, not {env}")
            import_for(env)  # @env module:Id imports only a module named on the command line
            _register_header_schema(session.kb, env)
            schema_for(env)
        else:
            if env is None:
                return _fail(f"{path} does not exist: give --env ID to start a new knowledge base")
            import_for(env)
            schema_for(env)
            if not (args.new or _ask_create(path, env)):
                return _fail(f"{path} does not exist (use --new to create it without asking)")
            if args.demo and args.kind == "multiple":
                return _fail(
                    "--demo: the simulated users teach single classification, not a @kind multiple KB"
                )
            if args.demo:  # a misspelt user name must not leave a new file behind
                from rdrkit.tui.trainer_factory import make_demo_user

                make_demo_user(args.demo, env, args.seed)
            if no_terminal := _no_terminal():
                return _fail(no_terminal)
            session = TeachSession.create(path, env, user=user, multiple=args.kind == "multiple")
            print(f"created {path}: IF TRUE: {session.kb.no_advice}", file=sys.stderr)
    except RdrSyntaxError as err:
        from rdrkit.commands.check import report_error

        report_error(err, color=sys.stderr.isatty())
        return 1
    except RdrkitError as err:
        return _fail(str(err))
    except OSError as err:
        return _fail(f"cannot open {path}: {err.strerror or err}")
    breakpoints = []
    for text in args.breaks:
        parsed = parse_breakpoint(text, schema_for(env).feature_names)
        if isinstance(parsed, str):
            return _fail(f"--break {text!r}: {parsed}")
        breakpoints.append(parsed)
    demo_user = None
    if args.demo:
        from rdrkit.tui.trainer_factory import make_demo_user

        demo_user = make_demo_user(args.demo, env, args.seed)
    if no_terminal := _no_terminal():
        return _fail(no_terminal)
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
            retention=retention,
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
        breakpoints=tuple(breakpoints),
        demo_speed=args.demo_speed,
        baseline=args.baseline,
        process=not args.in_thread,
        retention=retention,
    )
    code = app.run()
    if session.dirty:
        why = session.save_error or "it changed on disk"
        print(f"rdrkit teach: the session's last changes are not in {session.path} ({why})", file=sys.stderr)
        code = code or 1
    n = len(session.kb)
    print(
        f"{session.path}: {n} rule{'s' if n != 1 else ''}, {session.committed} added in this session",
        file=sys.stderr,
    )
    return int(code or 0)


def _register_header_schema(kb, env: str) -> None:
    """For an env other than the paper's, the header's features and actions are its schema."""
    from rdrkit.envs.schemas import register_header_schema

    register_header_schema(kb.header, env)


def _login() -> str:
    try:
        return getpass.getuser()
    except Exception:
        return "teacher"
