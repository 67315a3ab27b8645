"""Every registered rdrkit environment passes gymnasium's checker and is deterministic."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import rdrkit  # noqa: F401  (registers the environments)
from rdrkit.envs import ENV_IDS, register_envs, schema_for

REGISTERED = sorted(k for k in gym.registry if k.startswith("rdrkit/"))


def test_register_envs_is_idempotent():
    before = {k: v for k, v in gym.registry.items() if k.startswith("rdrkit/")}
    register_envs()
    register_envs()
    after = {k: v for k, v in gym.registry.items() if k.startswith("rdrkit/")}
    assert after == before and set(REGISTERED) == set(ENV_IDS)


@pytest.mark.parametrize("env_id", REGISTERED)
def test_check_env(env_id):
    check_env(gym.make(env_id).unwrapped, skip_render_check=True)


@pytest.mark.parametrize("env_id", REGISTERED)
def test_seeded_rollout_is_deterministic(env_id):
    def rollout(seed):
        env = gym.make(env_id)
        env.action_space.seed(seed)
        obs, _ = env.reset(seed=seed)
        trace = [obs.tobytes()]
        for _ in range(400):
            obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
            trace.append((obs.tobytes(), reward, terminated, truncated))
            if terminated or truncated:
                trace.append(env.reset()[0].tobytes())
        return trace

    assert rollout(7) == rollout(7)
    assert rollout(7) != rollout(8)


@pytest.mark.parametrize("env_id", REGISTERED)
def test_observations_match_schema(env_id):
    env = gym.make(env_id)
    schema = schema_for(env_id)
    obs, _ = env.reset(seed=0)
    assert env.observation_space.shape == (len(schema.features),)
    assert env.action_space.n == schema.n_actions
    case = schema.case_from_observation(obs)
    assert tuple(case) == schema.feature_names
    assert np.allclose([float(v) for v in case.values()], obs)
    assert env_id in ENV_IDS
