"""Demonstration mode (a simulated user answers) and recording/replaying a session."""

from __future__ import annotations

import pytest

from rdrkit.agents.users import RuleUser
from rdrkit.errors import RdrkitError
from rdrkit.syntax import bundled_kb, format_condition, parse_file
from rdrkit.tui.recording import Recorder, read_recording
from rdrkit.tui.screens.step_in import StepInScreen

from .helpers import MC, commit_rule, make_app, new_kb_file, steps, sync, until


def _rules(path):
    return [
        (p, format_condition(n.condition), n.conclusion, dict(n.cornerstone or {}))
        for p, n in parse_file(path).nodes()
    ]


@sync
async def test_demo_user_rules_are_committed_with_its_provenance(tmp_path):
    path = new_kb_file(tmp_path)
    app = make_app(path, demo_user=RuleUser(bundled_kb("mc_full"), MC, "MC-FULL"), demo_speed=40)
    async with app.run_test(size=(100, 32)) as pilot:
        await steps(app, pilot, 1)
        # The simulated user's turn is played through the step-in screen, and commits.
        await until(pilot, lambda: isinstance(app.screen, StepInScreen) or len(app.session.kb) > 1)
        await until(pilot, lambda: len(app.session.kb) > 1 and not isinstance(app.screen, StepInScreen))
    kb = parse_file(path)
    added = [n for p, n in kb.nodes() if p]
    assert added, "the simulated user gave no rule in 30 steps"
    assert {n.provenance.by for n in added} == {"sim:MC-FULL"}
    assert {format_condition(n.condition) for n in added} <= {"velocity > 0", "velocity <= 0"}


@sync
async def test_a_recorded_session_replays_to_the_same_rules(tmp_path):
    first = new_kb_file(tmp_path)
    record = tmp_path / "session.jsonl"
    recorder = Recorder(record, env=MC, agent="rdr", seed=0, kb_text=first.read_text())
    app = make_app(first, recorder=recorder)
    async with app.run_test(size=(100, 32)) as pilot:
        await steps(app, pilot, 3)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")
        await steps(app, pilot, 2)
        await pilot.press("u")
        await steps(app, pilot, 2)
        await commit_rule(app, pilot, "GO LEFT", "position < 0")
        await steps(app, pilot, 2)
        await pilot.press("q")
    recording = read_recording(record)
    assert [e.kind for e in recording.events] == ["rule", "undo", "rule"]
    import json

    last = json.loads(record.read_text().splitlines()[-1])  # the per-rule telemetry, at the end
    assert last["kind"] == "telemetry"
    keys = {"path", "fired", "followed", "follow_gain", "mean_return_after", "mean_return_after_unfollowed"}
    assert keys | {"unfollowed_finished", "trial_gain", "q_margin"} <= set(last["rules"][0])

    second_dir = tmp_path / "replay"
    second_dir.mkdir()
    second = second_dir / "teach.rdr"
    second.write_text(recording.kb_text)
    app = make_app(second, replay=recording.events)
    async with app.run_test(size=(100, 32)) as pilot:
        await steps(app, pilot, 12)
        assert app.advisor.remaining == 0
    assert _rules(second) == _rules(first)
    assert len(_rules(second)) == 2


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b'{"format": "x"}\n\xff\n', "not UTF-8 text"),
        (b"[1, 2]\n", "not a teaching-session recording"),
        (None, "not a regular file"),  # /dev/zero: refused, never read to the end
    ],
)
def test_a_bad_replay_file_is_a_clear_error(tmp_path, content, message):
    path = tmp_path / "rec.jsonl"
    if content is None:
        path = "/dev/zero"
    else:
        path.write_bytes(content)
    with pytest.raises(RdrkitError, match=message):
        read_recording(path)
