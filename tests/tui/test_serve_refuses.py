"""``rdrkit teach KB --serve`` refuses what the session would refuse, before serving anything.

The session runs in a process of the server's, so its errors reached no one: a page opened
on a file that does not parse, a folder, or a recording file that exists stayed blank.
"""

from __future__ import annotations

import pytest

pytest.importorskip("textual_serve")

from rdrkit.cli import main
from rdrkit.tui import serve_attach


@pytest.fixture(autouse=True)
def no_serving(monkeypatch):
    def served(self):
        raise AssertionError("the server started")

    monkeypatch.setattr(serve_attach.AttachingServer, "serve", served)


def test_a_file_that_does_not_parse_gets_its_located_error(tmp_path, capsys):
    kb = tmp_path / "bad.rdr"
    kb.write_text("@conclusion A\nIF x >> 1: A\n")
    assert main(["teach", str(kb), "--serve"]) == 1
    err = capsys.readouterr().err
    assert f"{kb}:2:" in err and "error" in err


def test_a_folder_is_refused(tmp_path, capsys):
    assert main(["teach", str(tmp_path), "--serve"]) == 2
    assert "a folder" in capsys.readouterr().err


def test_a_recording_file_that_exists_is_refused(tmp_path, capsys):
    kb = tmp_path / "kb.rdr"
    kb.write_text("@conclusion A\nIF 1 == 1: A\n")
    (tmp_path / "rec.jsonl").write_text("")
    assert main(["teach", str(kb), "--serve", "--record", str(tmp_path / "rec.jsonl")]) == 2
    assert "exists; give a new file name" in capsys.readouterr().err
    assert (tmp_path / "rec.jsonl").read_text() == ""
