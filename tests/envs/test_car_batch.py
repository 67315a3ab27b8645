"""The NumPy car batch equals the pymunk car: geometry, episodes, resets, compaction."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import SyncVectorEnv
from hypothesis import given, settings
from hypothesis import strategies as st

import rdrkit  # noqa: F401  (registers the environments)
from rdrkit.envs import SelfDrivingCarBatch, SelfDrivingCarEnv, SelfDrivingCarVectorEnv
from rdrkit.envs.schemas import SELF_DRIVING_CAR_ID as ID
from tests.profiles import examples


def test_geometry_equals_pymunk_on_random_poses():
    """Collision and all eight sensors, at 20,000 poses over the whole map (walls included).

    Also pymunk's own two ways: separate queries, and ``probe``'s nearest-obstacle shortcut.
    """
    rng = np.random.default_rng(0)
    n = 20_000
    batch = SelfDrivingCarBatch([0] * n)
    batch.reset()
    batch.x, batch.y = rng.uniform(-1, 81, n), rng.uniform(-1, 51, n)
    batch.heading = rng.integers(0, 72, n)
    batch._sense(np.ones(n, dtype=bool))
    env = batch.spec_env
    crashed = lit = 0
    for i in range(n):
        k = int(batch.heading[i])
        env.track.place(batch.x[i], batch.y[i], env.angles[k])
        assert env.track.collides() == batch.crashed[i]
        sensors = env.track.read_sensors(batch.x[i], batch.y[i], env._cos[k], env._sin[k])
        assert sensors == batch.lit[i].tolist()
        probed = env.track.probe(batch.x[i], batch.y[i], env.angles[k], env._cos[k], env._sin[k])
        assert probed == (batch.crashed[i], sensors)  # the shortcut the pymunk env steps with
        crashed += batch.crashed[i]
        lit += sum(sensors)
    assert 0.2 * n < crashed < 0.8 * n and lit > n  # both outcomes well represented


@pytest.mark.parametrize("kwargs", [{}, {"start_velocity": None}, {"terminate_on_collision": False}])
def test_vector_env_equals_sync_vector_env_over_pymunk(kwargs):
    n, cap = 24, 400
    ours = gym.make_vec(ID, num_envs=n, max_episode_steps=cap, **kwargs)
    assert isinstance(ours, SelfDrivingCarVectorEnv)
    theirs = SyncVectorEnv([lambda: gym.make(ID, max_episode_steps=cap, **kwargs) for _ in range(n)])
    o1, _ = ours.reset(seed=5)
    o2, _ = theirs.reset(seed=5)
    assert o1.tobytes() == o2.tobytes()
    rng = np.random.default_rng(2)
    crashes = truncations = 0
    for _ in range(1200):
        actions = rng.integers(0, 5, n)
        o1, r1, te1, tr1, _ = ours.step(actions)
        o2, r2, te2, tr2, _ = theirs.step(actions)
        assert o1.tobytes() == o2.tobytes()
        assert r1.dtype == r2.dtype and r1.tolist() == r2.tolist()
        assert te1.tolist() == te2.tolist() and tr1.tolist() == tr2.tolist()
        crashes += int((r1 == -100).sum())
        truncations += int(tr1.sum())
    assert crashes > 200
    if kwargs.get("terminate_on_collision") is False:
        assert truncations == 2 * n  # no crash ends an episode: cut at 400 steps, twice (+1 reset step)


def test_reset_mask_and_reseeding():
    env = gym.make_vec(ID, num_envs=4)
    first, _ = env.reset(seed=[1, 2, 3, 4])
    again, _ = env.reset(seed=[1, 2, 3, 4])
    assert first.tobytes() == again.tobytes()
    single = SelfDrivingCarEnv()
    assert single.reset(seed=3)[0].tobytes() == first[2].tobytes()
    env.step(np.array([0, 0, 0, 0]))
    before = env.unwrapped.batch.x.copy()
    env.reset(options={"reset_mask": np.array([False, True, False, False])})
    after = env.unwrapped.batch.x
    assert after[0] == before[0] and after[1] != before[1]


def test_batch_compaction_keeps_each_car_its_own_episode():
    seeds = [10, 11, 12, 13, 14]
    batch = SelfDrivingCarBatch(seeds, max_steps=[50, 60, 70, 80, 90])
    envs = [SelfDrivingCarEnv() for _ in seeds]
    obs = batch.reset()
    for e, s, o in zip(envs, seeds, obs, strict=False):
        assert e.reset(seed=s)[0].tobytes() == o.tobytes()
    rng = np.random.default_rng(4)
    alive = list(range(len(seeds)))
    for t in range(300):
        actions = rng.integers(0, 5, len(alive))
        obs, reward, terminated, truncated = batch.step(actions)
        for j, i in enumerate(alive):
            o, r, te, _, _ = envs[i].step(int(actions[j]))
            assert (o.tobytes(), r, te) == (obs[j].tobytes(), reward[j], terminated[j])
        done = terminated | truncated
        if t == 20:  # the second and fourth runs end early: drop them
            keep = np.array([True, False, True, False, True])
            batch.compact(keep)
            alive = [i for i, k in zip(alive, keep, strict=False) if k]
            done = done[keep]
        if done.any():
            obs = batch.reset_done(obs, done)
            for j in np.flatnonzero(done):
                assert envs[alive[j]].reset()[0].tobytes() == obs[j].tobytes()
    assert batch.n == 3


def test_batch_rejects_bad_actions_and_step_before_reset():
    batch = SelfDrivingCarBatch([0, 1])
    with pytest.raises(ValueError, match="call reset"):
        batch.reset_done(None, np.array([True, False]))
    batch.reset()
    with pytest.raises(ValueError, match=r"actions in 0\.\.4"):
        batch.step(np.array([0, 5]))


def _circle_fits(velocity: float) -> bool:
    """Whether some start (on a 0.5 m grid) lets the car turn left a full circle unharmed."""
    xs, ys = np.meshgrid(np.arange(1.0, 79.0, 0.5), np.arange(1.0, 49.0, 0.5))
    n = xs.size
    batch = SelfDrivingCarBatch([0] * n)
    batch.rngs = []  # poses are set by hand: no start is drawn
    batch.x, batch.y = xs.ravel().copy(), ys.ravel().copy()
    batch.heading[:] = 0
    batch.velocity[:] = velocity
    ever = np.zeros(n, dtype=bool)
    turn_left = np.full(n, 2)
    for _ in range(72):
        _, _, terminated, _ = batch.step(turn_left)
        ever |= terminated
    return not ever.all()


@pytest.mark.parametrize("velocity, fits", [(2.5, True), (3.0, False), (5.0, False)])
def test_an_unobstructed_circle_exists_only_at_low_speed(velocity, fits):
    """The paper's map property: circling is safe in the open areas, but only slowly."""
    assert _circle_fits(velocity) == fits


@settings(max_examples=examples(0.8))
@given(
    seed=st.integers(0, 2**32 - 1),
    actions=st.lists(st.integers(0, 4), min_size=1, max_size=400),
    random_start=st.booleans(),
)
def test_one_car_batch_equals_the_pymunk_env_for_any_actions(seed, actions, random_start):
    kwargs = {"start_velocity": None} if random_start else {}
    env = SelfDrivingCarEnv(**kwargs)
    batch = SelfDrivingCarBatch([seed], **kwargs)
    assert env.reset(seed=seed)[0].tobytes() == batch.reset()[0].tobytes()
    for a in actions:
        obs, reward, terminated, _, _ = env.step(a)
        b_obs, b_reward, b_terminated, _ = batch.step(np.array([a]))
        assert (obs.tobytes(), reward, terminated) == (b_obs[0].tobytes(), b_reward[0], b_terminated[0])
        if terminated:
            assert env.reset()[0].tobytes() == batch.reset_done(b_obs, b_terminated)[0].tobytes()
