"""The no-rules baseline: the same agent and seed without advice, in a process of its own.

The teacher reads the taught agent against it episode by episode, so it is kept level by
episodes, not by time: the session tells it how many episodes the taught agent has begun
(``want``), and it trains up to the end of that many and waits. It runs in a process of its
own, as the taught agent's trainer does (``trainer_process.py``), so neither it nor the UI
takes the other's GIL; started with "spawn" for the same reason (the parent has threads).

``behind`` says for how many of the last finished episodes in a row the taught agent did
worse than the baseline in the same episode (Mountain Car: more steps; elsewhere: less
return). The session says so from ``BEHIND`` episodes on: episode lengths vary a lot from
one episode to the next, so one or two worse episodes are noise, while five in a row has a
chance of about 1 in 32 when the two agents are equally good (each episode a coin toss).
"""

from __future__ import annotations

import contextlib
import multiprocessing
import sys
import threading
from collections.abc import Sequence
from typing import Any

__all__ = ["BEHIND", "BaselineRun", "behind"]

BEHIND = 5  # episodes in a row behind the baseline before the session says so


def behind(taught: Sequence[float], baseline: Sequence[float], *, higher_better: bool) -> int:
    """How many of the last episodes in a row (both runs finished) the taught agent did worse."""
    n = min(len(taught), len(baseline))
    count = 0
    for i in range(n - 1, -1, -1):
        worse = taught[i] < baseline[i] if higher_better else taught[i] > baseline[i]
        if not worse:
            break
        count += 1
    return count


class BaselineRun:
    """The baseline's process, and the curve it has sent so far (read from any thread)."""

    def __init__(self, env_id: str, *, agent: str, seed: int, retention: str, schema: Any = None) -> None:
        ctx = multiprocessing.get_context("spawn")
        self._conn, child = ctx.Pipe()
        config = {"env_id": env_id, "agent": agent, "seed": seed, "retention": retention, "schema": schema}
        self.config = config
        self._process = ctx.Process(target=_child_main, args=(child, config), daemon=True)
        self._lock = threading.Lock()
        self._steps: list[int] = []
        self._rewards: list[float] = []
        self._wanted = 0
        self.error: str | None = None

    def start(self) -> None:
        # Textual captures sys.stdout/stderr with objects that have no file descriptor, and
        # multiprocessing hands stderr's descriptor to its helper process: give it the real ones.
        captured = sys.stdout, sys.stderr
        if sys.__stderr__ is not None and sys.__stdout__ is not None:
            sys.stdout, sys.stderr = sys.__stdout__, sys.__stderr__
        try:
            self._process.start()
        finally:
            sys.stdout, sys.stderr = captured
        threading.Thread(target=self._read, daemon=True, name="baseline").start()

    def want(self, episodes: int) -> None:
        """Train up to the end of episode ``episodes`` (counted from 1)."""
        if episodes > self._wanted:
            self._wanted = episodes
            with contextlib.suppress(OSError, EOFError, ValueError):
                self._conn.send(("want", episodes))

    def curve(self) -> tuple[tuple[int, ...], tuple[float, ...]]:
        """Steps and return of every episode the baseline has finished."""
        with self._lock:
            return tuple(self._steps), tuple(self._rewards)

    def stop(self) -> None:
        with contextlib.suppress(OSError, EOFError, ValueError):
            self._conn.send(("stop", None))
        self._process.join(2)
        if self._process.is_alive():
            self._process.kill()

    def _read(self) -> None:
        while True:
            try:
                kind, value = self._conn.recv()
            except (EOFError, OSError):
                return
            if kind == "episode":
                with self._lock:
                    self._steps.append(int(value[0]))
                    self._rewards.append(float(value[1]))
            elif kind == "error":
                self.error = str(value)
                return


def _child_main(conn: Any, config: dict[str, Any]) -> None:
    """Train the no-rules agent episode by episode, as far as the parent asks."""
    from rdrkit.tui.session import new_kb
    from rdrkit.tui.trainer_factory import make_trainer
    from rdrkit.tui.trainer_process import off_the_terminal

    off_the_terminal()

    try:
        env_id = config["env_id"]
        if config.get("schema") is not None:
            from rdrkit.envs.schemas import PAPER_ENV_IDS, register_schema

            if env_id not in PAPER_ENV_IDS:
                register_schema(config["schema"])
        trainer = make_trainer(
            env_id,
            agent=config["agent"],
            advisor=None,
            seed=config["seed"],
            kb=new_kb(env_id),
            retention=config["retention"],
        )
        wanted = 0
        while True:
            if wanted <= len(trainer.episode_steps) or conn.poll():
                kind, value = conn.recv()  # waits here once level with the taught agent
                if kind == "stop":
                    return
                wanted = max(wanted, int(value))
                continue
            start = trainer.episode
            while trainer.episode == start:  # one episode
                trainer.step()
            conn.send(("episode", (trainer.episode_steps[-1], trainer.episode_rewards[-1])))
    except (EOFError, OSError):
        return
    except Exception as exc:  # shown in the parent's UI
        with contextlib.suppress(OSError, ValueError):
            conn.send(("error", f"{type(exc).__name__}: {exc}"))
