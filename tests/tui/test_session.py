"""The KB file under a teaching session: saved per rule, undo, outside edits, no overwrite."""

from __future__ import annotations

import pytest

from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MC
from rdrkit.kb import Case
from rdrkit.syntax import parse_condition, parse_file
from rdrkit.tui.session import OutsideEditError, TeachSession

CASE = Case.of(position=-0.5, velocity=0.01)


def test_create_writes_header_and_root_and_refuses_an_existing_file(tmp_path):
    path = tmp_path / "new.rdr"
    session = TeachSession.create(path, MC, user="ann")
    kb = parse_file(path)
    assert kb.header.env == MC and kb.root.conclusion == "EXPLORE"
    assert session.kb == kb and not session.dirty
    with pytest.raises(OutsideEditError):
        TeachSession.create(path, MC)


def test_each_rule_is_saved_with_provenance_and_undo_saves_too(tmp_path):
    path = tmp_path / "kb.rdr"
    session = TeachSession.create(path, MC, user="ann")
    ins = session.add_rule(CASE, parse_condition("velocity > 0"), "GO RIGHT", episode=2, step=40)
    node = parse_file(path).node_at(ins.path)
    assert node.conclusion == "GO RIGHT" and dict(node.cornerstone) == dict(CASE)
    assert (node.provenance.by, node.provenance.episode, node.provenance.step) == ("user:ann", 2, 40)
    assert session.line_of(ins.path) == node.line
    session.undo()
    assert len(parse_file(path)) == 1 and not session.can_undo


def test_an_outside_edit_is_never_overwritten(tmp_path):
    path = tmp_path / "kb.rdr"
    session = TeachSession.create(path, MC)
    path.write_text(path.read_text() + "# someone else\n")
    assert session.changed_on_disk()
    with pytest.raises(OutsideEditError):
        session.add_rule(CASE, parse_condition("velocity > 0"), "GO RIGHT")
    assert path.read_text().endswith("# someone else\n")
    assert session.dirty and len(session.kb) == 2  # the rule is kept in the session
    copy = session.save_copy()
    assert len(parse_file(copy)) == 2
    session.reload()
    assert len(session.kb) == 1 and not session.dirty


def test_a_touch_without_change_is_not_an_outside_edit(tmp_path):
    import os

    path = tmp_path / "kb.rdr"
    session = TeachSession.create(path, MC)
    st = path.stat()
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 5_000_000_000))
    assert not session.changed_on_disk()


def test_two_rules_added_in_the_same_instant_keep_their_own_anchors(tmp_path, monkeypatch):
    from datetime import UTC, datetime

    import rdrkit.tui.session as session_module

    class Stopped(datetime):
        """A clock that never moves: every rule is added at the same instant."""

        @classmethod
        def now(cls, tz=None):
            return datetime(2026, 12, 22, 8, 0, 0, 500000, tzinfo=UTC)

    monkeypatch.setattr(session_module, "datetime", Stopped)
    path = tmp_path / "kb.rdr"
    session = TeachSession.create(path, MC, user="ann")
    first = session.add_rule(CASE, parse_condition("velocity > 0"), "GO RIGHT", episode=2, step=40)
    anchor = session.anchor_of(first.path)
    session.undo()  # gone, and its stamp is not given again: the log still says it is gone
    second = session.add_rule(CASE, parse_condition("position < 0"), "GO LEFT", episode=2, step=40)
    third = session.add_rule(
        Case.of(position=-0.5, velocity=0.02),
        parse_condition("velocity > 0.015"),
        "DO NOTHING",
        episode=2,
        step=40,
    )
    anchors = {anchor, session.anchor_of(second.path), session.anchor_of(third.path)}
    assert len(anchors) == 3 and session.line_of_rule(anchor) is None
    assert session.line_of_rule(session.anchor_of(third.path)) == session.line_of(third.path)
    assert session.line_of_rule(session.anchor_of(second.path)) == session.line_of(second.path)
    stamps = [n.provenance.at for _, n in parse_file(path).nodes() if n.provenance.by == "user:ann"]
    assert sorted(stamps) == ["2026-12-22T08:00:00.502Z", "2026-12-22T08:00:00.503Z"]  # so does the file
