"""The paper's findings as checks: each decided by the numbers, only when its experiments ran."""

from __future__ import annotations

import io

from rdrkit.experiments import check_findings
from rdrkit.experiments.progress import PlainProgress
from rdrkit.experiments.runner import Chunk, Task
from tests.experiments.conftest import tiny_specs


def entry(user=None, pct=0.0, interactions=0.0, steps=(100.0,), reward=(0.0,)):
    return {
        "user": user,
        "interaction_pct": pct,
        "mean_interactions": interactions,
        "mean_steps": list(steps),
        "mean_reward": list(reward),
        "mean_steps_last_10pct": steps[-1],
    }


def claims(entries):
    return {f.claim: f.holds for f in check_findings(entries)}


def test_only_findings_whose_experiments_ran_are_checked():
    assert check_findings({"UQL": entry()}) == []
    assert list(claims({"UQL": entry(steps=(900, 500)), "PI-R": entry(steps=(300, 200))})) == [
        "PI-R learns faster than unassisted Q-learning early on"
    ]


def test_availability_finding_follows_the_users_table():
    near = {
        "NPI-R": entry("informative-realistic", pct=47.0),
        "NPE-P": entry("evaluative-pessimistic", pct=13.9),
    }
    far = {**near, "NPI-O": entry("informative-optimistic", pct=90.0)}
    key = "non-persistent agents interact at the user's availability"
    assert claims(near)[key] is True and claims(far)[key] is False


def test_persistence_and_rule_findings():
    good = {
        "NPI-R": entry("informative-realistic", pct=47.0),
        "PI-R": entry("informative-realistic", pct=0.5),
        "MCP-FULL": entry(interactions=250),
        "MCRDR-FULL": entry(interactions=2.5),
        "SC-STATE": entry(interactions=230),
        "SC-RDR": entry(interactions=2),
    }
    assert all(claims(good).values()), claims(good)
    bad = {**good, "PI-R": entry("informative-realistic", pct=20.0), "MCRDR-FULL": entry(interactions=60)}
    result = claims(bad)
    assert (
        result["persistent agents interact on a small fraction of the non-persistent agents' steps"] is False
    )
    assert (
        result[
            "rule-based users need a handful of interactions where state-based users need many (Mountain Car)"
        ]
        is False
    )


def test_car_reward_finding():
    key = "the rule-assisted car earns more reward than unassisted Q-learning"
    assert claims({"SC-UQL": entry(reward=(10, 20)), "SC-RDR": entry(reward=(30, 40))})[key] is True
    assert claims({"SC-UQL": entry(reward=(30, 40)), "SC-RDR": entry(reward=(10, 20))})[key] is False


def test_plain_progress_prints_one_line_per_task():
    stream = io.StringIO()
    progress = PlainProgress(stream)
    uql, pir, rdr = tiny_specs(runs=4)
    tasks = [
        Task((Chunk(uql, (0, 1)),)),
        Task((Chunk(uql, (2, 3)), Chunk(pir, (0, 1, 2, 3)), Chunk(rdr, (0,)))),
    ]
    progress.begin(tasks, reused_runs=3, jobs=2)
    for task in tasks:
        progress.started(task)
        progress.finished(task, 0.5)
    lines = stream.getvalue().splitlines()
    assert lines[0] == "computing 9 runs of 3 experiments in 2 batches on 2 processes; 3 finished runs reused"
    assert lines[1].startswith("[1/2") and lines[1].endswith("UQL runs 0-1 (0.5 s)")
    assert lines[2].endswith("UQL, PI-R, MCRDR-FULL (7 runs) (0.5 s)")
    assert "\x1b" not in stream.getvalue()
