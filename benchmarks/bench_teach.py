"""The teaching session's trainer against the bare ``Trainer``, and how fast keys answer.

Each round measures, one right after the other in this process, so that a ratio holds on
any machine:

- bare: ``Trainer.step()`` in a plain loop (Mountain Car, the person's advisor never asking);
- session: the same trainer inside ``TeachApp`` at full speed (headless), in a process of
  its own (the default) or in a thread (``--in-thread``, with ``--modes thread``);
- keys: while it trains, the time from a key press to the help screen being shown and from
  escape to it being closed.

The ratio is the session's rate over the bare rate *of the same round*, the bare loop run
just before and just after the session and the two rates averaged: on this project's
machine the bare loop alone moves by up to 2x from one run to the next (the virtual CPU's
speed changes), and a bare run on one side only made single rounds read 0.75 or 1.30 with
nothing changed in between. The median and the worst over the rounds are printed, and the
bare loop's own spread. The machine is shared, so it also prints what the load
cannot move much: the steps the trainer takes per second of its own CPU time against the
bare loop's (the training side's overhead), and the cores the UI process used (what it
takes from the trainer on two cores), with ``uptime`` before and after.

    python benchmarks/bench_teach.py [--seconds S] [--keys K] [--rounds R] [--modes process,thread]

The targets (docs/teaching.md): session >= 0.8 of bare, keys within 100 ms.
"""

from __future__ import annotations

import argparse
import asyncio
import os
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout, no install needed

MC = "rdrkit/MountainCar-v0"


@dataclass
class Run:
    rate: float  # steps per wall second
    per_cpu: float  # steps per second of the trainer's own CPU time
    ui_cores: float = 0.0  # CPU seconds of the UI process per wall second
    waits: list[float] = field(default_factory=list)


def _cpu_of(pid: int) -> float:
    """User + system CPU seconds of process ``pid`` (Linux's /proc)."""
    with open(f"/proc/{pid}/stat", encoding="ascii") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def bare(seconds: float) -> Run:
    from rdrkit.agents.trainer import Trainer
    from rdrkit.tui.advisor import HumanAdvisor
    from rdrkit.tui.session import new_kb

    trainer = Trainer(MC, advisor=HumanAdvisor(lambda *a: None), seed=0, kb=new_kb(MC))
    n, start, cpu = 0, time.perf_counter(), time.process_time()
    while time.perf_counter() - start < seconds:
        for _ in range(200):
            trainer.step()
        n += 200
    return Run(n / (time.perf_counter() - start), n / (time.process_time() - cpu))


async def session(seconds: float, keys: int, process: bool) -> Run:
    from textual import events

    from rdrkit.tui.app import TeachApp
    from rdrkit.tui.screens.help import HelpScreen
    from rdrkit.tui.session import TeachSession

    path = Path(tempfile.mkdtemp()) / "bench.rdr"
    app = TeachApp(TeachSession.create(path, MC), MC, running=True, speed=None, process=process)
    waits: list[float] = []
    async with app.run_test(size=(120, 36)) as pilot:
        while app.loop is None or app.loop.total_steps == 0:
            await pilot.pause(0.05)
        await pilot.pause(1.0)
        pid = getattr(app.loop, "pid", None)
        trainer_cpu = (lambda: _cpu_of(pid)) if pid else time.process_time
        start_steps, start = app.loop.total_steps, time.perf_counter()
        ui0, cpu0 = time.process_time(), trainer_cpu()
        await pilot.pause(seconds)
        wall = time.perf_counter() - start
        steps = app.loop.total_steps - start_steps
        ui = (time.process_time() - ui0) / wall if pid else 0.0
        per_cpu = steps / max(trainer_cpu() - cpu0, 1e-9)
        for _ in range(keys):
            for key, char, shown in (("question_mark", "?", True), ("escape", None, False)):
                # A key as the terminal driver posts it, and the time until its screen is up.
                t0 = time.perf_counter()
                app.post_message(events.Key(key, char))
                while isinstance(app.screen, HelpScreen) != shown:
                    await asyncio.sleep(0.001)
                waits.append(time.perf_counter() - t0)
                await asyncio.sleep(0.3)
        app.exit()
    return Run(steps / wall, per_cpu, ui, waits)


def _uptime() -> str:
    return subprocess.run(["uptime"], capture_output=True, text=True, check=False).stdout.strip()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--keys", type=int, default=5)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--modes", default="process", help="process, thread or both (comma-separated)")
    args = parser.parse_args()
    modes = [m.strip() for m in args.modes.split(",") if m.strip()]
    print(f"before: {_uptime()}")
    ratios: dict[str, list[float]] = {m: [] for m in modes}
    runs: dict[str, list[Run]] = {m: [] for m in modes}
    bares: list[Run] = []
    b = bare(args.seconds)
    bares.append(b)
    for r in range(args.rounds):
        line = f"round {r + 1}: bare {b.rate:.0f}/s"
        for mode in modes:
            run = asyncio.run(session(args.seconds, args.keys, mode == "process"))
            after = bare(args.seconds)
            bares.append(after)
            rate = (b.rate + after.rate) / 2
            runs[mode].append(run)
            ratios[mode].append(run.rate / rate)
            line += (
                f", {mode} {run.rate:.0f}/s on {run.rate / run.per_cpu:.2f} of a core,"
                f" bare {after.rate:.0f}/s ({run.rate / rate:.2f})"
            )
            b = after
        print(line, flush=True)
    print(f"after: {_uptime()}")
    bare_cpu = statistics.median(b.per_cpu for b in bares)
    rates = [b.rate for b in bares]
    print(
        f"bare Trainer: median {statistics.median(rates):.0f} steps/s, {bare_cpu:.0f} per CPU-second; "
        f"its runs from {min(rates):.0f} to {max(rates):.0f} steps/s ({max(rates) / min(rates):.2f}x)"
    )
    for mode in modes:
        rs, w = ratios[mode], [x for run in runs[mode] for x in run.waits]
        print(
            f"session, trainer in {'a process of its own' if mode == 'process' else 'a thread'}: "
            f"ratio median {statistics.median(rs):.2f}, worst {min(rs):.2f} over {len(rs)} rounds "
            "(target >= 0.80)"
        )
        per_cpu = statistics.median(run.per_cpu for run in runs[mode])
        print(f"    trainer: {per_cpu:.0f} steps per CPU-second ({per_cpu / bare_cpu:.2f} of bare)", end="")
        if mode == "process":
            print(f"; UI process: {statistics.median(run.ui_cores for run in runs[mode]):.2f} cores")
        else:
            print(" (the whole process: UI and trainer)")
        if w:
            print(
                f"    keys: median {statistics.median(w) * 1000:.0f} ms, "
                f"worst {max(w) * 1000:.0f} ms over {len(w)} (target <= 100 ms)"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
