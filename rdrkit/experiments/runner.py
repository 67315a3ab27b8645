"""Running experiments in chunks of runs on worker processes, resuming finished chunks.

A *chunk* is a contiguous block of runs of one experiment: the unit saved to disk and so the
unit of resume. A *task* is the chunks one engine call steps together: runs of several
experiments of the same environment share one lockstep batch (``run_batches``), because a
batch step costs about the same for ten runs as for a thousand. Each environment's runs are
split into tasks of the same mix of experiments, at least one per worker.

Runs are seeded by (seed, run index) inside the engine, so neither the chunks, nor the
tasks, nor the number of processes change the numbers: ``--jobs 1`` and ``--jobs 2`` give
the same bytes. Chunks are aligned to multiples of the chunk size, so a chunk lost to an
interruption is recomputed as exactly the same runs.
"""

from __future__ import annotations

import importlib
import math
import time
from collections.abc import Generator, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Any

from rdrkit.envs.schemas import STEP_CAPS as _CAPS
from rdrkit.errors import RdrkitError, RdrValueError

from .progress import Progress
from .store import ResultStore

__all__ = [
    "Chunk",
    "Task",
    "DEFAULT_BATCH_RUNS",
    "DEFAULT_CHUNK_RUNS",
    "DEFAULT_ENGINE",
    "group_tasks",
    "plan_chunks",
    "run_tasks",
]

DEFAULT_ENGINE = "rdrkit.agents"
# Runs saved per chunk file: what an interruption can lose of one experiment.
DEFAULT_CHUNK_RUNS = 100
# Runs stepped together at most: bounds memory and what an interruption loses.
DEFAULT_BATCH_RUNS = 1200


@dataclass(frozen=True)
class Chunk:
    """A contiguous block of run indices of one experiment, saved as one file."""

    spec: Any
    runs: tuple[int, ...]

    @property
    def cost(self) -> float:
        """A rough size (the step budget), so that the largest work is started first."""
        cap = self.spec.max_steps or _CAPS.get(self.spec.env, 1000)
        return float(len(self.runs) * self.spec.episodes * cap)

    def label(self) -> str:
        """``NAME runs A-B`` for progress lines."""
        return f"{self.spec.name} runs {self.runs[0]}-{self.runs[-1]}"


@dataclass(frozen=True)
class Task:
    """Chunks of one environment computed by one engine call."""

    chunks: tuple[Chunk, ...]

    @property
    def cost(self) -> float:
        return sum(c.cost for c in self.chunks)

    @property
    def runs(self) -> int:
        return sum(len(c.runs) for c in self.chunks)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(c.spec.name for c in self.chunks))

    def label(self) -> str:
        """The first chunk, or a count of experiments and runs, for progress lines."""
        if len(self.chunks) == 1:
            return self.chunks[0].label()
        names = self.names
        shown = ", ".join(names[:3]) + (f" and {len(names) - 3} more" if len(names) > 3 else "")
        spans = {(c.runs[0], c.runs[-1]) for c in self.chunks}
        span = f" runs {min(spans)[0]}-{max(spans)[1]}" if len(spans) == 1 else ""
        return f"{shown}{span} ({self.runs} runs)"


def plan_chunks(store: ResultStore, chunk_runs: int) -> tuple[list[Chunk], int]:
    """The chunks still to compute and how many runs are already finished."""
    if chunk_runs < 1:
        raise RdrValueError(f"--chunk-runs must be at least 1, not {chunk_runs}")
    chunks: list[Chunk] = []
    reused = 0
    for spec in store.specs.values():
        done = store.reusable(spec.name)
        for start in range(0, spec.runs, chunk_runs):
            block = range(start, min(start + chunk_runs, spec.runs))
            todo = tuple(r for r in block if r not in done)
            reused += len(block) - len(todo)
            for run_range in _contiguous(todo):
                chunks.append(Chunk(spec, run_range))
    return chunks, reused


def group_tasks(chunks: list[Chunk], jobs: int, batch_runs: int) -> list[Task]:
    """Split each environment's runs into balanced tasks, a multiple of ``jobs`` of them.

    Every chunk is cut by runs into one piece per task (runs 0-49 of every experiment in one
    task, 50-99 in the other), so the tasks hold the same mix of experiments and take about
    the same time; pieces go to the lightest task so far, largest first.
    """
    if batch_runs < 1:
        raise RdrValueError(f"--batch-runs must be at least 1, not {batch_runs}")
    tasks: list[Task] = []
    for env in dict.fromkeys(c.spec.env for c in chunks):
        mine = [c for c in chunks if c.spec.env == env]
        count = math.ceil(sum(len(c.runs) for c in mine) / batch_runs)
        if jobs > 1:
            count = jobs * math.ceil(count / jobs)
        bins: list[list[Chunk]] = [[] for _ in range(count)]
        loads = [0.0] * count
        pieces = [piece for chunk in mine for piece in _cut(chunk, count)]
        for piece in sorted(pieces, key=lambda c: -c.cost):  # stable: plan order among equals
            lightest = loads.index(min(loads))
            bins[lightest].append(piece)
            loads[lightest] += piece.cost
        tasks += [Task(tuple(b)) for b in bins if b]
    tasks.sort(key=lambda t: -t.cost)
    return tasks


def _cut(chunk: Chunk, parts: int) -> list[Chunk]:
    """``chunk`` as up to ``parts`` contiguous pieces whose sizes differ by one at most."""
    parts = max(1, min(parts, len(chunk.runs)))
    size, extra = divmod(len(chunk.runs), parts)
    pieces, start = [], 0
    for i in range(parts):
        end = start + size + (1 if i < extra else 0)
        pieces.append(Chunk(chunk.spec, chunk.runs[start:end]))
        start = end
    return pieces


def _contiguous(runs: tuple[int, ...]) -> Iterator[tuple[int, ...]]:
    start = 0
    for i in range(1, len(runs) + 1):
        if i == len(runs) or runs[i] != runs[i - 1] + 1:
            if runs[start:i]:
                yield runs[start:i]
            start = i


def _compute(engine: str, store: ResultStore, task: Task) -> tuple[float, float]:
    """Run one task and save its chunks; returns wall and CPU seconds. Runs in a worker."""
    began, cpu = time.perf_counter(), time.process_time()
    module = importlib.import_module(engine)
    jobs = [(chunk.spec, list(chunk.runs)) for chunk in task.chunks]
    batches = getattr(module, "run_batches", None)
    results = batches(jobs) if batches is not None else [module.run_batch(s, r) for s, r in jobs]
    for chunk, result in zip(task.chunks, results, strict=False):
        store.save(chunk.spec.name, result)
    return time.perf_counter() - began, time.process_time() - cpu


def run_tasks(
    store: ResultStore,
    tasks: list[Task],
    *,
    jobs: int,
    progress: Progress,
    engine: str = DEFAULT_ENGINE,
) -> Generator[tuple[Task, tuple[float, float]], None, None]:
    """Compute ``tasks`` on ``jobs`` processes (1: in this process), saving each as it ends.

    Yields each task with the (wall, CPU) seconds it took, in the order they finish.
    """
    if jobs < 1:
        raise RdrValueError(f"--jobs must be at least 1, not {jobs}")
    if jobs == 1 or len(tasks) <= 1:
        for task in tasks:
            progress.started(task)
            seconds = _compute(engine, store, task)
            progress.finished(task, seconds[0])
            yield task, seconds
        return
    import multiprocessing

    # spawn: the workers start clean (no forked locks or threads), the same on every platform.
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=min(jobs, len(tasks)), mp_context=context) as pool:
        pending: dict[Future, Task] = {}
        queue = list(tasks)
        try:
            while queue or pending:
                while queue and len(pending) < jobs:  # one each: "started" means running
                    task = queue.pop(0)
                    pending[pool.submit(_compute, engine, store, task)] = task
                    progress.started(task)
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    task = pending.pop(future)
                    seconds = future.result()
                    progress.finished(task, seconds[0])
                    yield task, seconds
        except BrokenProcessPool:
            raise RdrkitError(
                "a worker process stopped unexpectedly (out of memory, or killed); "
                "the finished chunks are saved: run the same command again to resume"
            ) from None
        except BaseException as exc:
            for future in pending:
                future.cancel()
            # GeneratorExit: the caller stopped reading (it was interrupted between two tasks);
            # a worker left running would save its task after the caller said what is saved.
            if isinstance(exc, (KeyboardInterrupt, GeneratorExit)):
                _stop_workers(pool)
            raise


def _stop_workers(pool: ProcessPoolExecutor) -> None:
    """End the workers at once: a chunk cut short is not saved, and waiting for it helps nobody."""
    processes = list((getattr(pool, "_processes", None) or {}).values())  # no public way to do this
    for process in processes:
        if process.is_alive():
            process.terminate()
    for process in processes:  # gone before anyone counts what is saved
        process.join(timeout=10)
