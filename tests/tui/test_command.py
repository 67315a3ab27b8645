"""``rdrkit teach`` refusals that happen before the UI starts: clear messages, exit 2 or 1."""

from __future__ import annotations

from rdrkit.cli import main


def test_missing_kb_without_a_terminal_is_not_created(tmp_path, capsys):
    path = tmp_path / "new.rdr"
    assert main(["teach", str(path), "--env", "rdrkit/MountainCar-v0"]) == 2
    assert "does not exist" in capsys.readouterr().err and not path.exists()


def test_missing_kb_needs_an_env(tmp_path, capsys):
    assert main(["teach", str(tmp_path / "new.rdr")]) == 2
    assert "--env" in capsys.readouterr().err


def test_unknown_env_is_refused_with_a_suggestion(tmp_path, capsys):
    assert main(["teach", str(tmp_path / "x.rdr"), "--env", "rdrkit/MountainCar-v1", "--new"]) == 2
    assert "MountainCar-v0" in capsys.readouterr().err


def test_a_kb_for_another_env_is_refused(tmp_path, capsys):
    from rdrkit.tui.session import TeachSession

    path = tmp_path / "mc.rdr"
    TeachSession.create(path, "rdrkit/MountainCar-v0")
    assert main(["teach", str(path), "--env", "rdrkit/SelfDrivingCar-v0"]) == 2
    assert "not rdrkit/SelfDrivingCar-v0" in capsys.readouterr().err


def test_a_kb_with_a_syntax_error_is_located(tmp_path, capsys):
    path = tmp_path / "bad.rdr"
    path.write_text("IF velocity >> 0 : GO LEFT\n")
    assert main(["teach", str(path), "--env", "rdrkit/MountainCar-v0"]) == 1
    err = capsys.readouterr().err
    assert f"{path}:1:14: error: " in err and "Traceback" not in err  # FILE:LINE:COL: error:, as check


def test_an_existing_recording_is_not_overwritten(tmp_path, capsys):
    from rdrkit.tui.session import TeachSession

    path = tmp_path / "mc.rdr"
    TeachSession.create(path, "rdrkit/MountainCar-v0")
    record = tmp_path / "rec.jsonl"
    record.write_text("keep me\n")
    assert main(["teach", str(path), "--record", str(record)]) == 2
    assert record.read_text() == "keep me\n"


def test_a_damaged_recording_is_refused(tmp_path, capsys):
    record = tmp_path / "rec.jsonl"
    record.write_text("{not json\n")
    assert main(["teach", str(tmp_path / "kb.rdr"), "--replay", str(record)]) == 2
    assert "damaged recording" in capsys.readouterr().err
