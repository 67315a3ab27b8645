"""PPR schedules, epsilon-greedy selection and the Q-learning update."""

from __future__ import annotations

import numpy as np
import pytest

from rdrkit.agents import ExperimentSpec, paper_params, ppr_probability
from rdrkit.agents.ppr import ppr_schedule
from rdrkit.agents.qlearning import epsilon_greedy, q_update
from rdrkit.errors import RdrValueError


def test_multiplicative_ppr_loses_five_percent_of_itself_each_episode() -> None:
    assert ppr_probability(0) == 0.8
    assert ppr_probability(1) == pytest.approx(0.76)
    assert ppr_probability(2) == pytest.approx(0.722)
    assert ppr_probability(99) == pytest.approx(0.8 * 0.95**99)
    assert all(a > b > 0 for a, b in zip(ppr_schedule(100), ppr_schedule(100)[1:], strict=False))


def test_linear_ppr_loses_five_points_each_episode_and_stops_at_zero() -> None:
    assert ppr_probability(1, schedule="linear") == pytest.approx(0.75)
    assert ppr_probability(15, schedule="linear") == pytest.approx(0.05)
    assert ppr_probability(16, schedule="linear") == pytest.approx(0.0)
    assert ppr_probability(40, schedule="linear") == 0.0


def test_unknown_schedule_is_an_error() -> None:
    with pytest.raises(RdrValueError, match="multiplicative"):
        ppr_probability(3, schedule="exponential")
    with pytest.raises(RdrValueError, match="did you mean 'linear'"):
        ExperimentSpec("X", "rdrkit/MountainCar-v0", "pi", "informative-realistic", ppr_schedule="linaer")


def test_paper_parameters() -> None:
    mc, car = paper_params("rdrkit/MountainCar-v0"), paper_params("rdrkit/SelfDrivingCar-v0")
    assert (mc.alpha, mc.gamma, mc.epsilon, mc.max_steps) == (0.25, 0.9, 0.1, 1000)
    assert (car.alpha, car.gamma, car.epsilon, car.max_steps) == (0.1, 0.999, 0.01, 3000)
    spec = ExperimentSpec("X", "rdrkit/MountainCar-v0", "q", alpha=0.5)
    assert spec.resolved().alpha == 0.5 and spec.resolved().gamma == 0.9


def test_greedy_ties_are_broken_by_the_draw() -> None:
    q = np.zeros(3)
    picks = {epsilon_greedy(q, np.array([0.5, 0.0, u, 0.0]), 0.1)[0] for u in (0.1, 0.5, 0.9)}
    assert picks == {0, 1, 2}
    assert epsilon_greedy(np.array([0.0, -1.0, 0.0]), np.array([0.5, 0.0, 0.7, 0.0]), 0.1) == (2, "greedy")
    assert epsilon_greedy(np.array([-1.0, 0.0, -1.0]), np.array([0.05, 0.4, 0.7, 0.0]), 0.1) == (1, "explore")


def test_q_update_bootstraps_except_from_a_terminal_state() -> None:
    q = np.zeros((2, 2))
    q[1] = [3.0, 5.0]
    q_update(q, 0, 1, -1.0, 1, False, 0.5, 0.9)
    assert q[0, 1] == 0.5 * (-1.0 + 0.9 * 5.0)
    q_update(q, 0, 0, -1.0, 1, True, 0.5, 0.9)
    assert q[0, 0] == -0.5
