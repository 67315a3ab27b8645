"""What the teaching session's per-rule telemetry shows for the demo's two correct rules.

Drives the session's own trainer (``rdrkit.tui.trainer_factory.make_trainer``) with the
demo's simulated user (``rules:mc_full``: ``velocity < 0 : GO LEFT``, else ``GO RIGHT``, both
correct) and the session's ``Telemetry``, fed as the session feeds it, no TUI. Prints, per
rule, at the episodes asked for: the follow gain (mean return after following minus after
passing it by, with both counts), the trial comparison (``--retention trial``) and the
Q-margin.

    python benchmarks/teach_telemetry.py [--seed 0] [--retention floor] [--at 10,60]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout, no install needed

MC = "rdrkit/MountainCar-v0"


class _Seen:
    """The simulated user, remembering the last opportunity (as the session's advisor does)."""

    def __init__(self, user: Any) -> None:
        self.user = user
        self.name = getattr(user, "name", "demo")
        self.last: Any = None

    def __getattr__(self, name: str) -> Any:  # kind, persistent, ...: the user's own
        return getattr(self.user, name)

    def advise(self, opportunity: Any) -> Any:
        self.last = opportunity
        return self.user.advise(opportunity)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--retention", default="floor")
    ap.add_argument("--at", default="10,60")
    ap.add_argument("--user", default="rules:mc_full")
    ap.add_argument("--words", action="store_true", help="also the rule browser's words for each rule")
    args = ap.parse_args()
    at = sorted(int(x) for x in args.at.split(","))

    from rdrkit.agents.rdr_model import initial_kb
    from rdrkit.envs.schemas import schema_for
    from rdrkit.tui.highlight import rule_line
    from rdrkit.tui.telemetry import Telemetry, advice_margin, gain_cell, margin_words
    from rdrkit.tui.trainer_factory import make_demo_user, make_trainer

    advisor = _Seen(make_demo_user(args.user, MC, args.seed))
    kb = initial_kb(MC)
    trainer = make_trainer(MC, agent="rdr", advisor=advisor, seed=args.seed, kb=kb, retention=args.retention)
    telemetry = Telemetry()
    schema = schema_for(MC)
    print(f"seed {args.seed}, retention {args.retention}, user {args.user}")
    while trainer.episode < at[-1]:
        before = trainer.episode
        record = trainer.step()
        if advisor.last is not None:
            telemetry.on_step(
                advisor.last,
                record.chosen_by == "advice",
                float(record.reward),
                trainer.episode != before,
                trainer.kb.no_advice,
                advice_margin(trainer, advisor.last, schema),
                getattr(trainer, "trials", None),
            )
        if trainer.episode != before and trainer.episode in at:
            last = trainer.episode_steps[-10:]
            print(
                f"\nafter episode {trainer.episode} (its last {len(last)}: {sum(last) / len(last):.1f} steps each)"
            )
            for path, node in trainer.kb.nodes():
                f = telemetry.figures().get(path)
                if f is None:
                    continue
                rule = rule_line(node.condition, node.conclusion).plain
                print(
                    f"  {path:3} {rule:28} fired {f.fired:6} followed {f.followed:6}"
                    f" | after following {_r(f.mean_return)} ({f.finished} firings, {f.on_episodes} ep)"
                    f" after passing by {_r(f.mean_return_off)} ({f.off_finished} firings, {f.off_episodes} ep)"
                    f" | follow gain {gain_cell(f) or 'n/a'}"
                    f" | trial on {_r(f.trial_on)} ({f.trial_on_episodes}) off {_r(f.trial_off)}"
                    f" ({f.trial_off_episodes})"
                    f" | Q margin {_r(f.margin, 3)}"
                )
                if args.words:
                    print(f"      {margin_words(f, node.conclusion)}")


def _r(x: float | None, n: int = 1) -> str:
    return "n/a" if x is None else f"{x:.{n}f}"


if __name__ == "__main__":
    main()
