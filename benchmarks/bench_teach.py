"""The teaching session's trainer against the bare ``Trainer``, and how fast keys answer.

Three figures, measured in one process one after the other, so the ratio holds on any
machine (this one is shared, so run it a few times and read the spread):

- bare: ``Trainer.step()`` in a plain loop (Mountain Car, the person's advisor never asking);
- session: the same trainer inside ``TeachApp`` at full speed (headless), steps per second,
  with the trainer in a process of its own (the default) and in a thread (``--in-thread``);
- keys: while it trains, the time from a key press to the help screen being shown and from
  escape to it being closed (median and worst of ``--keys`` presses).

    python benchmarks/bench_teach.py [--seconds S] [--keys K]

The targets (docs/teaching.md): session >= 0.8 of bare, keys within 100 ms.
"""

from __future__ import annotations

import argparse
import asyncio
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout, no install needed

MC = "rdrkit/MountainCar-v0"


def bare(seconds: float) -> float:
    from rdrkit.agents.trainer import Trainer
    from rdrkit.tui.advisor import HumanAdvisor
    from rdrkit.tui.session import new_kb

    trainer = Trainer(MC, advisor=HumanAdvisor(lambda *a: None), seed=0, kb=new_kb(MC))
    n, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        for _ in range(200):
            trainer.step()
        n += 200
    return n / (time.perf_counter() - start)


async def session(seconds: float, keys: int, process: bool) -> tuple[float, list[float]]:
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
        start_steps, start = app.loop.total_steps, time.perf_counter()
        await pilot.pause(seconds)
        rate = (app.loop.total_steps - start_steps) / (time.perf_counter() - start)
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
    return rate, waits


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--keys", type=int, default=10)
    parser.add_argument("--rounds", type=int, default=3, help="rounds of the three; the best of each is kept")
    args = parser.parse_args()
    # Interleaved rounds, best of each: a shared machine's load then hurts all three alike.
    rates: dict[str, list[float]] = {"bare": [], "process": [], "thread": []}
    waits: dict[str, list[float]] = {"process": [], "thread": []}
    for _ in range(args.rounds):
        rates["bare"].append(bare(args.seconds))
        for name in ("process", "thread"):
            rate, w = asyncio.run(session(args.seconds, args.keys, name == "process"))
            rates[name].append(rate)
            waits[name].extend(w)
    b = max(rates["bare"])
    print(f"bare Trainer: {b:.0f} steps/s (best of {args.rounds})")
    for name, where in (("process", "a process of its own"), ("thread", "a thread (--in-thread)")):
        rate, w = max(rates[name]), waits[name]
        print(f"session, trainer in {where}: {rate:.0f} steps/s, ratio {rate / b:.2f} (target >= 0.80)")
        print(
            f"    keys: median {statistics.median(w) * 1000:.0f} ms, "
            f"worst {max(w) * 1000:.0f} ms over {len(w)} (target <= 100 ms)"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
