"""From specs to a results directory: claim DIR, compute what is missing, write every output."""

from __future__ import annotations

import json
import os
import signal
import sys
import threading
import time
from concurrent.futures import BrokenExecutor, Executor, Future, ProcessPoolExecutor
from contextlib import closing, suppress
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rdrkit.errors import RdrValueError

from .claims import Claim, check_claims
from .claims.stats import preload as preload_stats
from .config import MAX_JOBS, check_sizes
from .figures import preload as preload_figures
from .figures import write_figures
from .progress import Progress, make_progress
from .runner import (
    DEFAULT_BATCH_RUNS,
    DEFAULT_CHUNK_RUNS,
    DEFAULT_ENGINE,
    group_tasks,
    plan_chunks,
    run_tasks,
)
from .store import ResultStore, inside, write_atomic_text
from .summary import summarise, summary_document, write_episodes_csv, write_summary
from .tables import write_tables
from .verdicts import claims_lines, scope_notes

__all__ = ["Outcome", "default_jobs", "run_experiments", "write_outputs"]


@dataclass(frozen=True)
class Outcome:
    """What a run produced: the files, the paper's claims checked, how much was computed or reused."""

    out: Path
    outputs: tuple[Path, ...]
    claims: tuple[Claim, ...]
    computed_runs: int
    reused_runs: int
    seconds: float
    closing: tuple[str, ...] = ()  # the closing lines: the claims' verdicts and what the results are not


def default_jobs() -> int:
    """The number of cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def run_experiments(
    specs: tuple[Any, ...],
    out: Path,
    *,
    jobs: int | None = None,
    force: bool = False,
    chunk_runs: int = DEFAULT_CHUNK_RUNS,
    batch_runs: int = DEFAULT_BATCH_RUNS,
    engine: str = DEFAULT_ENGINE,
    progress: Progress | None = None,
) -> Outcome:
    """Compute the runs of ``specs`` not yet in ``out`` and (re)write all outputs there."""
    if not specs:
        raise RdrValueError("no experiment to run")
    names = [s.name for s in specs]
    if len(set(names)) != len(names):
        raise RdrValueError(
            f"experiment names must be unique: {sorted({n for n in names if names.count(n) > 1})}"
        )
    check_sizes(specs)
    jobs = default_jobs() if jobs is None else jobs
    if not 1 <= jobs <= MAX_JOBS:
        raise RdrValueError(f"--jobs is from 1 to {MAX_JOBS}, not {jobs}")
    progress = progress or make_progress()
    began = time.perf_counter()
    store = ResultStore(Path(out), tuple(specs), engine)
    store.prepare(force=force)
    chunks, reused = plan_chunks(store, chunk_runs)
    tasks = group_tasks(chunks, jobs, batch_runs)
    progress.begin(tasks, reused, jobs)
    batches: list[dict[str, Any]] = []
    warming = _preload_beside(tasks, jobs)
    drawer = _figure_drawer(tasks, jobs)
    previous = _interrupt_on_sigterm()
    try:
        # closing: an interruption between two tasks stops the workers before the count below
        with closing(run_tasks(store, tasks, jobs=jobs, progress=progress, engine=engine)) as finished:
            for task, (wall, cpu) in finished:
                batches.append(
                    {
                        "batch": task.label(),
                        "experiments": list(task.names),
                        "runs": task.runs,
                        "wall_seconds": round(wall, 2),
                        "cpu_seconds": round(cpu, 2),
                    }
                )
    except KeyboardInterrupt:
        progress.close()
        if drawer is not None:
            drawer.shutdown(wait=False, cancel_futures=True)
        saved = store.reusable_runs()  # what the resume will reuse, counted the same way
        print(
            f"interrupted: {saved} finished runs are saved in {store.out / 'runs'}; "
            "run the same command again to resume",
            file=sys.stderr,
        )
        raise
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
    progress.close()
    if warming is not None:
        warming.join()
    computed = sum(len(c.runs) for c in chunks)
    try:
        outputs = write_outputs(store, specs, drawer=drawer)
    finally:
        if drawer is not None:
            drawer.shutdown(wait=False, cancel_futures=True)
    seconds = time.perf_counter() - began
    timings = {
        "jobs": jobs,
        "wall_seconds": round(seconds, 2),
        "computed_runs": computed,
        "reused_runs": reused,
        "cpu_seconds": round(sum(b["cpu_seconds"] for b in batches), 2),
        "batches": batches,
    }
    write_atomic_text(inside(store.out, "timings.json"), json.dumps(timings, indent=1) + "\n")
    entries = json.loads(outputs[0].read_text())["experiments"]
    claims = tuple(check_claims(entries))
    last_lines = tuple(claims_lines(list(claims), entries) if claims else scope_notes(entries))
    return Outcome(store.out, outputs, claims, computed, reused, seconds, last_lines)


def _preload_beside(tasks: list[Any], jobs: int) -> threading.Thread | None:
    """Import the claims' libraries (SciPy, statsmodels: ~1.7 s of the serial part) on a
    thread while worker processes compute, so that part runs beside the computing (matplotlib
    is imported by ``_figure_drawer``'s process). Not with ``--jobs 1``: the computing holds this process (and its one core)."""
    if jobs < 2 or len(tasks) < 2:
        return None

    def preload() -> None:
        with suppress(ImportError):  # the outputs' own import says what is missing, with its advice
            preload_stats()

    thread = threading.Thread(target=preload, name="rdrkit-preload", daemon=True)
    thread.start()
    return thread


def _figure_drawer(tasks: list[Any], jobs: int) -> ProcessPoolExecutor | None:
    """With ``--jobs`` 2 or more, a process that imports matplotlib while the workers compute
    and then draws the figures (~2 s, the serial part's largest) while this one checks the
    claims and writes the tables. The same drawing code, so the same bytes."""
    if jobs < 2 or len(tasks) < 2:
        return None
    import multiprocessing

    drawer = ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn"))
    drawer.submit(preload_figures)
    return drawer


def _interrupt_on_sigterm() -> Any:
    """Treat SIGTERM (a killed job, a closed CI step) like Ctrl-C, so the same clean-up runs."""
    if threading.current_thread() is not threading.main_thread():
        return None

    def interrupt(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt

    return signal.signal(signal.SIGTERM, interrupt)


def write_outputs(
    store: ResultStore, specs: tuple[Any, ...], *, drawer: Executor | None = None
) -> tuple[Path, ...]:
    """summary.json, episodes.csv, tables.md and the figures, from the stored runs; the
    figures on ``drawer`` (a process: ``_figure_drawer``) when one is given."""
    results = {spec.name: store.load(spec.name) for spec in specs}
    entries = {spec.name: summarise(spec, results[spec.name]) for spec in specs}
    figures = drawer.submit(write_figures, store.out, entries) if drawer is not None else None
    claims = check_claims(entries)
    out = store.out
    paths = [
        write_summary(out, summary_document(entries, claims)),
        write_episodes_csv(out, results),
        write_tables(out, entries, claims),
    ]
    return tuple(paths + _drawn(figures, out, entries))


def _drawn(figures: Future | None, out: Path, entries: dict[str, Any]) -> list[Path]:
    """The figures drawn by the drawer's process, or here (when there is none, or it stopped)."""
    if figures is not None:
        try:
            return figures.result()
        except BrokenExecutor:  # the drawer was killed (out of memory): the figures are drawn here
            pass
    return write_figures(out, entries)
