"""The teaching session's trainer against the bare ``Trainer``, and how fast keys answer.

Three figures, measured in one process one after the other, so the ratio holds on any
machine (this one is shared, so run it a few times and read the spread):

- bare: ``Trainer.step()`` in a plain loop (Mountain Car, the person's advisor never asking);
- session: the same trainer inside ``TeachApp`` at full speed (headless), steps per second;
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


async def session(seconds: float, keys: int) -> tuple[float, list[float]]:
    from textual import events

    from rdrkit.tui.app import TeachApp
    from rdrkit.tui.screens.help import HelpScreen
    from rdrkit.tui.session import TeachSession

    path = Path(tempfile.mkdtemp()) / "bench.rdr"
    app = TeachApp(TeachSession.create(path, MC), MC, running=True, speed=None)
    waits: list[float] = []
    async with app.run_test(size=(120, 36)) as pilot:
        while app.loop is None:
            await pilot.pause(0.05)
        await pilot.pause(0.5)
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
    args = parser.parse_args()
    b = bare(args.seconds)
    rate, waits = asyncio.run(session(args.seconds, args.keys))
    print(f"bare Trainer      {b:9.0f} steps/s")
    print(f"teaching session  {rate:9.0f} steps/s   ratio {rate / b:.2f} (target >= 0.80)")
    print(
        f"keys              median {statistics.median(waits) * 1000:.0f} ms, "
        f"worst {max(waits) * 1000:.0f} ms over {len(waits)} (target <= 100 ms)"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
