"""The retention study's bundled rule users: MC-REVERSED (every rule wrong) and MC-MIXED."""

import numpy as np
import pytest

from rdrkit.agents.optimal import optimal_action
from rdrkit.agents.users import load_user_kb, make_user
from rdrkit.engine import classify
from rdrkit.envs.schemas import schema_for
from rdrkit.syntax import bundled_kb, format_checked
from rdrkit.syntax.bundled import STUDY

MC = "rdrkit/MountainCar-v0"
_SPEEDS = np.linspace(-0.07, 0.07, 29)
SCHEMA = schema_for(MC)


def _cases():
    return [{"position": float(x), "velocity": float(v)} for x in np.linspace(-1.2, 0.6, 7) for v in _SPEEDS]


def test_the_reversed_user_advises_against_the_optimal_action_in_every_state():
    kb = load_user_kb("mc_reversed")
    for case in _cases():
        advice = classify(kb, case).advice
        optimal = optimal_action(MC, case)
        assert advice in ("GO LEFT", "GO RIGHT")
        if case["velocity"] != 0:  # at rest both say GO LEFT (the "else GO LEFT")
            assert SCHEMA.action_of(advice) != optimal  # the reversed rule, everywhere else
        assert advice == ("GO RIGHT" if case["velocity"] < 0 else "GO LEFT")


def test_the_mixed_user_is_right_when_moving_left_and_wrong_when_moving_right():
    kb = load_user_kb("mc_mixed")
    for case in _cases():
        assert classify(kb, case).advice == "GO LEFT"
        right = SCHEMA.action_of("GO LEFT") == optimal_action(MC, case)
        assert right == (case["velocity"] <= 0)


@pytest.mark.parametrize("name", STUDY)
def test_study_users_format_back_to_themselves_and_hand_over_two_rules(name):
    kb = bundled_kb(name)
    assert kb.header.title == name.upper().replace("_", "-")
    format_checked(kb)  # the text reads back as the tree, every comment kept
    user = make_user(f"rules:{name}", MC, persistent=True, rng=np.random.default_rng(0))
    assert user.name == "sim:" + name.upper().replace("_", "-")
    assert len(kb) == 3  # the root and two rules
