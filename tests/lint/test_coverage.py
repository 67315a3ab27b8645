"""``validate``'s coverage report: the batch classifier's counts are the engine's, state by state."""

from __future__ import annotations

import pytest

from rdrkit.envs.schemas import schema_for
from rdrkit.lint.coverage import _by_batch, _by_engine, coverage, sample_observations, sample_states
from rdrkit.syntax import bundled_kb, parse

MC, CAR = "rdrkit/MountainCar-v0", "rdrkit/SelfDrivingCar-v0"
# A tree of the shapes the paper's do not have: NOT, OR of ANDs, rules deep on both sides.
MIXED = """
IF 1==1: EXPLORE
  IF position < -0.5: GO LEFT
    IF velocity > 0 OR (position < -1 AND velocity > -0.01): GO RIGHT
      IF NOT velocity < 0.02: DO NOTHING
      IF velocity < -0.03: EXPLORE
    IF velocity >= 0.001: GO RIGHT
  NO FALSE NODE
"""


@pytest.mark.parametrize(
    ("kb", "env"),
    [(bundled_kb("mc_quarter"), MC), (bundled_kb("sc_avoid"), CAR), (parse(MIXED), MC)],
    ids=["mc_quarter", "sc_avoid", "mixed"],
)
def test_batch_counts_equal_the_engine_state_by_state(kb, env):
    obs = sample_observations(env, 400, seed=3)
    by_batch = _by_batch(kb, schema_for(env), obs)
    by_engine = _by_engine(kb, sample_states(env, 400, seed=3))
    assert by_batch == by_engine
    assert list(by_batch.conclusions.items()) == list(by_engine.conclusions.items())  # tie order too
    assert sum(by_batch.evaluated.values()) > 400  # not only the root


def test_a_rule_reading_an_unknown_feature_stops_only_the_states_that_reach_it():
    kb = parse("IF 1==1: EXPLORE\n  IF velocity > 0 AND speed > 3: GO RIGHT\n")
    cov = coverage(kb, MC, 300)
    stopped = sum(case["velocity"] > 0 for case in sample_states(MC, 300))
    assert 0 < cov.failed == stopped < 300 and "no value for feature 'speed'" in (cov.failure or "")
    assert cov.rules[1].evaluated == 300 - stopped and cov.rules[1].fired == 0
