"""Every read goes through the bounded regular-file check: a FIFO never hangs a command or reads as empty."""

import contextlib
import io
import os
import signal
from pathlib import Path

import pytest

from rdrkit.cli import main
from rdrkit.fileio import InputRefused, read_bytes

KBS = Path(__file__).resolve().parents[1] / "knowledge_bases"


class Hung(Exception):
    pass


@contextlib.contextmanager
def deadline(seconds=10):
    """Turn a hang (a blocking open of a FIFO nobody writes) into a failure."""

    def alarm(signum, frame):
        raise Hung(f"still blocked after {seconds} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def _experiment(tmp_path, out, monkeypatch):
    from rdrkit.experiments import run_experiments
    from rdrkit.experiments.progress import PlainProgress
    from tests.experiments.conftest import FAKE_ENGINE, tiny_specs

    monkeypatch.setenv("RDRKIT_FAKE_ENGINE_LOG", str(tmp_path / "engine.log"))

    return run_experiments(
        tiny_specs(runs=2, episodes=2, names=("UQL",)),
        out,
        engine=FAKE_ENGINE,
        progress=PlainProgress(io.StringIO()),
        jobs=1,
        chunk_runs=2,
    )


def test_a_fifo_manifest_is_refused_not_waited_for(tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    out.mkdir()
    os.mkfifo(out / "manifest.json")
    with deadline(), pytest.raises(InputRefused, match="not a regular file"):
        _experiment(tmp_path, out, monkeypatch)


def test_a_fifo_chunk_is_not_read_and_is_recomputed(tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    _experiment(tmp_path, out, monkeypatch)
    chunk = next((out / "runs" / "UQL").glob("runs-*.npz"))
    chunk.unlink()
    os.mkfifo(chunk)
    with deadline():
        _experiment(tmp_path, out, monkeypatch)
    assert chunk.is_file()  # recomputed and written over the FIFO, never read from it


def test_a_fifo_sweep_manifest_is_refused_on_the_command_line(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    os.mkfifo(out / "sweep-manifest.json")
    config = tmp_path / "s.toml"
    config.write_text('[sweep]\nexperiments = ["UQL"]\nruns = 1\nepisodes = 1\n')
    with deadline():
        code = main(["sweep", str(config), "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and "not a regular file" in err and "internal error" not in err


def test_diff_refuses_a_named_fifo_instead_of_reading_an_empty_kb(tmp_path, capsys):
    fifo = tmp_path / "new.rdr"
    os.mkfifo(fifo)
    with deadline():
        code = main(["diff", str(KBS / "mc_full.rdr"), str(fifo)])
    out, err = capsys.readouterr()
    assert code == 2 and "not a regular file" in err and "classified differently" not in out


def test_diff_still_reads_a_process_substitution(tmp_path, capsys):
    r, w = os.pipe()
    os.write(w, (KBS / "mc_full.rdr").read_bytes())
    os.close(w)
    try:
        assert main(["diff", str(KBS / "mc_full.rdr"), f"/dev/fd/{r}"]) == 0
    finally:
        os.close(r)
    assert "equivalent" in capsys.readouterr().out


def test_git_mode_reads_through_the_same_check(tmp_path, capsys):
    fifo = tmp_path / "old.rdr"
    os.mkfifo(fifo)
    new = str(KBS / "mc_full.rdr")
    with deadline():
        code = main(["diff", "--git", "kb.rdr", str(fifo), "0" * 40, "100644", new, "0" * 40, "100644"])
    assert code == 0  # git's driver always exits 0; the FIFO is not read
    assert "semantic diff: not computed" in capsys.readouterr().out
    with pytest.raises(InputRefused):
        read_bytes(fifo, pipes=True)  # a named FIFO is never a shell's pipe
