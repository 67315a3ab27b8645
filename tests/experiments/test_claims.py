"""The paper's claims as tests: each decided by a statistical test on per-run numbers, only when its
experiments ran; Holm's correction across a setting; counts by their tolerance."""

from __future__ import annotations

import io

import numpy as np
import pytest

from rdrkit.experiments import CLAIM_IDS, check_claims
from rdrkit.experiments.claims import NOT_DECIDED, construction_claims, missing_claims
from rdrkit.experiments.claims.model import ClaimSpec, decide
from rdrkit.experiments.claims.stats import less, near, similar
from rdrkit.experiments.progress import PlainProgress
from rdrkit.experiments.runner import Chunk, Task
from rdrkit.experiments.summary import per_run_measures
from tests.experiments.conftest import tiny_specs

MEASURES = (
    "steps",
    "steps_early",
    "steps_first_tenth",
    "steps_late",
    "reward",
    "total_steps",
    "max_steps",
    "interactions",
    "interaction_pct",
    "advice_first_tenth",
    "converged_episode",
)


def entry(user=None, env="rdrkit/MountainCar-v0", **per_run):
    """A summary entry whose per-run measures are given (the rest: 30 runs of 100)."""
    runs = {m: list(map(float, per_run.get(m, [100.0] * 30))) for m in MEASURES}
    return {"env": env, "spec": {"max_steps": None}, "user": user, "per_run": runs}


def noisy(mean, sd=1.0, n=30, seed=0):
    return list(np.random.default_rng(seed).normal(mean, sd, n))


def verdicts(entries):
    return {c.id: c.holds for c in check_claims(entries)}


def test_only_claims_whose_experiments_ran_are_checked():
    assert check_claims({"UQL": entry()}) == []
    got = check_claims({"UQL": entry(steps=noisy(700)), "PI-R": entry(steps=noisy(500))})
    assert [c.id for c in got] == ["ppr-beats-uql-throughout"]


def test_every_claim_has_its_source_threshold_and_a_unique_id():
    assert len(CLAIM_IDS) >= 40 and len(set(CLAIM_IDS)) == len(CLAIM_IDS)
    assert "rule-counts-match-paper" not in CLAIM_IDS  # matched by construction: never counted
    assert {d.id for d in NOT_DECIDED}.isdisjoint(CLAIM_IDS) and all(d.needs for d in NOT_DECIDED)


def test_a_welch_p_value_is_the_textbook_one():
    # t = -2 on 8 degrees of freedom: one-sided p = 0.0403 (R: pt(-2, 8))
    test = less([1, 2, 3, 4, 5], [3, 4, 5, 6, 7], "a < b")
    assert test.p_value == pytest.approx(0.040253, abs=1e-5) and test.estimate == -2.0
    assert test.ci95[0] < -2.0 < test.ci95[1] < 0.7 and test.passed


def test_a_difference_within_noise_does_not_hold():
    # the pe-r-beats-uql: 710.7 against 711.6 steps with 5 runs "held" as a point comparison
    entries = {"UQL": entry(steps=noisy(711.6, 20, 5, 1)), "PE-R": entry(steps=noisy(710.7, 20, 5, 2))}
    (claim,) = [c for c in check_claims(entries) if c.id == "pe-r-beats-uql"]
    assert not claim.holds and claim.p_value > 0.05 and claim.verdict == "does not hold"
    entries["PE-R"] = entry(steps=noisy(600, 20, 30, 2))
    entries["UQL"] = entry(steps=noisy(711.6, 20, 30, 1))
    (claim,) = [c for c in check_claims(entries) if c.id == "pe-r-beats-uql"]
    assert claim.holds and claim.p_value < 1e-6 and claim.verdict == "holds"
    assert claim.ci95[0] < claim.estimate < claim.ci95[1] < 0


def test_similar_needs_an_equivalence_test_not_close_means():
    close_but_noisy = similar(noisy(278.5, 60, 10, 1), noisy(278.1, 60, 10, 2), "a ~ b")
    assert abs(close_but_noisy.estimate) < 0.1 * 278 and close_but_noisy.p_value > 0.05
    tight = similar(noisy(278.5, 5, 100, 1), noisy(278.1, 5, 100, 2), "a ~ b")
    assert tight.p_value < 1e-6 and "TOST" in tight.method
    far = similar(noisy(330, 5, 100, 1), noisy(278, 5, 100, 2), "a ~ b")
    assert far.p_value > 0.5
    assert (
        near(noisy(26.8, 0.5, 30), 26.86, "pct").passed and not near(noisy(20, 0.5, 30), 26.86, "pct").passed
    )


def _fixed(claim_id, p):
    from rdrkit.experiments.claims.stats import Test

    return ClaimSpec(
        claim_id,
        (),
        claim_id,
        "section 0",
        "better",
        "-",
        lambda r: [Test("t", "m", 0, (0, 0), p, p <= 0.05)],
    )


def test_holm_corrects_across_the_claims_of_a_setting():
    alone = decide([_fixed("a", 0.03)], {})
    assert alone[0].holds and alone[0].p_holm == 0.03
    together = decide([_fixed("a", 0.03), _fixed("b", 0.02), _fixed("c", 0.001)], {})
    assert [c.p_holm for c in together] == [0.04, 0.04, 0.003]  # Holm: 3 x 0.001, 2 x 0.02, max(.., 0.03)
    assert all(c.holds for c in together)
    many = decide([_fixed(str(i), 0.03) for i in range(3)], {})
    assert not any(c.holds for c in many) and many[0].p_holm == pytest.approx(0.09)


def test_a_composite_claim_takes_its_weakest_comparison():
    entries = {
        "UQL": entry(steps=noisy(700, 20), steps_late=noisy(480, 20)),
        "PI-R": entry(steps=noisy(600, 20), steps_late=noisy(479, 20, seed=3)),
    }
    (claim,) = check_claims(entries)
    assert claim.id == "ppr-beats-uql-throughout" and len(claim.tests) == 2 and not claim.holds
    assert claim.p_value == max(t.p_value for t in claim.tests) and "last tenth" in claim.detail()


PERSISTENT = ("PE-O", "PE-R", "PE-P", "PI-O", "PI-R", "PI-P")


def test_the_majority_claim_needs_four_of_six():
    entries = {"UQL": entry(steps=noisy(700, 10))}
    entries |= {p: entry(steps=noisy(500 if i < 4 else 700, 10, seed=i)) for i, p in enumerate(PERSISTENT)}
    assert verdicts(entries)["majority-persistent-large-gains"] is True
    entries["PI-O"] = entry(steps=noisy(700, 10, seed=9))
    assert verdicts(entries)["majority-persistent-large-gains"] is False


def test_counts_with_their_tolerance_and_the_step_cap():
    car = {"env": "rdrkit/SelfDrivingCar-v0"}
    entries = {n: entry(**car, max_steps=[2999.0] * 30) for n in ("SC-UQL", "SC-STATE", "SC-RDR")}
    assert verdicts(entries)["car-never-3000"] is True
    entries["SC-RDR"] = entry(**car, max_steps=[2000.0] * 29 + [3000.0])
    (claim,) = [c for c in check_claims(entries) if c.id == "car-never-3000"]
    assert not claim.holds and claim.p_value is None and claim.estimate == pytest.approx(1 / 30, abs=1e-4)
    assert 0 < claim.ci95[0] < 1 / 30 < claim.ci95[1] < 0.2  # Wilson's interval of 1 in 30
    assert verdicts({"NPE-O": entry(converged_episode=noisy(21, 3))})["evaluative-converges-episode-20"]
    assert not verdicts({"NPE-O": entry(converged_episode=noisy(40, 3))})["evaluative-converges-episode-20"]


def test_flat_samples_are_decided_exactly():
    limits = ("FULL", "HALF", "QUAR", "MID")
    entries = {f"MCRDR-{k}": entry(interactions=[3.0] * 30) for k in limits}
    entries |= {f"MCP-{k}": entry(interactions=[100.0] * 30) for k in limits}
    (claim,) = [c for c in check_claims(entries) if c.id == "rules-few-interactions-mc"]
    assert claim.holds and claim.p_value == 0.0
    entries["MCP-MID"] = entry(interactions=[10.0] * 30)
    assert not verdicts(entries)["rules-few-interactions-mc"]


def test_matched_by_construction_is_reported_not_counted():
    rules = {"MCRDR-FULL": 2, "MCRDR-HALF": 3, "MCRDR-QUAR": 3, "MCRDR-MID": 3, "SC-RDR": 2}
    entries = {n: entry(interactions=[float(c)] * 30) for n, c in rules.items()}
    assert "rule-counts-match-paper" not in verdicts(entries)
    (claim,) = construction_claims(entries)
    assert claim.id == "rule-counts-match-paper" and claim.verdict == "matched by construction"


def test_claims_missing_an_experiment_say_which():
    missing = missing_claims({"PI-O": entry()})
    assert ("ppr-hurts-accurate-advice", missing[0][1], ("PI-O-NOPPR",)) in missing or any(
        m[0] == "ppr-hurts-accurate-advice" and m[2] == ("PI-O-NOPPR",) for m in missing
    )


def test_per_run_measures_from_runs_by_episodes():
    steps = np.array([[1000.0] * 10 + [200.0] * 90, [150.0] * 100])
    inter = np.zeros_like(steps)
    inter[0, :10] = 30.0
    inter[0, 10:] = 1.0
    m = per_run_measures(steps, -steps, inter)
    assert list(m["steps_late"]) == [200.0, 150.0] and list(m["steps_first_tenth"]) == [1000.0, 150.0]
    assert list(m["converged_episode"]) == [11.0, 1.0]  # the first 5-episode window within 10% of the end
    assert m["advice_first_tenth"][0] == pytest.approx(300 / 390) and m["advice_first_tenth"][1] == 0.0
    assert m["interaction_pct"][0] == pytest.approx(100 * 390 / 28000) and list(m["max_steps"]) == [1000, 150]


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
    dask = io.StringIO()  # on a Dask scheduler the line names it, not a number of local processes
    PlainProgress(dask).begin(tasks, reused_runs=0, jobs="the Dask scheduler at tcp://127.0.0.1:8786")
    assert (
        dask.getvalue()
        == "computing 9 runs of 3 experiments in 2 batches on the Dask scheduler at tcp://127.0.0.1:8786\n"
    )
