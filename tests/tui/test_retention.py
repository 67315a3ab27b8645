"""The session's advice retention: knobs.py's SESSION_RETENTION by default, chosen by --retention,
kept by a recording."""

from __future__ import annotations

import json
import queue
import threading

import pytest

from rdrkit.agents.knobs import SESSION_RETENTION as DEFAULT
from rdrkit.agents.spec import RETENTIONS
from rdrkit.cli import main
from rdrkit.commands import teach
from rdrkit.errors import RdrValueError
from rdrkit.tui import trainer_factory
from rdrkit.tui.recording import FORMAT, Recorder, read_recording

from .helpers import MC, make_app, new_kb_file, steps, sync, until


def test_the_cli_offers_every_retention_of_the_engine():
    assert sorted(teach.RETENTIONS) == sorted(RETENTIONS)


@sync
async def test_the_session_trainer_and_its_baseline_keep_advice_with_the_session_default(tmp_path):
    made = []

    def factory(*a, **kw):
        made.append(trainer_factory.make_trainer(*a, **kw))
        return made[-1]

    app = make_app(new_kb_file(tmp_path), trainer_factory=factory, baseline=True)
    assert app.retention == DEFAULT
    async with app.run_test(size=(250, 32)) as pilot:  # wide enough for the title's long tmp path
        await steps(app, pilot, 1)
        await until(pilot, lambda: len(made) == 1)
        assert f"retention {DEFAULT}" in app._title_text().plain  # shown where there is room
        assert app.baseline.config["retention"] == DEFAULT  # the baseline's own process, same retention
        await pilot.press("q")
    assert [t.knobs.retention for t in made] == [DEFAULT]


def test_make_trainer_defaults_to_the_session_retention_and_takes_ppr(tmp_path):
    from rdrkit.tui.session import new_kb

    assert trainer_factory.make_trainer(
        MC, agent="rdr", advisor=None, seed=0, kb=new_kb(MC)
    ).knobs.retention == (DEFAULT)
    t = trainer_factory.make_trainer(MC, agent="rdr", advisor=None, seed=0, kb=new_kb(MC), retention="ppr")
    assert t.knobs.retention == "ppr"
    with pytest.raises(RdrValueError, match="unknown retention"):
        trainer_factory.make_trainer(MC, agent="rdr", advisor=None, seed=0, kb=new_kb(MC), retention="x")


class _Conn:
    """The child's end of the pipe: records what it is sent, hands it the controls given."""

    def __init__(self) -> None:
        self.sent: list = []
        self.controls: queue.Queue = queue.Queue()

    def send(self, obj) -> None:
        self.sent.append(obj)

    def recv(self):
        return self.controls.get(timeout=10)


@pytest.mark.parametrize("retention", [None, "ppr"])
def test_the_training_process_builds_its_trainers_with_the_sessions_retention(
    tmp_path, monkeypatch, retention
):
    from rdrkit.tui.trainer_process import _child_main

    kw = {} if retention is None else {"retention": retention}
    app = make_app(new_kb_file(tmp_path), process=True, **kw)
    config = {**app._process_config(), "running": False, "speed": None}
    assert config["retention"] == (retention or DEFAULT)
    made = []
    real = trainer_factory.make_trainer

    def spy(*a, **k):
        made.append(real(*a, **k))
        return made[-1]

    monkeypatch.setattr(trainer_factory, "make_trainer", spy)
    conn = _Conn()
    child = threading.Thread(target=_child_main, args=(conn, config), daemon=True)
    child.start()
    for _ in range(500):
        if len(made) == 1:
            break
        threading.Event().wait(0.02)
    conn.controls.put(("stop", None))
    child.join(10)
    assert not child.is_alive()
    assert [t.knobs.retention for t in made] == [retention or DEFAULT]
    assert not [m for m in conn.sent if m[0] == "error"]


def _fake_app(monkeypatch):
    """teach.run up to the TeachApp it builds (no terminal needed): its keyword arguments."""
    import rdrkit.tui.app

    seen: dict = {}

    class FakeApp:
        def __init__(self, session, env, **kw):
            seen.update(kw)

        def run(self):
            return 0

    monkeypatch.setattr(teach, "_no_terminal", lambda: None)
    monkeypatch.setattr(rdrkit.tui.app, "TeachApp", FakeApp)
    return seen


@pytest.mark.parametrize(("flag", "expected"), [([], DEFAULT), (["--retention", "ppr"], "ppr")])
def test_the_retention_flag_reaches_the_app(tmp_path, monkeypatch, flag, expected):
    seen = _fake_app(monkeypatch)
    path = new_kb_file(tmp_path)
    assert main(["teach", str(path), *flag]) == 0
    assert seen["retention"] == expected


def test_an_unknown_retention_is_a_usage_error(tmp_path, capsys):
    assert main(["teach", str(new_kb_file(tmp_path)), "--retention", "forever"]) == 2
    assert "argument --retention: invalid choice" in capsys.readouterr().err


def test_a_recording_stores_its_retention_and_a_replay_uses_it(tmp_path, monkeypatch):
    seen = _fake_app(monkeypatch)
    path = new_kb_file(tmp_path)
    record = tmp_path / "rec.jsonl"
    other = next(r for r in ("q-init", "per-visit") if r != DEFAULT)  # not what a replay defaults to
    assert main(["teach", str(path), "--retention", other, "--record", str(record)]) == 0
    assert json.loads(record.read_text().splitlines()[0])["retention"] == other
    assert seen["retention"] == other
    assert read_recording(record).retention == other

    seen.clear()
    replayed = tmp_path / "replay.rdr"
    assert main(["teach", str(replayed), "--replay", str(record)]) == 0
    assert seen["retention"] == other  # not the default
    assert main(["teach", str(replayed), "--replay", str(record), "--retention", "ppr"]) == 2


def test_a_recording_without_a_retention_replays_with_ppr(tmp_path):
    record = tmp_path / "old.jsonl"
    record.write_text(json.dumps({"format": FORMAT, "env": MC, "agent": "rdr", "seed": 0, "kb": ""}) + "\n")
    assert read_recording(record).retention == "ppr"
    record.write_text(json.dumps({"format": FORMAT, "env": MC, "retention": "forever", "kb": ""}) + "\n")
    with pytest.raises(RdrValueError, match="unknown retention"):
        read_recording(record)


def test_the_recorder_writes_the_retention_it_is_given(tmp_path):
    r = Recorder(tmp_path / "r.jsonl", env=MC, agent="rdr", seed=0, kb_text="", retention="ppr")
    r.close()
    assert read_recording(tmp_path / "r.jsonl").retention == "ppr"


def test_the_training_process_relays_each_rules_trial_comparison(tmp_path):
    """Under "trial" retention the child's snapshots carry each rule's trial arms (read from
    its trainer as episodes end), as the UI's telemetry receives them (set_figures)."""
    from pathlib import Path

    from rdrkit.syntax import parse_file
    from rdrkit.tui.trainer_process import _child_main

    app = make_app(new_kb_file(tmp_path), process=True, retention="trial")
    kb = parse_file(Path(__file__).parents[2] / "knowledge_bases" / "mc_full.rdr")
    config = {**app._process_config(), "running": True, "speed": None, "kb": kb}
    conn = _Conn()
    child = threading.Thread(target=_child_main, args=(conn, config), daemon=True)
    child.start()

    def trial_figures():
        for kind, value in reversed(list(conn.sent)):
            if kind == "snapshot":
                return {p: f for p, f in value[1].items() if f.trial_on_episodes}
        return {}

    for _ in range(1500):
        if trial_figures():
            break
        threading.Event().wait(0.02)
    conn.controls.put(("stop", None))
    child.join(10)
    assert not child.is_alive()
    assert not [m for m in conn.sent if m[0] == "error"]
    figures = trial_figures()
    assert figures, "no rule's trial arm reached the snapshots"
    for f in figures.values():
        assert f.trial_on is not None and f.trial_on <= 0.0  # a mean of Mountain Car returns
