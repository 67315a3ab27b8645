"""rdrkit/MountainCar-v0: gymnasium's dynamics, the 1000-step cap, the exact NumPy batch."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import SyncVectorEnv

import rdrkit  # noqa: F401  (registers the environments)
from rdrkit.envs import MountainCarVectorEnv
from rdrkit.envs.policies import push_with_motion
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as ID


def test_single_env_is_gymnasiums_with_1000_step_cap():
    ours, theirs = gym.make(ID), gym.make("MountainCar-v0", max_episode_steps=1000)
    assert ours.spec.max_episode_steps == 1000
    rng = np.random.default_rng(3)
    o1, _ = ours.reset(seed=5)
    o2, _ = theirs.reset(seed=5)
    for _ in range(1000):
        assert o1.tobytes() == o2.tobytes()
        a = int(rng.integers(3))
        o1, r1, te1, tr1, _ = ours.step(a)
        o2, r2, te2, tr2, _ = theirs.step(a)
        assert (r1, te1, tr1) == (r2, te2, tr2)
        if te1 or tr1:
            break
    assert tr1 and not te1  # a random walk does not climb the hill in 1000 steps


def _gym_batch(n, max_steps):
    return SyncVectorEnv([lambda: gym.make("MountainCar-v0", max_episode_steps=max_steps) for _ in range(n)])


@pytest.mark.parametrize("max_steps", [1000, 120])
def test_batch_equals_gymnasium_step_for_step(max_steps):
    """Same seeds, same actions: bit-equal observations, rewards and flags, resets included.

    Half the cars act at random (they never reach the goal: truncated); the other half
    mostly push with the motion (they reach it: terminated), with random actions mixed in
    so that every action is exercised everywhere.
    """
    # At the 1000-step cap, 2100 steps truncate the random half twice (and step on after the
    # second reset); at 120, 900 steps are seven episodes a car and 82 goals, against 50 needed.
    n, steps = 64, (2100 if max_steps == 1000 else 900)
    ours = gym.make_vec(ID, num_envs=n, max_episode_steps=max_steps)
    assert isinstance(ours, MountainCarVectorEnv)
    theirs = _gym_batch(n, max_steps)
    rng = np.random.default_rng(11)
    o1, _ = ours.reset(seed=100)
    o2, _ = theirs.reset(seed=100)
    assert o1.tobytes() == o2.tobytes()
    noise = np.where(np.arange(n) < n // 2, 1.0, 0.1)
    terminated = truncated = 0
    for _ in range(steps):
        random = rng.integers(0, 3, size=n)
        actions = np.where(rng.random(n) < noise, random, push_with_motion(o1))
        o1, r1, te1, tr1, _ = ours.step(actions)
        o2, r2, te2, tr2, _ = theirs.step(actions)
        assert o1.dtype == o2.dtype == np.float32
        assert o1.tobytes() == o2.tobytes()
        assert r1.dtype == r2.dtype and r1.tolist() == r2.tolist()
        assert te1.tolist() == te2.tolist() and tr1.tolist() == tr2.tolist()
        terminated += int(te1.sum())
        truncated += int(tr1.sum())
    assert terminated > 50 and truncated >= n // 2


def test_batch_reset_options_match_gymnasium():
    n = 5
    ours, theirs = gym.make_vec(ID, num_envs=n, max_episode_steps=4), _gym_batch(n, 4)
    opts = {"low": -1.0, "high": 0.0}
    o1, _ = ours.reset(seed=[3, 1, 4, 1, 5], options=dict(opts))
    o2, _ = theirs.reset(seed=[3, 1, 4, 1, 5], options=dict(opts))
    assert o1.tobytes() == o2.tobytes() and (o1[:, 0] > -0.4).any()
    for _ in range(10):  # autoresets go back to gymnasium's default start range
        o1, *_ = ours.step(np.ones(n, dtype=np.int64))
        o2, *_ = theirs.step(np.ones(n, dtype=np.int64))
        assert o1.tobytes() == o2.tobytes()
    mask = np.array([True, False, True, False, False])
    o1, _ = ours.reset(options={"reset_mask": mask})
    o2, _ = theirs.reset(options={"reset_mask": mask.copy()})
    assert o1.tobytes() == o2.tobytes()


def test_batch_rejects_bad_actions():
    env = gym.make_vec(ID, num_envs=3)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="actions must be 0, 1 or 2"):
        env.step(np.array([0, 3, 1]))
    with pytest.raises(ValueError, match="expected 3 integer actions"):
        env.step(np.array([0, 1]))


def test_push_with_motion_reaches_the_goal_from_every_start():
    """From every start position with zero velocity, along the whole track."""
    starts = np.linspace(-1.2, 0.5, 171)
    env = gym.make_vec(ID, num_envs=starts.size)
    env.reset(seed=0)
    env.unwrapped.position[:] = starts
    obs = np.column_stack([starts, np.zeros_like(starts)]).astype(np.float32)
    reached = np.zeros(starts.size, dtype=bool)
    for _ in range(999):
        obs, _, terminated, truncated, _ = env.step(np.where(reached, 1, push_with_motion(obs)))
        assert not (truncated & ~reached).any()
        reached |= terminated
        if reached.all():
            break
    assert reached.all()


def test_ansi_render_shows_car_and_flag():
    env = gym.make(ID, render_mode="ansi")
    env.reset(seed=0)
    text = env.render()
    assert "@" in text and "F" in text and "x=-0." in text
    assert all(len(line) <= 60 for line in text.splitlines())
