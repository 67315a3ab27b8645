"""``rdrkit sweep``: configs checked and located, settings, determinism, resume, containment, Dask."""

from __future__ import annotations

import io
import json

import pytest

from rdrkit.cli import main
from rdrkit.experiments import ConfigError
from rdrkit.experiments.progress import PlainProgress
from rdrkit.experiments.store import ManifestError
from rdrkit.experiments.sweep import run_sweep
from rdrkit.experiments.sweep_config import parse_sweep
from tests.experiments.conftest import FAKE_ENGINE, calls

SMALL = """
[sweep]
experiments = ["UQL", "PI-R", "PI-R-NOPPR", "MCRDR-HALF"]
runs = 4
episodes = 5
design = "one-at-a-time"

[axes]
ppr_schedule = ["multiplicative", "linear"]
user_reading = ["intended", "typeset"]
ppr_decay = [0.05, 0.1]
"""


def sweep(text: str, out, **kw):
    kw.setdefault("jobs", 1)
    kw.setdefault("figures", False)
    kw.setdefault("chunk_runs", 2)
    return run_sweep(parse_sweep(text), out, engine=FAKE_ENGINE, progress=PlainProgress(io.StringIO()), **kw)


def test_one_at_a_time_settings_change_one_axis_from_the_base():
    config = parse_sweep(SMALL)
    assert [s.name for s in config.settings] == [
        "base",
        "ppr_schedule=linear",
        "user_reading=typeset",
        "ppr_decay=0.1",
    ]
    typeset = {s.name: s.user for s in config.settings[2].specs}
    assert typeset["MCRDR-HALF"] == "rules:typeset/mc_half" and typeset["PI-R"] == "informative-realistic"
    assert all(s.runs == 4 and s.episodes == 5 for s in config.settings[0].specs)
    product = parse_sweep(SMALL.replace('design = "one-at-a-time"', ""))
    assert len(product.settings) == 8 and product.settings[0].name.startswith("ppr_schedule=multiplicative,")
    assert len({s.directory for s in product.settings}) == 8


def test_named_settings_and_the_new_readings_change_only_what_they_can():
    text = SMALL.replace('design = "one-at-a-time"', 'design = "one-at-a-time"\nalso = ["paper-literal"]')
    text += 'wrong_accumulates = [false, true]\nunavailable = ["asked-again", "lost"]\nbins = ["equal", "offset"]\n'
    config = parse_sweep(text)
    by_name = {s.name: {spec.name: spec for spec in s.specs} for s in config.settings}
    literal = by_name["paper-literal"]["PI-R"]
    assert (literal.goal_reward, literal.mc_start, literal.goal_position) == (0.0, "paper", "paper")
    assert config.settings[-1].params["ppr_decay"] == 0.05  # the rest is the base
    accumulates = by_name["wrong_accumulates=true"]
    assert accumulates["PI-R-NOPPR"].user == "informative-realistic+accumulate"
    assert accumulates["UQL"].user is None and accumulates["MCRDR-HALF"].user == "rules:mc_half"
    lost = by_name["unavailable=lost"]
    assert lost["PI-R"].unavailable == "lost" and lost["UQL"].unavailable == "asked-again"
    assert by_name["bins=offset"]["UQL"].bins == "offset"
    with pytest.raises(ConfigError, match="'also' must be an array of named settings: paper-literal"):
        parse_sweep(text.replace('"paper-literal"', '"paper-literl"'))


@pytest.mark.parametrize(
    ("text", "where", "message"),
    [
        ("[axes]\nppr_decy = [0.1]\n", ":2:1", "did you mean 'ppr_decay'"),
        ("[axes]\nuser_reading = ['typset']\n", ":2:1", "'intended' or 'typeset'"),
        ("[axes]\nepisodes = ['many']\n", ":2:1", "must be an integer"),
        ("[axes]\nq_init = [0.0, inf]\n", ":2:1", "must be a finite number, found a number inf"),
        ('[sweep]\nexperiments = ["PI-RR"]\n', ":2:1", "did you mean 'PI-R'"),
        ("[sweep]\nrun = 3\n", ":2:1", "did you mean 'runs'"),
        ("[axes]\nppr_schedule = ['linear', 'cubic']\n", ":1:1", "ppr_schedule must be"),
        ("", ":1:1", "the sweep config is empty"),
        ("# nothing but a comment\n", ":1:1", "the sweep config is empty"),
        ("[axes]\n", ":1:1", "[axes] has no axis"),
        ("[axes]\nepisodes = [0, 10]\n", ":2:1", "'episodes' must be >= 1 and <= 100000, found 0"),
        ("[sweep]\nruns = 100000\n", ":2:1", "'runs' must be >= 1 and <= 99999"),
        ("[sweep]\nruns = 5000\n[axes]\nepisodes = [10, 5000]\n", ":3:1", "5000 runs x 5000 episodes"),
    ],
)
def test_config_mistakes_are_located(text, where, message):
    with pytest.raises(ConfigError) as caught:
        parse_sweep(text, source="s.toml")
    assert any(str(loc).endswith(where) and message in m for loc, m in caught.value.problems), caught.value


@pytest.mark.slow
def test_sweep_json_is_deterministic_resumes_and_holds_no_times(tmp_path, engine_log):
    a = sweep(SMALL, tmp_path / "a", figures=True)
    first = (tmp_path / "a" / "sweep.json").read_bytes()
    # 9 distinct experiments (an axis leaves alone what it cannot change) x 2 chunks
    assert len(calls(engine_log)) == 9 * 2
    document = json.loads(first)
    assert [s["name"] for s in document["settings"]] == [s.name for s in parse_sweep(SMALL).settings]
    assert {"claims", "params", "experiments", "claims_hold"} <= document["settings"][0].keys()
    claims = [c for setting in document["settings"] for c in setting["claims"]]
    assert claims and all({"estimate", "ci95", "p_value", "p_holm", "verdict"} <= c.keys() for c in claims)
    assert "seconds" not in first.decode() and str(tmp_path) not in first.decode()
    assert (tmp_path / "a" / "figures" / "claims.png").stat().st_size > 0
    assert len(list((tmp_path / "a" / "figures").glob("curves-*.png"))) == 4
    again = sweep(SMALL, tmp_path / "a")
    assert again.computed_runs == 0 and again.reused_runs == a.computed_runs
    assert len(calls(engine_log)) == 18
    sweep(SMALL, tmp_path / "b", jobs=2, chunk_runs=1)
    assert (tmp_path / "b" / "sweep.json").read_bytes() == first
    timings = json.loads((tmp_path / "a" / "timings.json").read_text())
    assert timings["reused_runs"] == a.computed_runs and "wall_seconds" in timings


@pytest.mark.slow
def test_a_changed_config_is_refused_without_force_and_stale_settings_go_with_it(tmp_path, engine_log):
    sweep(SMALL, tmp_path / "out")
    changed = SMALL.replace("[0.05, 0.1]", "[0.05, 0.2]")
    with pytest.raises(Exception, match="--force"):
        sweep(changed, tmp_path / "out")
    sweep(changed, tmp_path / "out", force=True)
    assert len(list((tmp_path / "out" / "settings").iterdir())) == 4


def test_a_hostile_sweep_manifest_is_a_located_error_and_nothing_is_deleted(tmp_path, engine_log):
    victim = tmp_path / "victim"
    victim.mkdir()
    (victim / "data.txt").write_text("precious")
    out = tmp_path / "x" / "out"
    sweep(SMALL, out)
    manifest = json.loads((out / "sweep-manifest.json").read_text())
    manifest["settings"]["../../victim"] = "evil"
    (out / "sweep-manifest.json").write_text(json.dumps(manifest, indent=1))
    with pytest.raises(ManifestError, match=r"sweep-manifest\.json:"):
        sweep(SMALL, out, force=True)
    assert (victim / "data.txt").read_text() == "precious"


def test_the_command_reports_each_setting_and_locates_config_errors(tmp_path, capsys):
    config = tmp_path / "s.toml"
    config.write_text("[axes]\nq_inti = [0.0]\n")
    assert main(["sweep", str(config), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{config}:2:1: error: unknown axis 'q_inti'")
    assert main(["sweep", str(config), "--out", str(tmp_path / "o"), "--scheduler", "localhost:1"]) == 2


TINY = """
[sweep]
experiments = ["UQL", "PI-R"]
runs = 2
episodes = 3
[axes]
ppr_decay = [0.05, 0.1]
"""


def test_dask_gives_the_same_bytes_as_the_local_pool_and_a_rerun_computes_nothing(tmp_path, engine_log):
    distributed = pytest.importorskip("distributed")
    sweep(TINY, tmp_path / "local")
    # UQL does not retain advice: the ppr_decay axis leaves it alone, and its runs are shared
    assert len(calls(engine_log)) == 3 and sweep(TINY, tmp_path / "local").computed_runs == 0
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=False,
        protocol="tcp://",
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        sweep(TINY, tmp_path / "dask", scheduler=cluster.scheduler_address)
    assert (tmp_path / "dask" / "sweep.json").read_bytes() == (tmp_path / "local" / "sweep.json").read_bytes()
    timings = json.loads((tmp_path / "dask" / "timings.json").read_text())
    assert timings["scheduler"].startswith("tcp://127.0.0.1:") and timings["tasks"] == 1


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def dask_cluster(tmp_path):
    """A real ``dask scheduler`` and two ``dask worker`` processes on 127.0.0.1 (free ports)."""
    import os
    import shutil
    import subprocess
    import sys
    import time
    from pathlib import Path

    pytest.importorskip("distributed")
    dask = shutil.which("dask", path=str(Path(sys.executable).parent)) or shutil.which("dask")
    if dask is None:
        pytest.skip("the dask command is not installed")
    root = Path(__file__).resolve().parents[2]
    env = {**os.environ, "PYTHONPATH": f"{root}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    logs = tmp_path / "dask-logs"
    logs.mkdir()
    quiet = {"stdout": subprocess.DEVNULL, "cwd": root, "env": env}
    procs = [
        subprocess.Popen(
            [dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
            stderr=open(logs / "scheduler.log", "w"),  # noqa: SIM115
            **quiet,
        )
    ]
    workers = []
    for i in range(2):
        workers.append(
            subprocess.Popen(
                [
                    dask,
                    "worker",
                    address,
                    "--nthreads",
                    "1",
                    "--no-nanny",
                    "--no-dashboard",
                    "--host",
                    "127.0.0.1",
                ],
                stderr=open(logs / f"worker-{i}.log", "w"),  # noqa: SIM115
                **quiet,
            )
        )
    procs += workers
    from distributed import Client

    deadline = time.monotonic() + 90
    with Client(address, timeout="60s") as client:
        while len(client.scheduler_info()["workers"]) < 2:
            assert time.monotonic() < deadline, "the workers did not start"
            time.sleep(0.2)
    try:
        yield address, workers
    finally:
        for p in reversed(procs):
            p.kill()
            p.wait()


@pytest.mark.slow
def test_a_real_dask_cluster_gives_the_same_bytes_and_a_killed_workers_task_is_retried(
    tmp_path, engine_log, monkeypatch, dask_cluster
):
    import threading
    import time

    address, workers = dask_cluster
    sweep(TINY, tmp_path / "local")
    local = (tmp_path / "local" / "sweep.json").read_bytes()
    engine_log.unlink()
    monkeypatch.setenv("RDRKIT_FAKE_ENGINE_SLEEP", "1.5")  # each task runs long enough to be killed
    done: list[object] = []
    thread = threading.Thread(
        target=lambda: done.append(sweep(TINY, tmp_path / "dask", scheduler=address, jobs=2))
    )
    thread.start()
    deadline = time.monotonic() + 60
    while not engine_log.exists() or not engine_log.read_text():  # a task has started somewhere
        assert time.monotonic() < deadline
        time.sleep(0.05)
    workers[0].kill()  # mid-task, or idle: either way the sweep must finish with the same bytes
    thread.join(timeout=180)
    assert done, "the sweep did not finish after a worker was killed"
    assert (tmp_path / "dask" / "sweep.json").read_bytes() == local
    lines = calls(engine_log)
    tasks = json.loads((tmp_path / "dask" / "timings.json").read_text())["tasks"]
    assert tasks == 2  # every task's result arrived exactly once
    # 3 experiments x 2 runs, cut into 2 tasks: 6 engine calls; only what the killed worker was
    # running (one task: at most its 3 pieces) ran again
    assert 6 <= len(lines) <= 9 and len(set(lines)) == 6


def test_reproduce_setting_changes_only_what_it_can_and_mistakes_are_errors(capsys):
    from rdrkit.experiments import paper_specs
    from rdrkit.experiments.sweep_config import parse_setting, setting_specs

    specs = {
        s.name: s for s in setting_specs(paper_specs(), parse_setting("user_reading=typeset,goal_reward=0"))
    }
    assert (
        specs["MCRDR-QUAR"].user == "rules:typeset/mc_quarter" and specs["MCRDR-FULL"].user == "rules:mc_full"
    )
    assert specs["UQL"].goal_reward == 0.0 and specs["SC-UQL"].goal_reward == -1.0  # a Mountain Car knob
    assert main(["reproduce", "--out", "unused", "--setting", "retention=flor"]) == 2
    assert "did you mean 'floor'" in capsys.readouterr().err


@pytest.mark.slow
def test_the_local_pool_resubmits_what_a_killed_worker_was_running(tmp_path, engine_log, monkeypatch):
    import multiprocessing
    import os
    import signal
    import threading
    import time

    sweep(TINY, tmp_path / "one")
    expected = (tmp_path / "one" / "sweep.json").read_bytes()
    engine_log.unlink()
    monkeypatch.setenv("RDRKIT_FAKE_ENGINE_SLEEP", "1.5")
    done: list[object] = []
    thread = threading.Thread(target=lambda: done.append(sweep(TINY, tmp_path / "two", jobs=2)))
    thread.start()
    deadline = time.monotonic() + 120
    while not engine_log.exists() or not engine_log.read_text():
        assert time.monotonic() < deadline
        time.sleep(0.05)
    os.kill(multiprocessing.active_children()[0].pid, signal.SIGKILL)
    thread.join(timeout=240)
    assert done and (tmp_path / "two" / "sweep.json").read_bytes() == expected
    assert len(calls(engine_log)) > 6  # what was running when the worker died ran again


def test_an_empty_sweep_config_is_refused_before_anything_is_written(tmp_path, capsys):
    config = tmp_path / "empty.toml"
    config.write_text("")
    assert main(["sweep", str(config), "--out", str(tmp_path / "out")]) == 2
    assert f"{config}:1:1: error: the sweep config is empty" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("setting", ["", " ", ","])
def test_an_empty_setting_is_a_usage_error_not_the_paper_itself(tmp_path, capsys, setting):
    assert main(["reproduce", "--out", str(tmp_path / "out"), "--setting", setting]) == 2
    assert "--setting: give KEY=VALUE pairs" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_reproduce_refuses_a_non_finite_setting_before_running(tmp_path, capsys):

    out = tmp_path / "out"
    assert main(["reproduce", "--quick", "--out", str(out), "--setting", "q_init=nan"]) == 2
    assert "rdrkit: error: --setting: axis 'q_init'" in capsys.readouterr().err
    assert not out.exists()
