"""Outputs never destroy inputs: --output onto an input, read-only targets, the writer's own temporaries."""

import os
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

from rdrkit.cli import main
from rdrkit.fileio import clean_stale_temporaries, write_atomic

KBS = Path(__file__).resolve().parents[1] / "knowledge_bases"
CASES = "position,velocity,expected\n-0.5,0.01,GO RIGHT\n-0.5,-0.01,GO LEFT\n"


def _files(tmp_path):
    kb = tmp_path / "kb.rdr"
    kb.write_bytes((KBS / "mc_full.rdr").read_bytes())
    cases = tmp_path / "c.csv"
    cases.write_text(CASES)
    return kb, cases


def _links(tmp_path, target, how):
    if how == "same":
        return target
    link = tmp_path / f"{how}-{target.name}"
    if how == "symlink":
        link.symlink_to(target)
    else:
        os.link(target, link)
    return link


@pytest.mark.parametrize("how", ["same", "symlink", "hardlink"])
@pytest.mark.parametrize("victim", ["kb", "cases"])
def test_test_refuses_an_output_that_is_one_of_its_inputs(tmp_path, capsys, how, victim):
    kb, cases = _files(tmp_path)
    target = kb if victim == "kb" else cases
    before = target.read_bytes()
    out = _links(tmp_path, target, how)
    assert main(["test", str(kb), str(cases), "--format", "junit", "--output", str(out)]) == 2
    err = capsys.readouterr().err
    assert "one of this command's inputs" in err and "Traceback" not in err
    assert target.read_bytes() == before


@pytest.mark.parametrize("how", ["same", "symlink", "hardlink"])
def test_fit_refuses_an_output_that_is_its_cases_or_its_expert(tmp_path, capsys, how):
    _, cases = _files(tmp_path)
    rules = tmp_path / "expert.rdr"
    rules.write_bytes((KBS / "mc_full.rdr").read_bytes())
    for target, extra in ((cases, []), (rules, ["--expert", f"rules:{rules}"])):
        before = target.read_bytes()
        out = _links(tmp_path, target, how)
        new = tmp_path / f"new-{how}-{target.name}.rdr"
        argv = ["fit", str(new), "--cases", str(cases), "--env", "rdrkit/MountainCar-v0", "-o", str(out)]
        assert main(argv + extra) == 2
        assert "one of this command's inputs" in capsys.readouterr().err
        assert target.read_bytes() == before
        if how != "same":
            out.unlink()


@pytest.mark.parametrize("how", ["same", "symlink", "hardlink"])
def test_fit_refuses_an_output_that_is_its_own_kb(tmp_path, capsys, how):
    # --output promises to leave KB unchanged; fitting KB in place is fit without --output.
    kb = tmp_path / "kb.rdr"
    kb.write_text("@env rdrkit/MountainCar-v0\nIF TRUE: GO RIGHT\n")
    cases = tmp_path / "c.csv"
    cases.write_text(CASES)
    before = kb.read_bytes()
    out = _links(tmp_path, kb, how)
    assert main(["fit", str(kb), "--cases", str(cases), "-o", str(out)]) == 2
    assert "one of this command's inputs" in capsys.readouterr().err
    assert kb.read_bytes() == before
    assert main(["fit", str(kb), "--cases", str(cases)]) == 0  # the in-place write
    assert "GO LEFT" in kb.read_text()


def test_a_read_only_file_is_a_refused_write(tmp_path):
    p = tmp_path / "kb.rdr"
    p.write_text("IF TRUE: A\n")
    p.chmod(0o444)
    with pytest.raises(PermissionError, match="read-only") as info:
        write_atomic(p, "IF TRUE: B\n")
    assert info.value.filename == str(p)
    assert p.read_text() == "IF TRUE: A\n" and stat.S_IMODE(p.stat().st_mode) == 0o444
    assert list(tmp_path.iterdir()) == [p]  # no temporary file left


def test_fmt_and_the_teaching_sessions_save_refuse_a_read_only_kb(tmp_path, capsys):
    from rdrkit.tui.session import SaveError, TeachSession

    p = tmp_path / "kb.rdr"
    p.write_text("@env rdrkit/MountainCar-v0\nIF  TRUE :  GO RIGHT\n")
    p.chmod(0o444)
    assert main(["fmt", str(p)]) == 2
    assert "read-only" in capsys.readouterr().err
    session = TeachSession.open(p, user="t")
    with pytest.raises(SaveError, match="read-only"):
        session.save()
    assert p.read_text() == "@env rdrkit/MountainCar-v0\nIF  TRUE :  GO RIGHT\n"


def test_the_cleaner_removes_only_its_own_pattern(tmp_path):
    target = tmp_path / "kb.rdr"
    target.write_text("IF TRUE: A\n")
    theirs = [tmp_path / ".kb.rdr.notes.tmp", tmp_path / ".kb.rdr.1.tmp", tmp_path / ".kb.rdr.x.abcdef01.tmp"]
    for f in theirs:
        f.write_text("an editor's or another tool's file")
    dead = tmp_path / ".kb.rdr.999999999.abcdef01.tmp"  # our pattern, no live lock
    dead.write_text("half")
    old = time.time() - 60
    for f in [*theirs, dead]:
        os.utime(f, (old, old))
    assert clean_stale_temporaries(target) == 1
    assert not dead.exists() and all(f.exists() for f in theirs)


_KILLED = """
import sys
from pathlib import Path
from rdrkit.experiments.store import write_atomic_bytes
data = b"x" * 20_000_000
while True:
    write_atomic_bytes(Path(sys.argv[1]), data)
"""


def test_a_resume_removes_the_chunk_temporaries_a_killed_run_left(tmp_path):
    import signal

    from rdrkit.experiments.config import load_config
    from rdrkit.experiments.store import ResultStore

    config = tmp_path / "c.toml"
    config.write_text('[experiments.A]\nagent = "q"\nenv = "rdrkit/MountainCar-v0"\nruns = 2\nepisodes = 2\n')
    specs = load_config(config).specs
    store = ResultStore(tmp_path / "out", tuple(specs))
    store.prepare()
    chunk = store.chunk_path(specs[0].name, (0, 4))
    chunk.parent.mkdir(parents=True)
    proc = subprocess.Popen([sys.executable, "-c", _KILLED, str(chunk)])
    deadline = time.monotonic() + 20
    while not list(chunk.parent.glob(".*.tmp")) and time.monotonic() < deadline:
        time.sleep(0.005)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    left = list(chunk.parent.glob(".*.tmp"))
    assert left  # the kill did leave a half-written chunk
    os.utime(left[0], (time.time() - 60,) * 2)
    ResultStore(tmp_path / "out", tuple(specs)).prepare()  # the resume claims the directory again
    assert list(chunk.parent.glob(".*.tmp")) == []


def test_a_full_disk_names_the_file(tmp_path, monkeypatch, capsys):
    import errno

    p = tmp_path / "kb.rdr"
    p.write_text("IF  TRUE :  A\n")

    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "fsync", full)
    with pytest.raises(OSError, match="No space") as info:
        write_atomic(p, "IF TRUE: A\n")
    assert info.value.filename == str(p)  # so every command's message names it
    assert main(["fmt", str(p)]) == 2
    err = capsys.readouterr().err
    assert str(p) in err and "No space left on device" in err
    assert p.read_text() == "IF  TRUE :  A\n" and list(tmp_path.iterdir()) == [p]
