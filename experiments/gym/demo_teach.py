"""Teach from an empty file in the real teaching session, the demo mode's simulated user answering.

Drives ``rdrkit teach NEW.rdr --env ENV --new --demo rules:KB`` headless (Textual's test
driver, training as fast as it goes) for ``--episodes`` episodes, then prints the episode
lengths by tens of episodes and the mean of the last 100. The threshold for CartPole-v1 was
set before any run: the mean of the last 100 training episodes >= 195 steps (gymnasium's
"solved" bar for CartPole's first version).

    python experiments/gym/demo_teach.py --env CartPole-v1 --kb knowledge_bases/gym/cartpole.rdr
"""

from __future__ import annotations

import argparse
import asyncio
import tempfile
import time
from pathlib import Path

import numpy as np


async def teach(
    env_id: str, kb_path: str, episodes: int, seed: int, out: Path, demo_speed: float = 50.0
) -> list[int]:
    from rdrkit.agents.users import RuleUser, load_user_kb, rule_user_name
    from rdrkit.tui.app import TeachApp
    from rdrkit.tui.session import TeachSession

    session = TeachSession.create(out, env_id, user="demo")
    user = RuleUser(load_user_kb(kb_path), env_id, rule_user_name(kb_path))
    # demo_speed: the simulated user's rules are played through the step-in screen at this
    # pace (1 is about three seconds a rule, for watching; here nobody watches).
    app = TeachApp(
        session, env_id, seed=seed, running=True, speed=None, demo_user=user, demo_speed=demo_speed
    )
    async with app.run_test(size=(100, 32)) as pilot:
        while app.loop is None or app.loop.trainer.episode < episodes:
            await pilot.pause(0.5)
        steps = list(app.loop.trainer.episode_steps[:episodes])
        await pilot.press("q")
    return steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--env", default="CartPole-v1")
    parser.add_argument("--kb", default="knowledge_bases/gym/cartpole.rdr")
    parser.add_argument("--episodes", type=int, default=300)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--demo-speed", type=float, default=50.0, help="the step-in screen's pace (1: watchable)"
    )
    args = parser.parse_args()
    began = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "taught.rdr"
        steps = np.array(
            asyncio.run(teach(args.env, args.kb, args.episodes, args.seed, out, args.demo_speed))
        )
        taught = out.read_text(encoding="utf-8")
    print(f"{args.env}, seed {args.seed}: {len(steps)} episodes in {time.perf_counter() - began:.0f} s")
    for start in range(0, len(steps), 30):
        print(f"  episodes {start + 1}-{start + 30}: mean {steps[start : start + 30].mean():.1f} steps")
    print(f"  last 100 episodes: mean {steps[-100:].mean():.1f} steps")
    print(
        "the taught file:\n"
        + "".join(line + "\n" for line in taught.splitlines() if line.startswith(("IF", " ")))
    )


if __name__ == "__main__":
    main()
