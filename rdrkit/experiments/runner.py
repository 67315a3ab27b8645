"""Running experiments in chunks of runs on worker processes, resuming finished chunks.

Runs are seeded by (seed, run index) inside the engine, so splitting them into chunks, and
chunks over processes, changes nothing in the numbers: ``--jobs 1`` and ``--jobs 2`` give the
same bytes. Chunks are aligned to multiples of the chunk size, so a chunk lost to an
interruption is recomputed as exactly the same runs.
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Any

from rdrkit.errors import RdrkitError, RdrValueError

from .progress import Progress
from .store import ResultStore

__all__ = ["Chunk", "DEFAULT_CHUNK_RUNS", "DEFAULT_ENGINE", "plan_chunks", "run_chunks"]

DEFAULT_ENGINE = "rdrkit.agents:run_batch"
# Runs stepped together per engine call: larger batches are faster (NumPy across runs),
# smaller ones lose less to an interruption.
DEFAULT_CHUNK_RUNS = 100
_CAPS = {"rdrkit/MountainCar-v0": 1000, "rdrkit/SelfDrivingCar-v0": 3000}


@dataclass(frozen=True)
class Chunk:
    """A contiguous block of run indices of one experiment, computed by one engine call."""

    spec: Any
    runs: tuple[int, ...]

    @property
    def cost(self) -> float:
        """A rough size (the step budget), so that the largest chunks are started first."""
        cap = self.spec.max_steps or _CAPS.get(self.spec.env, 1000)
        return float(len(self.runs) * self.spec.episodes * cap)

    def label(self) -> str:
        """``NAME runs A-B`` for progress lines."""
        return f"{self.spec.name} runs {self.runs[0]}-{self.runs[-1]}"


def plan_chunks(store: ResultStore, chunk_runs: int) -> tuple[list[Chunk], int]:
    """The chunks still to compute (largest first) and how many runs are already finished."""
    if chunk_runs < 1:
        raise RdrValueError(f"--chunk-runs must be at least 1, not {chunk_runs}")
    chunks: list[Chunk] = []
    reused = 0
    for spec in store.specs.values():
        done = store.finished(spec.name)
        for start in range(0, spec.runs, chunk_runs):
            block = range(start, min(start + chunk_runs, spec.runs))
            todo = tuple(r for r in block if r not in done)
            reused += len(block) - len(todo)
            for run_range in _contiguous(todo):
                chunks.append(Chunk(spec, run_range))
    chunks.sort(key=lambda c: -c.cost)  # stable: file order among equals
    return chunks, reused


def _contiguous(runs: tuple[int, ...]) -> Iterator[tuple[int, ...]]:
    start = 0
    for i in range(1, len(runs) + 1):
        if i == len(runs) or runs[i] != runs[i - 1] + 1:
            if runs[start:i]:
                yield runs[start:i]
            start = i


def _engine(path: str) -> Callable[..., Any]:
    module, _, function = path.partition(":")
    return getattr(importlib.import_module(module), function)


def _compute(engine: str, store: ResultStore, chunk: Chunk) -> tuple[float, float]:
    """Run one chunk and save it; returns its wall and CPU seconds. Runs in a worker process."""
    began, cpu = time.perf_counter(), time.process_time()
    results = _engine(engine)(chunk.spec, list(chunk.runs))
    store.save(chunk.spec.name, results)
    return time.perf_counter() - began, time.process_time() - cpu


def run_chunks(
    store: ResultStore,
    chunks: list[Chunk],
    *,
    jobs: int,
    progress: Progress,
    engine: str = DEFAULT_ENGINE,
) -> Iterator[tuple[Chunk, tuple[float, float]]]:
    """Compute ``chunks`` on ``jobs`` processes (1: in this process), saving each as it ends.

    Yields each chunk with the (wall, CPU) seconds it took, in the order they finish.
    """
    if jobs < 1:
        raise RdrValueError(f"--jobs must be at least 1, not {jobs}")
    if jobs == 1 or len(chunks) <= 1:
        for chunk in chunks:
            progress.started(chunk)
            seconds = _compute(engine, store, chunk)
            progress.finished(chunk, seconds[0])
            yield chunk, seconds
        return
    import multiprocessing

    # spawn: the workers start clean (no forked locks or threads), the same on every platform.
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=min(jobs, len(chunks)), mp_context=context) as pool:
        pending: dict[Future, Chunk] = {}
        queue = list(chunks)
        try:
            while queue or pending:
                while queue and len(pending) < jobs * 2:  # keep every worker fed, no more
                    chunk = queue.pop(0)
                    pending[pool.submit(_compute, engine, store, chunk)] = chunk
                    progress.started(chunk)
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    chunk = pending.pop(future)
                    seconds = future.result()
                    progress.finished(chunk, seconds[0])
                    yield chunk, seconds
        except BrokenProcessPool:
            raise RdrkitError("a worker process stopped unexpectedly (out of memory, or killed); "
                              "the finished chunks are saved: run the same command again to resume") from None
        except BaseException as exc:
            for future in pending:
                future.cancel()
            if isinstance(exc, KeyboardInterrupt):
                _stop_workers(pool)
            raise


def _stop_workers(pool: ProcessPoolExecutor) -> None:
    """End the workers at once: a chunk cut short is not saved, and waiting for it helps nobody."""
    for process in list(getattr(pool, "_processes", {}).values()):  # no public way to do this
        if process.is_alive():
            process.terminate()
