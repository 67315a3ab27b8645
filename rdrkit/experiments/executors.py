"""Where a sweep's tasks run: this process, a local process pool, or a Dask cluster.

A task is pure: (engine module, [(spec, runs), ...]) in, the engine's ``RunResults`` out,
so it can run anywhere rdrkit is installed, and the results are the same bytes wherever it
ran (runs are seeded by (seed, run index) inside the engine). Only the calling process
writes to the results directory.

A worker that dies takes only its running task with it: the local pool is rebuilt and the
unfinished tasks resubmitted (at most ``RETRIES`` times each); on Dask the scheduler
reschedules the lost task on another worker, as it does for any task whose worker is lost.
"""

from __future__ import annotations

import importlib
import os
import socket
import time
from collections.abc import Generator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from rdrkit.errors import RdrkitError

__all__ = ["RETRIES", "compute", "run_local", "run_on_dask"]

RETRIES = 3
Payload = tuple[str, list[tuple[Any, list[int]]]]


def compute(engine: str, jobs: list[tuple[Any, list[int]]]) -> tuple[list[Any], dict[str, Any]]:
    """Run one task; returns its results and where and how long it ran."""
    began, cpu = time.perf_counter(), time.process_time()
    module = importlib.import_module(engine)
    batches = getattr(module, "run_batches", None)
    results = batches(jobs) if batches is not None else [module.run_batch(s, r) for s, r in jobs]
    timing = {
        "wall_seconds": round(time.perf_counter() - began, 2),
        "cpu_seconds": round(time.process_time() - cpu, 2),
        "host": socket.gethostname(),
        "pid": os.getpid(),
    }
    return results, timing


def run_local(
    payloads: Sequence[Payload], jobs: int
) -> Generator[tuple[int, tuple[list[Any], dict[str, Any]]], None, None]:
    """(index, result) of every payload as it finishes, on ``jobs`` processes (1: here)."""
    if jobs == 1 or len(payloads) <= 1:
        for i, payload in enumerate(payloads):
            yield i, compute(*payload)
        return
    import multiprocessing

    context = multiprocessing.get_context("spawn")  # clean workers, the same on every platform
    todo = list(range(len(payloads)))
    tries = dict.fromkeys(todo, 0)
    while todo:
        pool = ProcessPoolExecutor(max_workers=min(jobs, len(todo)), mp_context=context)
        pending: dict[Future, int] = {}
        queue = list(todo)
        try:
            while queue or pending:
                while queue and len(pending) < jobs:
                    i = queue.pop(0)
                    pending[pool.submit(compute, *payloads[i])] = i
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    i = pending.pop(future)
                    result = future.result()
                    todo.remove(i)
                    yield i, result
        except BrokenProcessPool:
            for i in list(pending.values()):
                tries[i] += 1
                if tries[i] > RETRIES:
                    raise RdrkitError(
                        f"a worker process died {tries[i]} times on the same task (out of memory?); "
                        "the finished tasks are saved: run the same command again to resume"
                    ) from None
        except BaseException:
            for process in list(getattr(pool, "_processes", {}).values()):  # no public way
                if process.is_alive():
                    process.terminate()
            raise
        finally:
            pool.shutdown(wait=False, cancel_futures=True)


def run_on_dask(
    payloads: Sequence[Payload], address: str
) -> Generator[tuple[int, tuple[list[Any], dict[str, Any]]], None, None]:
    """(index, result) of every payload as it finishes, on the Dask scheduler at ``address``."""
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise RdrkitError("--scheduler needs the 'distributed' package: pip install 'rdrkit[dask]'") from None
    import sys

    print(f"connecting to the Dask scheduler at {address} (waiting up to 20 s)", file=sys.stderr)
    try:
        client = Client(address, timeout="20s")
    except (OSError, TimeoutError) as exc:
        raise RdrkitError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
    try:
        futures = {
            client.submit(compute, *payload, pure=False, key=f"rdrkit-task-{i}-{os.getpid()}"): i
            for i, payload in enumerate(payloads)
        }
        for future in as_completed(futures):
            i = futures[future]
            result = future.result()
            result[1]["worker"] = str(getattr(future, "_worker", "")) or result[1]["host"]
            future.release()
            yield i, result
    finally:
        client.close()
