"""The paper's claims as checks: each decided by the numbers, only when its experiments ran."""

from __future__ import annotations

import io

from rdrkit.experiments import CLAIM_IDS, check_claims
from rdrkit.experiments.progress import PlainProgress
from rdrkit.experiments.runner import Chunk, Task
from tests.experiments.conftest import tiny_specs


def entry(user=None, pct=0.0, interactions=0.0, steps=(100.0,), reward=(0.0,)):
    return {
        "env": "rdrkit/MountainCar-v0",
        "spec": {"max_steps": None},
        "user": user,
        "interaction_pct": pct,
        "mean_interactions": interactions,
        "mean_steps": list(steps),
        "mean_reward": list(reward),
        "mean_steps_last_10pct": steps[-1],
    }


def claims(entries):
    return {c.id: c.holds for c in check_claims(entries)}


def test_only_claims_whose_experiments_ran_are_checked():
    assert check_claims({"UQL": entry()}) == []
    assert list(claims({"UQL": entry(steps=(900, 500)), "PI-R": entry(steps=(300, 200))})) == [
        "pi-r-faster-early",
        "ppr-beats-uql-throughout",
    ]


def test_the_study_checks_at_least_fifteen_claims_each_with_text_measure_and_threshold():
    assert len(CLAIM_IDS) >= 15 and len(set(CLAIM_IDS)) == len(CLAIM_IDS)
    c = check_claims({"NPI-O": entry(steps=(100, 100)), "PI-O": entry(steps=(105, 105))})[0]
    assert c.id == "npi-o-equals-pi-o" and c.holds and "section" in c.text
    assert c.measure == {"NPI-O all": 100.0, "PI-O all": 105.0} and "10%" in c.threshold


NP_USERS = {
    "NPE-O": ("evaluative-optimistic", 100.0),
    "NPE-R": ("evaluative-realistic", 26.9),
    "NPE-P": ("evaluative-pessimistic", 13.4),
    "NPI-O": ("informative-optimistic", 100.0),
    "NPI-R": ("informative-realistic", 47.3),
    "NPI-P": ("informative-pessimistic", 23.7),
}


def test_availability_and_inverse_interaction_claims():
    near = {n: entry(u, pct=p, interactions=i) for i, (n, (u, p)) in enumerate(NP_USERS.items())}
    got = claims(near)
    assert got["np-interact-at-availability"] is True
    assert got["interactions-rise-as-availability-falls"] is True  # 0 < 1 < 2 and 3 < 4 < 5
    far = {**near, "NPI-O": entry("informative-optimistic", pct=90.0, interactions=9)}
    got = claims(far)
    assert got["np-interact-at-availability"] is False
    assert got["interactions-rise-as-availability-falls"] is False


def test_persistence_and_rule_claims():
    persistent = {f"P{n[2:]}": entry(NP_USERS[n][0], pct=0.5) for n in NP_USERS}
    good = {
        **{n: entry(u, pct=p) for n, (u, p) in NP_USERS.items()},
        **persistent,
        "SC-STATE": entry(interactions=230),
        "SC-RDR": entry(interactions=2),
    }
    got = claims(good)
    assert (
        got["persistent-interact-less"] and got["persistent-under-1pct"] and got["rules-few-interactions-car"]
    )
    bad = {**good, "PI-R": entry("informative-realistic", pct=20.0), "SC-RDR": entry(interactions=60)}
    got = claims(bad)
    assert not got["persistent-interact-less"] and not got["persistent-under-1pct"]
    assert not got["rules-few-interactions-car"]


def test_car_reward_claim():
    key = "car-rules-more-reward"
    assert claims({"SC-UQL": entry(reward=(10, 20)), "SC-RDR": entry(reward=(30, 40))})[key] is True
    assert claims({"SC-UQL": entry(reward=(30, 40)), "SC-RDR": entry(reward=(10, 20))})[key] is False


def test_unsolved_is_measured_against_the_step_cap():
    stuck = {"NPE-P": entry(steps=(1000, 950)), "PE-P": entry(steps=(1000, 920))}
    assert claims(stuck)["pessimistic-evaluative-unsolved"] is True
    stuck["PE-P"] = entry(steps=(1000, 400))
    assert claims(stuck)["pessimistic-evaluative-unsolved"] is False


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
