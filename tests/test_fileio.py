"""rdrkit.fileio: bounded reads of regular files; atomic writes that keep owner and mode."""

import os
import signal
import stat
import subprocess
import sys
import time

import pytest

from rdrkit.cli import main
from rdrkit.fileio import InputRefused, clean_stale_temporaries, read_bytes, write_atomic

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_devices_fifos_and_folders_are_refused(tmp_path):
    with pytest.raises(InputRefused, match="not a regular file"):
        read_bytes("/dev/zero")
    fifo = tmp_path / "pipe.rdr"
    os.mkfifo(fifo)
    with pytest.raises(InputRefused, match="not a regular file"):
        read_bytes(fifo)  # returns at once: opening does not wait for a writer
    with pytest.raises(InputRefused, match="a folder"):
        read_bytes(tmp_path)


@pytest.mark.parametrize("command", ["check", "fmt", "lint", "show"])
def test_commands_refuse_dev_zero_with_one_clear_error(command, capsys):
    assert main([command, "/dev/zero"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("rdrkit: error: /dev/zero: not a regular file") and "Traceback" not in err


def test_the_size_limit_is_configurable(tmp_path, monkeypatch, capsys):
    p = tmp_path / "big.rdr"
    p.write_text("IF 1==1: A\n" + "# padding\n" * 200)
    monkeypatch.setenv("RDRKIT_MAX_INPUT_BYTES", "1k")
    with pytest.raises(InputRefused, match="larger than the input limit of 1024 bytes"):
        read_bytes(p)
    assert main(["check", str(p)]) == 2
    assert "RDRKIT_MAX_INPUT_BYTES" in capsys.readouterr().err
    monkeypatch.setenv("RDRKIT_MAX_INPUT_BYTES", "0")
    assert read_bytes(p).startswith(b"IF")
    monkeypatch.setenv("RDRKIT_MAX_INPUT_BYTES", "lots")
    assert main(["check", str(p)]) == 2
    assert "is not a size" in capsys.readouterr().err


@pytest.mark.skipif(os.geteuid() != 0, reason="giving a file to nobody needs root")
def test_a_rewrite_keeps_owner_group_and_mode_but_not_setuid(tmp_path):
    p = tmp_path / "kb.rdr"
    p.write_text("IF 1==1 : A\n")
    os.chown(p, 65534, 65534)
    os.chmod(p, 0o6640)
    assert main(["fmt", str(p)]) == 0
    st = p.stat()
    assert (st.st_uid, st.st_gid) == (65534, 65534)
    assert stat.S_IMODE(st.st_mode) == 0o640  # setuid and setgid dropped, the rest kept
    assert p.read_text() == "IF 1 == 1: A\n"


def test_a_symlink_is_followed_and_kept(tmp_path):
    real = tmp_path / "real.rdr"
    real.write_text("IF 1==1 : A\n")
    link = tmp_path / "link.rdr"
    link.symlink_to(real)
    write_atomic(link, "IF 1 == 1: A\n")
    assert link.is_symlink() and real.read_text() == "IF 1 == 1: A\n"


_WRITER = """
import sys
from rdrkit.fileio import write_atomic
data = "# x\\n" * 2_000_000
while True:
    write_atomic(sys.argv[1], data)
"""


@pytest.mark.parametrize("n", [6, pytest.param(60, marks=pytest.mark.slow)])
def test_killed_writers_leave_nothing_a_later_run_does_not_clean(tmp_path, n):
    target = tmp_path / "kb.rdr"
    target.write_text("IF 1==1 : A\n")
    kills = 0
    for _ in range(n):
        proc = subprocess.Popen([sys.executable, "-c", _WRITER, str(target)], cwd=ROOT)
        deadline = time.monotonic() + 20
        while not list(tmp_path.glob(".kb.rdr.*.tmp")) and time.monotonic() < deadline:
            time.sleep(0.005)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        kills += 1
    assert kills == n and list(tmp_path.glob(".kb.rdr.*.tmp"))  # the kills did leave files
    write_atomic(target, "IF 1 == 1: A\n")  # a later run cleans what the dead writers left
    assert list(tmp_path.glob(".kb.rdr.*.tmp")) == []
    assert target.read_text() == "IF 1 == 1: A\n"


def test_a_live_writers_temporary_file_is_left_alone(tmp_path):
    import fcntl

    target = tmp_path / "kb.rdr"
    busy = tmp_path / ".kb.rdr.1.abcdef01.tmp"
    busy.write_text("half")
    with open(busy) as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        assert clean_stale_temporaries(target) == 0 and busy.exists()
    assert clean_stale_temporaries(target) == 1 and not busy.exists()
