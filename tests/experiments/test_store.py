"""Resume and safety of the results directory: finished chunks reused, other results kept."""

from __future__ import annotations

from dataclasses import replace

import pytest

from rdrkit.experiments import OutputConflictError, run_experiments
from rdrkit.experiments.progress import PlainProgress
from tests.experiments.conftest import FAKE_ENGINE, calls, tiny_specs


def _run(specs, out, **kw):
    import io

    kw.setdefault("jobs", 1)
    kw.setdefault("chunk_runs", 2)
    return run_experiments(specs, out, engine=FAKE_ENGINE, progress=PlainProgress(io.StringIO()), **kw)


def test_rerun_of_a_finished_directory_computes_nothing(tmp_path, engine_log):
    specs = tiny_specs()
    _run(specs, tmp_path / "out")
    first = (tmp_path / "out" / "summary.json").read_bytes()
    assert len(calls(engine_log)) == 6  # 3 experiments x 2 chunks of 2 runs
    outcome = _run(specs, tmp_path / "out")
    assert len(calls(engine_log)) == 6 and outcome.reused_runs == 12 and outcome.computed_runs == 0
    assert (tmp_path / "out" / "summary.json").read_bytes() == first


def test_a_missing_chunk_is_recomputed_alone_and_gives_the_same_results(tmp_path, engine_log):
    specs = tiny_specs()
    out = tmp_path / "out"
    _run(specs, out)
    before = (out / "summary.json").read_bytes(), (out / "episodes.csv").read_bytes()
    (out / "runs" / "PI-R" / "runs-00002-00003.npz").unlink()
    engine_log.unlink()
    _run(specs, out)
    assert calls(engine_log) == ["PI-R 2-3"]
    assert ((out / "summary.json").read_bytes(), (out / "episodes.csv").read_bytes()) == before


def _computed(log) -> set[tuple[str, int]]:
    """The (experiment, run) pairs the fake engine computed, from its log."""
    out = set()
    for line in calls(log):
        name, span = line.rsplit(" ", 1)
        first, last = map(int, span.split("-"))
        out |= {(name, r) for r in range(first, last + 1)}
    return out


def test_an_interrupted_run_resumes_with_only_the_unfinished_chunks(tmp_path, engine_log, monkeypatch):
    from rdrkit.experiments import ResultStore

    specs = tiny_specs()
    out = tmp_path / "out"
    monkeypatch.setenv("RDRKIT_FAKE_ENGINE_INTERRUPT_AT", "MCRDR-FULL")
    with pytest.raises(KeyboardInterrupt):
        _run(specs, out, batch_runs=2)  # small engine calls: some finish before the stop
    assert not (out / "summary.json").exists()
    store = ResultStore(out, specs, FAKE_ENGINE)
    saved = {(s.name, r) for s in specs for r in store.finished(s.name)}
    assert saved and not any(name == "MCRDR-FULL" for name, _ in saved)
    monkeypatch.delenv("RDRKIT_FAKE_ENGINE_INTERRUPT_AT")
    engine_log.unlink()
    _run(specs, out)
    everything = {(s.name, r) for s in specs for r in range(s.runs)}
    assert _computed(engine_log) == everything - saved
    fresh = tmp_path / "fresh"
    _run(specs, fresh)
    assert (out / "summary.json").read_bytes() == (fresh / "summary.json").read_bytes()


class _Quiet:
    """A progress that reads nothing of the tasks (so the only ``label()`` call is the pipeline's)."""

    def begin(self, tasks, reused_runs, jobs):
        pass

    def started(self, task):
        pass

    def finished(self, task, seconds):
        pass

    def close(self):
        pass


def test_the_count_an_interruption_reports_is_what_the_resume_reuses(
    tmp_path, engine_log, monkeypatch, capsys
):
    from rdrkit.experiments.runner import Task

    specs = tiny_specs(runs=2, names=("UQL",))
    out = tmp_path / "out"
    # two workers: run 0 ends at once, run 1 takes seconds; Ctrl-C lands while the pipeline
    # records run 0, between two tasks, with run 1 still computing
    monkeypatch.setenv("RDRKIT_FAKE_ENGINE_SLOW_FROM", "1:3")

    def interrupted(self):
        raise KeyboardInterrupt

    with monkeypatch.context() as patch:
        patch.setattr(Task, "label", interrupted)
        with pytest.raises(KeyboardInterrupt):
            run_experiments(
                specs, out, engine=FAKE_ENGINE, progress=_Quiet(), jobs=2, chunk_runs=1, batch_runs=1
            )
    message = capsys.readouterr().err
    said = int(message.split("interrupted: ")[1].split()[0])
    monkeypatch.delenv("RDRKIT_FAKE_ENGINE_SLOW_FROM")
    outcome = _run(specs, out)
    assert said == outcome.reused_runs == 1, message


def test_a_corrupt_or_foreign_chunk_is_not_reused(tmp_path, engine_log):
    specs = tiny_specs()
    out = tmp_path / "out"
    _run(specs, out)
    expected = (out / "summary.json").read_bytes()
    (out / "runs" / "UQL" / "runs-00000-00001.npz").write_bytes(b"not a chunk")
    foreign = (out / "runs" / "PI-R" / "runs-00002-00003.npz").read_bytes()  # another spec's hash
    (out / "runs" / "UQL" / "runs-00002-00003.npz").write_bytes(foreign)
    engine_log.unlink()
    _run(specs, out)
    assert sorted(calls(engine_log)) == ["UQL 0-1", "UQL 2-3"]
    assert (out / "summary.json").read_bytes() == expected


def test_a_changed_config_refuses_without_force_and_names_the_change(tmp_path, engine_log):
    out = tmp_path / "out"
    _run(tiny_specs(), out)
    before = (out / "summary.json").read_bytes()
    changed = tuple(replace(s, episodes=6) if s.name == "UQL" else s for s in tiny_specs())
    with pytest.raises(OutputConflictError) as info:
        _run(changed, out)
    message = str(info.value)
    assert "UQL: episodes was 5, now 6" in message and "--force" in message
    assert (out / "summary.json").read_bytes() == before
    engine_log.unlink()
    _run(changed, out, force=True)
    assert sorted(calls(engine_log)) == ["UQL 0-1", "UQL 2-3"]  # the others still match


def test_more_runs_with_force_compute_only_the_new_runs(tmp_path, engine_log):
    out = tmp_path / "out"
    _run(tiny_specs(runs=4), out)
    with pytest.raises(OutputConflictError, match="runs was 4, now 6"):
        _run(tiny_specs(runs=6), out)
    engine_log.unlink()
    outcome = _run(tiny_specs(runs=6), out, force=True)
    assert sorted(calls(engine_log)) == ["MCRDR-FULL 4-5", "PI-R 4-5", "UQL 4-5"]
    assert outcome.reused_runs == 12


def test_experiments_of_another_config_are_not_silently_replaced(tmp_path, engine_log):
    out = tmp_path / "out"
    _run(tiny_specs(names=("UQL", "PI-R")), out)
    with pytest.raises(OutputConflictError) as info:
        _run(tiny_specs(names=("UQL", "NPI-R")), out)
    assert "PI-R: not in this configuration" in str(info.value)
    assert "NPI-R: not in the earlier configuration" in str(info.value)
    _run(tiny_specs(names=("UQL", "NPI-R")), out, force=True)
    assert not (out / "runs" / "PI-R").exists() and (out / "runs" / "NPI-R").is_dir()


def test_a_non_empty_directory_without_results_is_left_alone_without_force(tmp_path, engine_log):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    with pytest.raises(OutputConflictError, match="not empty and holds no rdrkit results"):
        _run(tiny_specs(), out)
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]
    _run(tiny_specs(), out, force=True)
    assert (out / "notes.txt").read_text() == "mine" and (out / "summary.json").exists()


def test_out_that_is_a_file_is_refused(tmp_path, engine_log):
    (tmp_path / "file").write_text("x")
    with pytest.raises(OutputConflictError, match="not a directory"):
        _run(tiny_specs(), tmp_path / "file")


def test_chunks_are_dealt_into_balanced_tasks_per_environment(tmp_path):
    from rdrkit.experiments import ResultStore
    from rdrkit.experiments.runner import group_tasks, plan_chunks

    specs = tiny_specs(runs=10, names=("UQL", "PI-R", "MCRDR-FULL", "NPI-R", "SC-UQL"))
    store = ResultStore(tmp_path / "out", specs, FAKE_ENGINE)
    chunks, reused = plan_chunks(store, chunk_runs=4)
    assert reused == 0 and [len(c.runs) for c in chunks[:3]] == [4, 4, 2]
    tasks = group_tasks(chunks, jobs=2, batch_runs=15)
    planned = sorted((c.spec.name, r) for c in chunks for r in c.runs)
    dealt = sorted((c.spec.name, r) for t in tasks for c in t.chunks for r in c.runs)
    assert dealt == planned  # every run exactly once (chunks may be halved for balance)
    assert all(len({c.spec.env for c in t.chunks}) == 1 for t in tasks)
    mc = [t for t in tasks if t.chunks[0].spec.env == "rdrkit/MountainCar-v0"]
    assert len(mc) == 4 and max(t.runs for t in mc) - min(t.runs for t in mc) <= 4  # 40 runs, balanced
    assert [t.cost for t in tasks] == sorted((t.cost for t in tasks), reverse=True)


def test_tasks_hold_the_same_mix_of_experiments(tmp_path):
    from rdrkit.experiments import ResultStore
    from rdrkit.experiments.runner import group_tasks, plan_chunks

    specs = tiny_specs(runs=100, names=("UQL", "PI-R", "MCRDR-FULL"))
    chunks, _ = plan_chunks(ResultStore(tmp_path / "out", specs, FAKE_ENGINE), chunk_runs=100)
    two = group_tasks(chunks, jobs=2, batch_runs=1200)
    assert [t.runs for t in two] == [150, 150]
    assert all(t.names == ("UQL", "PI-R", "MCRDR-FULL") for t in two)
    assert {c.runs[0] for t in two for c in t.chunks} == {0, 50}  # runs 0-49 in one, 50-99 in the other
    assert [t.runs for t in group_tasks(chunks, jobs=1, batch_runs=1200)] == [300]
