"""Progress of a long run: a rich progress bar on a terminal, plain lines otherwise."""

from __future__ import annotations

import sys
import time
from typing import Any, Protocol, TextIO

__all__ = ["Progress", "PlainProgress", "RichProgress", "make_progress"]


class Progress(Protocol):
    """What the runner reports: the plan, each task as it starts and as it finishes.

    A task (``rdrkit.experiments.runner.Task``) has ``runs``, ``names``, ``cost``, ``label()``.
    """

    def begin(self, tasks: list[Any], reused_runs: int, jobs: int | str) -> None: ...
    def started(self, task: Any) -> None: ...
    def finished(self, task: Any, seconds: float) -> None: ...
    def close(self) -> None: ...


def _plan_line(tasks: list[Any], reused_runs: int, jobs: int | str) -> str:
    """What is computed and where: ``jobs`` local processes, or a place named (a Dask scheduler)."""
    runs = sum(t.runs for t in tasks)
    names = len({n for t in tasks for n in t.names})
    where = jobs if isinstance(jobs, str) else "1 process" if jobs == 1 else f"{jobs} processes"
    batches = "1 batch" if len(tasks) == 1 else f"{len(tasks)} batches"
    line = f"computing {runs} runs of {names} experiments in {batches} on {where}"
    return line + (f"; {reused_runs} finished runs reused" if reused_runs else "")


class PlainProgress:
    """One line per finished task, for logs and pipes (no control characters)."""

    def __init__(self, stream: TextIO | None = None) -> None:
        self.stream = stream or sys.stderr
        self.total = 0
        self.done = 0
        self.began = time.perf_counter()

    def begin(self, tasks: list[Any], reused_runs: int, jobs: int | str) -> None:
        self.total = len(tasks)
        self.began = time.perf_counter()
        if tasks:
            print(_plan_line(tasks, reused_runs, jobs), file=self.stream, flush=True)

    def started(self, task: Any) -> None:
        pass

    def finished(self, task: Any, seconds: float) -> None:
        self.done += 1
        elapsed = time.perf_counter() - self.began
        width = len(str(self.total))
        print(
            f"[{self.done:{width}d}/{self.total} {elapsed:6.1f} s] {task.label()} ({seconds:.1f} s)",
            file=self.stream,
            flush=True,
        )

    def close(self) -> None:
        pass


class RichProgress:
    """A live bar weighted by each task's step budget, so the time left is a fair guess."""

    def __init__(self) -> None:
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            SpinnerColumn,
            TaskProgressColumn,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )
        from rich.progress import Progress as Bar

        self.bar = Bar(
            SpinnerColumn(),
            TextColumn("{task.description}"),
            BarColumn(),
            TaskProgressColumn(),
            TextColumn("{task.fields[runs]}"),
            TimeElapsedColumn(),
            TextColumn("left"),
            TimeRemainingColumn(),
            console=Console(stderr=True),
            transient=False,
        )
        self.task: Any = None
        self.running: list[str] = []
        self.runs_total = 0
        self.runs_done = 0

    def begin(self, tasks: list[Any], reused_runs: int, jobs: int | str) -> None:
        if not tasks:
            return
        self.bar.console.print(_plan_line(tasks, reused_runs, jobs))
        self.runs_total = sum(t.runs for t in tasks)
        self.bar.start()
        self.task = self.bar.add_task("starting", total=sum(t.cost for t in tasks), runs=self._runs())

    def _runs(self) -> str:
        return f"{self.runs_done}/{self.runs_total} runs"

    def started(self, task: Any) -> None:
        self.running += task.names
        self._describe()

    def finished(self, task: Any, seconds: float) -> None:
        for name in task.names:
            if name in self.running:
                self.running.remove(name)
        self.runs_done += task.runs
        self.bar.update(self.task, advance=task.cost, runs=self._runs())
        self._describe()

    def _describe(self) -> None:
        names = list(dict.fromkeys(self.running))
        text = ", ".join(names[:3]) + (" ..." if len(names) > 3 else "")
        self.bar.update(self.task, description=text.ljust(26)[:26])

    def close(self) -> None:
        if self.task is not None:
            if self.runs_done == self.runs_total:
                self.bar.update(self.task, description="done".ljust(26))
            self.bar.stop()
            self.task = None


def make_progress(stream: TextIO | None = None) -> Progress:
    """A rich bar when ``stream`` (stderr by default) is a terminal, plain lines otherwise."""
    stream = stream or sys.stderr
    if stream is sys.stderr and stream.isatty():
        return RichProgress()
    return PlainProgress(stream)
