"""Progress of a long run: a rich progress bar on a terminal, plain lines otherwise."""

from __future__ import annotations

import sys
import time
from typing import Any, Protocol, TextIO

__all__ = ["Progress", "PlainProgress", "RichProgress", "make_progress"]


class Progress(Protocol):
    """What the runner reports: the plan, each chunk as it starts and as it finishes."""

    def begin(self, chunks: list[Any], reused_runs: int, jobs: int) -> None: ...
    def started(self, chunk: Any) -> None: ...
    def finished(self, chunk: Any, seconds: float) -> None: ...
    def close(self) -> None: ...


def _plan_line(chunks: list[Any], reused_runs: int, jobs: int) -> str:
    runs = sum(len(c.runs) for c in chunks)
    names = len({c.spec.name for c in chunks})
    where = "1 process" if jobs == 1 else f"{jobs} processes"
    line = f"computing {runs} runs of {names} experiments in {len(chunks)} chunks on {where}"
    return line + (f"; {reused_runs} finished runs reused" if reused_runs else "")


class PlainProgress:
    """One line per finished chunk, for logs and pipes (no control characters)."""

    def __init__(self, stream: TextIO | None = None) -> None:
        self.stream = stream or sys.stderr
        self.total = 0
        self.done = 0
        self.began = time.perf_counter()

    def begin(self, chunks: list[Any], reused_runs: int, jobs: int) -> None:
        self.total = len(chunks)
        self.began = time.perf_counter()
        if chunks:
            print(_plan_line(chunks, reused_runs, jobs), file=self.stream, flush=True)

    def started(self, chunk: Any) -> None:
        pass

    def finished(self, chunk: Any, seconds: float) -> None:
        self.done += 1
        elapsed = time.perf_counter() - self.began
        width = len(str(self.total))
        print(f"[{self.done:{width}d}/{self.total} {elapsed:6.1f} s] {chunk.label()} ({seconds:.1f} s)",
              file=self.stream, flush=True)

    def close(self) -> None:
        pass


class RichProgress:
    """A live bar weighted by each chunk's step budget, so the time left is a fair guess."""

    def __init__(self) -> None:
        from rich.console import Console
        from rich.progress import (BarColumn, Progress as Bar, TaskProgressColumn, TextColumn,
                                   TimeElapsedColumn, TimeRemainingColumn)

        self.bar = Bar(TextColumn("{task.description}"), BarColumn(), TaskProgressColumn(),
                       TextColumn("{task.fields[runs]}"), TimeElapsedColumn(), TextColumn("left"),
                       TimeRemainingColumn(), console=Console(stderr=True), transient=False)
        self.task: Any = None
        self.running: list[str] = []
        self.runs_total = 0
        self.runs_done = 0

    def begin(self, chunks: list[Any], reused_runs: int, jobs: int) -> None:
        if not chunks:
            return
        self.bar.console.print(_plan_line(chunks, reused_runs, jobs))
        self.runs_total = sum(len(c.runs) for c in chunks)
        self.bar.start()
        self.task = self.bar.add_task("starting", total=sum(c.cost for c in chunks), runs=self._runs())

    def _runs(self) -> str:
        return f"{self.runs_done}/{self.runs_total} runs"

    def started(self, chunk: Any) -> None:
        self.running.append(chunk.spec.name)
        self._describe()

    def finished(self, chunk: Any, seconds: float) -> None:
        if chunk.spec.name in self.running:
            self.running.remove(chunk.spec.name)
        self.runs_done += len(chunk.runs)
        self.bar.update(self.task, advance=chunk.cost, runs=self._runs())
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
