"""A tiny stand-in for the engine ``rdrkit.agents`` (``run_batch`` only): seeded by (seed, run), instant, countable.

Each call appends ``NAME first-last`` to the file named by ``RDRKIT_FAKE_ENGINE_LOG`` (when
set), so tests can see which chunks were computed, also in worker processes.
"""

from __future__ import annotations

import os

import numpy as np

from rdrkit.agents.spec import RunResults


def run_batch(spec, runs):
    runs = tuple(int(r) for r in runs)
    log = os.environ.get("RDRKIT_FAKE_ENGINE_LOG")
    if log:
        with open(log, "a", encoding="utf-8") as handle:
            handle.write(f"{spec.name} {runs[0]}-{runs[-1]}\n")
    pause = os.environ.get("RDRKIT_FAKE_ENGINE_SLEEP")  # seconds per call: time to kill a worker
    if pause:
        import time

        time.sleep(float(pause))
    slow = os.environ.get("RDRKIT_FAKE_ENGINE_SLOW_FROM")  # "RUN:SECONDS": calls from that run on take longer
    if slow and runs[0] >= int(slow.split(":")[0]):
        import time

        time.sleep(float(slow.split(":")[1]))
    stop = os.environ.get("RDRKIT_FAKE_ENGINE_INTERRUPT_AT")  # "NAME" -> Ctrl-C on that experiment
    if stop == spec.name:
        raise KeyboardInterrupt
    cap = spec.max_steps or 1000
    rows = []
    for run in runs:
        rng = np.random.default_rng([spec.seed, run, len(spec.name)])
        steps = np.minimum(
            cap, (cap / (1 + np.arange(spec.episodes) / 5) + rng.integers(0, 50, spec.episodes))
        )
        steps = steps.astype(np.int64)
        p = 0.0 if spec.user is None else (0.5 if spec.agent.startswith("np") else 0.001)
        inter = rng.binomial(steps, p).astype(np.int64)
        rows.append((steps, -steps.astype(np.float64) * 0.5, inter))
    return RunResults(runs, *(np.stack([r[i] for r in rows]) for i in range(3)))
