"""The no-rules baseline beside the taught agent: its own process, the curve, the status line."""

from __future__ import annotations

import argparse
import time

from textual.widgets import RichLog, Static

from rdrkit.commands import teach
from rdrkit.tui.baseline import BEHIND, BaselineRun, behind
from rdrkit.tui.session import new_kb
from rdrkit.tui.telemetry import RuleFigures
from rdrkit.tui.trainer_factory import make_trainer
from rdrkit.tui.training_loop import Snapshot

from .helpers import MC, make_app, new_kb_file, sync, until


def test_the_baseline_is_on_by_default_and_no_baseline_turns_it_off():
    parser = argparse.ArgumentParser()
    teach.add_arguments(parser)
    assert parser.parse_args(["kb.rdr"]).baseline is True
    assert parser.parse_args(["kb.rdr", "--no-baseline"]).baseline is False


def test_behind_counts_the_last_episodes_in_a_row_the_taught_agent_did_worse():
    assert behind([100, 900, 800, 700], [500, 500, 500, 500], higher_better=False) == 3
    assert behind([900, 100], [500, 500], higher_better=False) == 0
    assert behind([-5, -9], [-6, -6], higher_better=True) == 1  # the car: less return is worse
    assert behind([900, 900, 900], [500], higher_better=False) == 1  # only paired episodes count


def test_the_baseline_trains_in_its_own_process_level_with_the_episodes_asked_for():
    run = BaselineRun(MC, agent="rdr", seed=3, retention="floor")
    run.start()
    try:
        run.want(2)
        end = time.monotonic() + 60
        while len(run.curve()[0]) < 2 and time.monotonic() < end and run.error is None:
            time.sleep(0.05)
        time.sleep(0.3)  # it stops at two: no third episode arrives
        steps, rewards = run.curve()
        assert run.error is None and len(steps) == 2
        assert run._process.pid is not None and run._process.is_alive()
    finally:
        run.stop()
    same = make_trainer(MC, agent="rdr", advisor=None, seed=3, kb=new_kb(MC), retention="floor")
    while len(same.episode_steps) < 2:
        same.step()
    assert steps == tuple(same.episode_steps) and rewards == tuple(same.episode_rewards)  # same seed


class _Curve:
    """A baseline whose curve is given (the status line's logic, without a second process)."""

    def __init__(self, steps):
        self.steps = tuple(steps)

    def want(self, episodes):
        pass

    def curve(self):
        return self.steps, tuple(-float(s) for s in self.steps)

    def stop(self):
        pass


@sync
async def test_the_status_line_says_when_the_taught_agent_falls_behind_and_names_the_rules(tmp_path):
    from rdrkit.kb import Case
    from rdrkit.syntax import parse_condition
    from rdrkit.tui.session import TeachSession

    path = new_kb_file(tmp_path)
    TeachSession.open(path, user="tester").add_rule(
        Case.of(position=-0.5, velocity=0.01), parse_condition("velocity > 0"), "GO RIGHT"
    )
    app = make_app(path)
    async with app.run_test(size=(120, 40)) as pilot:
        await until(pilot, lambda: app.snapshot is not None)
        app.baseline = _Curve([500] * 8)
        taught = (200, 300, 400) + (900,) * BEHIND  # better at first, then behind five in a row
        app.telemetry.set_figures({"T": RuleFigures(fired=50, followed=40, recent=(0, 0, 0, 8, 8, 8, 8, 8))})
        snapshot = Snapshot(
            episode=8, episode_step=0, total_steps=sum(taught), interactions=0, episode_steps=taught,
            episode_rewards=tuple(-float(s) for s in taught), case=None, last_action=None,
            chosen_by=None, running=False, speed=None, episodes=8,
        )  # fmt: skip
        shown = app._with_baseline(snapshot)
        assert shown.baseline_steps == (500,) * 8
        line = app.main.query_one("#standing", Static)
        assert line.display
        said = app.main.standing
        assert f"followed most then: line {app.session.line_of('T')} (40×)" in said
        await pilot.pause()
        log = "\n".join(s.text for s in app.main.query_one("#events", RichLog).lines)
        assert "behind the no-rules agent" in log
        assert f"followed most then: line {app.session.line_of('T')} (40×)" in " ".join(log.split())
        # The log names the rule by its anchor: once the rule is gone, its line is not quoted.
        app._show(app.teacher.delete("T"))
        await pilot.pause()
        log = " ".join(" ".join(s.text for s in app.main.query_one("#events", RichLog).lines).split())
        assert "followed most then: no longer in the tree (40×)" in log
        better = Snapshot(
            **{**snapshot.__dict__, "episode_steps": (100,) * 8, "episode_rewards": (-100.0,) * 8}
        )
        app._with_baseline(better)
        assert app.main.standing == "" and not line.display


def test_the_training_processes_write_nothing_on_the_terminal_the_session_draws_on(capfd):
    """Textual draws on the terminal: a child's own output (gymnasium's "Taxi-v3 is out of
    date" warning, SDL's "XDG_RUNTIME_DIR is invalid") was written over the session's top line."""
    import threading
    from pathlib import Path

    from rdrkit.syntax import parse_file
    from rdrkit.tui.trainer_process import ProcessLoop, RemoteAdvisor

    taxi = "Taxi-v3"
    kb = parse_file(Path(__file__).parents[2] / "knowledge_bases" / "gym" / "taxi.rdr")
    config = {
        "env_id": taxi,
        "agent": "rdr",
        "seed": 0,
        "retention": "floor",
        "kb": kb,
        "breakpoints": (),
        "demo_user": None,
        "replay": None,
        "schema": None,
    }
    snapshots: list[object] = []
    stop = threading.Event()
    loop = ProcessLoop(config, RemoteAdvisor(lambda *a: None), snapshots.append, running=True, speed=None)
    trainer = threading.Thread(target=loop.run, kwargs={"cancelled": stop.is_set}, daemon=True)
    baseline = BaselineRun(taxi, agent="rdr", seed=0, retention="floor")
    baseline.start()
    trainer.start()
    try:
        baseline.want(1)
        end = time.monotonic() + 60
        while (not baseline.curve()[0] or len(snapshots) < 3) and time.monotonic() < end:
            time.sleep(0.05)
        assert baseline.error is None and baseline.curve()[0] and len(snapshots) >= 3
    finally:
        stop.set()
        trainer.join(10)
        baseline.stop()
    out, err = capfd.readouterr()
    assert (out, err) == ("", "")


def test_a_frame_drawn_in_the_sessions_own_process_writes_nothing_on_its_terminal(tmp_path):
    """With --in-thread the trainer renders in the session's process, whose stderr is the
    terminal: SDL, set up for a window the session never opens, wrote "XDG_RUNTIME_DIR is
    invalid" over the top line. A process of its own: pygame sets SDL up once a process."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    script = (
        "import warnings\n"
        "from rdrkit.syntax import parse_file\n"
        "from rdrkit.tui.env_views import frame_of\n"
        "from rdrkit.tui.trainer_factory import make_trainer\n"
        f"kb = parse_file({str(Path(__file__).parents[2] / 'knowledge_bases' / 'gym' / 'taxi.rdr')!r})\n"
        "with warnings.catch_warnings():\n"
        "    warnings.simplefilter('ignore')  # gymnasium's 'Taxi-v3 is out of date': Textual captures those\n"
        "    trainer = make_trainer('Taxi-v3', agent='rdr', advisor=None, seed=0, kb=kb)\n"
        "trainer.step()\n"
        "assert frame_of(trainer) is not None\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("XDG_RUNTIME_DIR", "SDL_VIDEODRIVER")}
    done = subprocess.run(
        [sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert "XDG_RUNTIME_DIR" not in done.stderr and "error" not in done.stderr.lower(), done.stderr
