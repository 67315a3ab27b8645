"""The controls of a training loop (run, pause, step, speed, a new tree, stop), in one place.

The app drives the trainer through these whether it steps in a thread (``TrainingLoop``)
or in a process of its own (``ProcessLoop``). Every control is one ``control(kind, value)``
call: this class keeps the state the UI reads back (running, speed, stopped) and hands the
rest to ``_apply``, which the thread's loop turns into a wake-up and the process's into a
message down the pipe. The child process feeds the messages it reads into its own loop's
``control``, so both sides run this same code.
"""

from __future__ import annotations

from typing import Any

__all__ = ["CONTROLS", "SPEEDS", "LoopControls", "next_speed"]

# Steps per second the speed keys cycle through; None is "as fast as the machine goes".
SPEEDS: tuple[float | None, ...] = (1, 3, 10, 30, 100, 300, 1000, None)
#: The kinds ``control`` takes: run (bool), speed (float | None), step, kb, hold (seconds), stop.
CONTROLS = frozenset({"run", "speed", "step", "kb", "hold", "stop"})


def next_speed(speed: float | None, delta: int) -> float | None:
    """The speed ``delta`` places along ``SPEEDS`` (a speed not in it counts as 100/s)."""
    index = SPEEDS.index(speed) if speed in SPEEDS else SPEEDS.index(100)
    return SPEEDS[min(max(index + delta, 0), len(SPEEDS) - 1)]


class LoopControls:
    """Running / paused, the speed, single steps, a new tree, hold and stop, from any thread."""

    def __init__(self, *, running: bool, speed: float | None) -> None:
        self._running = running
        self._speed = speed
        self._stop = False

    @property
    def running(self) -> bool:
        return self._running

    @property
    def speed(self) -> float | None:
        return self._speed

    @property
    def stopped(self) -> bool:
        return self._stop

    def control(self, kind: str, value: Any = None) -> None:
        """Apply one control (``CONTROLS``); the state read back changes at once."""
        if kind not in CONTROLS:
            raise ValueError(f"unknown control {kind!r}")
        if kind == "run":
            self._running = bool(value)
        elif kind == "speed":
            self._speed = value
        elif kind == "stop":
            self._stop = True
        self._apply(kind, value)

    def _apply(self, kind: str, value: Any) -> None:
        raise NotImplementedError

    def set_running(self, running: bool) -> None:
        self.control("run", running)

    def set_speed(self, speed: float | None) -> None:
        self.control("speed", speed)

    def change_speed(self, delta: int) -> None:
        """Faster (``delta`` > 0) or slower along ``SPEEDS``."""
        self.control("speed", next_speed(self._speed, delta))

    def single_step(self) -> None:
        """Take one step (when paused; while running it is simply the next step)."""
        self.control("step")

    def set_kb(self, kb: Any) -> None:
        """Hand the trainer a new tree, between two steps."""
        self.control("kb", kb)

    def hold(self, seconds: float = 1.0) -> None:
        """The person is using the UI: rest longer between batches for ``seconds``."""
        self.control("hold", seconds)

    def stop(self) -> None:
        self.control("stop")
