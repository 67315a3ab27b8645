"""rdrkit/SelfDrivingCar-v0: dynamics, rewards, sensors, starts, the reference policy."""

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import rdrkit  # noqa: F401  (registers the environments)
from rdrkit.envs import SelfDrivingCarEnv
from rdrkit.envs.car_track import DEFAULT_SENSORS, Rect, Sensor, Track
from rdrkit.envs.policies import avoid_obstacles
from rdrkit.envs.schemas import SELF_DRIVING_CAR_ID as ID
from rdrkit.envs.self_driving_car import ACCELERATE, DECELERATE, DO_NOTHING, TURN_LEFT, TURN_RIGHT


def _place(env, x, y, heading_deg, velocity=1.0):
    env.x, env.y, env.heading, env.velocity = x, y, int(heading_deg // 5), velocity


def test_registered_with_3000_step_cap():
    env = gym.make(ID)
    assert env.spec.max_episode_steps == 3000
    assert env.observation_space.shape == (9,) and env.action_space.n == 5


def test_random_policy_crashes_and_otherwise_earns_its_velocity():
    env = gym.make(ID)
    env.action_space.seed(1)
    obs, _ = env.reset(seed=1)
    crashes = steps = 0
    while crashes < 20:
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        steps += 1
        assert not truncated
        if terminated:
            assert reward == -100.0 and env.unwrapped.crashed
            crashes += 1
            obs, _ = env.reset()
        else:
            assert reward == obs[8] == env.unwrapped.velocity
            assert not env.unwrapped.crashed
    assert steps < 20 * 500  # a random car crashes within a few hundred steps


def test_velocity_changes_by_half_and_is_clamped():
    env = SelfDrivingCarEnv()
    env.reset(seed=0)
    _place(env, 14.0, 38.0, 0)  # the top-left open area, facing +x
    seen = []
    for action in [DECELERATE] + [ACCELERATE] * 9 + [DO_NOTHING]:
        _obs, reward, *_ = env.step(action)
        seen.append(reward)
        _place(env, 14.0, 38.0, 0, env.velocity)
    assert seen == [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.0, 5.0]


def test_moves_along_heading_and_turns_by_five_degrees():
    env = SelfDrivingCarEnv()
    env.reset(seed=0)
    _place(env, 14.0, 38.0, 90, 2.0)
    env.step(TURN_LEFT)
    assert env.heading * 5 == 95
    assert env.x == pytest.approx(14.0 + 2.0 * 0.3 * math.cos(math.radians(95)))
    assert env.y == pytest.approx(38.0 + 2.0 * 0.3 * math.sin(math.radians(95)))
    for _ in range(20):
        env.step(TURN_RIGHT)
    assert env.heading * 5 == 355  # wraps around, no drift


def test_sensors_see_a_wall_ahead_at_their_distance():
    """Facing the left area's outer wall (x = 1) from the right, the front sensors light in turn."""
    env = SelfDrivingCarEnv()
    env.reset(seed=0)
    lit_at = {}
    for tenth in range(200, 25, -1):
        x = tenth / 10 + 0.05  # off the 0.1 m lattice, so no test lands on a boundary
        _place(env, x + 0.3, 38.0, 180)  # facing -x; the step moves it 0.3 m to x
        obs, _reward, _terminated, *_ = env.step(DO_NOTHING)
        assert env.x == pytest.approx(x)
        for name, value in zip(env.schema.feature_names, obs[:8], strict=False):
            if value and name not in lit_at:
                lit_at[name] = x - 1.0  # the car's distance from the wall
    # a sensor lights when the wall is within its reach: its offset + its 0.3 m radius
    assert lit_at["front"] == pytest.approx(6.25) and lit_at["front-close"] == pytest.approx(3.25)
    assert lit_at["left-front"] == lit_at["right-front"] == pytest.approx(5.25)
    assert lit_at["left-front-close"] == lit_at["right-front-close"] == pytest.approx(2.75)
    assert "left" not in lit_at and "right" not in lit_at  # the car crashed before


def test_side_sensors_rotate_with_the_car():
    env = SelfDrivingCarEnv()
    env.reset(seed=0)
    _place(env, 10.0, 2.5 - 0.3, 90)  # 1.5 m above the bottom wall's face (y = 1), facing up
    obs, *_ = env.step(TURN_RIGHT)  # now facing 85 degrees: the wall is below, behind
    assert not obs[6] and not obs[7]
    _place(env, 10.0, 2.5, 180)  # facing -x: the bottom wall is on the car's left
    obs, *_ = env.step(DO_NOTHING)
    assert obs[6] and not obs[7]
    _place(env, 10.0, 2.5, 0)  # facing +x: the wall is on its right
    obs, *_ = env.step(DO_NOTHING)
    assert obs[7] and not obs[6]


def test_fast_sensor_query_equals_pymunks_public_query():
    track = Track()
    rng = np.random.default_rng(0)
    for _ in range(2000):
        x, y = rng.uniform(-2, 82), rng.uniform(-2, 52)
        r = float(rng.choice([0.0, 0.3, 1.0]))
        assert track._hits((x, y), r) == track._public_hits((x, y), r)
        assert track._nearest((x, y), 5.0) == pytest.approx(track._public_nearest((x, y), 5.0), abs=1e-12)


def test_batched_ray_casts_equal_pymunks_segment_queries():
    env = SelfDrivingCarEnv()
    track = env.track
    rng = np.random.default_rng(1)
    for _ in range(100):
        x, y = rng.uniform(1, 79), rng.uniform(1, 49)
        if track.clearance(x, y, 0.1) < 0.1:
            continue
        ours = track.free_distances(x, y, env._cos_array, env._sin_array, 100.0)
        theirs = [track.free_distance(x, y, a, 100.0) for a in env.angles]
        assert np.allclose(ours, theirs, atol=1e-9)


def test_reset_is_safe_and_faces_the_longest_free_ray():
    env = SelfDrivingCarEnv()
    for seed in range(30):
        obs, _ = env.reset(seed=seed)
        assert env.track.clearance(env.x, env.y, 10.0) >= 3.0
        assert obs[8] == 1.0
        free = [env.track.free_distance(env.x, env.y, a, 100.0) for a in env.angles]
        assert free[env.heading] == pytest.approx(max(free))


def test_start_positions_are_the_uniform_rejection_draws_of_the_env_generator():
    """draw_position scales rng.random() where it once called rng.uniform(0, size): the same
    points from the same draws, and the generator left where uniform would leave it."""
    env = SelfDrivingCarEnv()
    width, height = env.size

    def by_uniform(rng: np.random.Generator) -> tuple[float, float]:
        while True:
            x, y = float(rng.uniform(0.0, width)), float(rng.uniform(0.0, height))
            if env.track.clearance(x, y, env.safe_distance) >= env.safe_distance:
                return x, y

    for seed in range(40):
        ours, theirs = np.random.default_rng(seed), np.random.default_rng(seed)
        assert [env.draw_position(ours) for _ in range(10)] == [by_uniform(theirs) for _ in range(10)]
        assert ours.random() == theirs.random()


def test_compiled_start_headings_equal_the_envs_on_starts_a_grid_and_the_walls():
    from rdrkit.envs.compiled import start_headings

    env = SelfDrivingCarEnv(start_velocity=None)
    rng = np.random.default_rng(3)
    starts = np.array([env.draw_position(rng) for _ in range(300)])
    gx, gy = np.meshgrid(np.linspace(0, env.size[0], 41), np.linspace(0, env.size[1], 27))
    b = env.track._bounds  # the walls' own corners and edges: rays along them divide by zero
    xs = np.concatenate([starts[:, 0], gx.ravel(), b[:, 0], b[:, 2], b[:, 0]])
    ys = np.concatenate([starts[:, 1], gy.ravel(), b[:, 1], b[:, 3], b[:, 3]])
    theirs = env.start_headings(xs, ys)
    ours = start_headings(xs, ys, env._cos_array, env._sin_array, b, math.hypot(*env.size))
    assert len(set(theirs.tolist())) > 10  # the points face many ways
    assert np.array_equal(ours, theirs)


def test_random_start_velocity_option():
    env = SelfDrivingCarEnv(start_velocity=None)
    seen = {float(env.reset(seed=s)[0][8]) for s in range(60)}
    assert len(seen) >= 6 and seen <= {1.0 + 0.5 * i for i in range(9)}


def test_without_termination_a_collision_restarts_the_car():
    env = SelfDrivingCarEnv(terminate_on_collision=False)
    env.reset(seed=0)
    _place(env, 2.0, 38.0, 180, 5.0)
    obs, reward, terminated, truncated, _ = env.step(DO_NOTHING)
    assert reward == -100.0 and not terminated and not truncated
    assert obs[8] == 1.0 and env.track.clearance(env.x, env.y, 10.0) >= 3.0


def test_avoiding_policy_survives_far_longer_than_random():
    def mean_length(policy, seeds=range(8)):
        env = gym.make(ID)
        env.action_space.seed(0)
        lengths = []
        for seed in seeds:
            obs, _ = env.reset(seed=seed)
            for t in range(1, 3001):  # noqa: B007 (t is the episode length, read after the loop)
                obs, _, terminated, truncated, _ = env.step(policy(obs))
                if terminated or truncated:
                    break
            lengths.append(t)
        return float(np.mean(lengths))

    env = gym.make(ID)
    random_length = mean_length(lambda obs: env.action_space.sample())
    assert mean_length(avoid_obstacles) > 10 * random_length


@pytest.mark.parametrize("mode", ["rgb_array", "ansi"])
def test_check_env_with_rendering(mode):
    check_env(gym.make(ID, render_mode=mode).unwrapped)


def test_rgb_render_draws_map_car_and_sensors():
    env = gym.make(ID, render_mode="rgb_array")
    env.reset(seed=0)
    img = env.render()
    assert img.shape == (400, 640, 3) and img.dtype == np.uint8
    colours = {tuple(c) for c in img.reshape(-1, 3)[::7]}
    assert (235, 235, 235) in colours and (40, 90, 230) in colours  # obstacles, car
    assert (60, 200, 90) in colours  # a clear sensor


def test_ansi_render_fits_and_shows_car_and_sensors():
    env = SelfDrivingCarEnv(render_mode="ansi")
    env.reset(seed=0)
    _place(env, 2.8 + 0.3, 38.0, 180)
    env.step(DO_NOTHING)
    text = env.render()
    lines = text.splitlines()
    assert len(lines) == 20 and {len(line) for line in lines} == {60}
    assert "←" in text and "●" in text and "█" in text
    assert lines[-1].startswith("v 1.0 m/s  heading 180°")
    assert "front-close" in lines[-1] or "Fc" in lines[-1]
    small = env.render_ansi(30, 10).splitlines()
    assert len(small) == 10 and {len(line) for line in small} == {30}


def test_rejects_bad_arguments():
    with pytest.raises(ValueError, match="turn_degrees must divide 360"):
        SelfDrivingCarEnv(turn_degrees=7)
    with pytest.raises(ValueError, match="start_velocity"):
        SelfDrivingCarEnv(start_velocity=1.2)
    with pytest.raises(ValueError, match="render_mode"):
        SelfDrivingCarEnv(render_mode="human")
    with pytest.raises(ValueError, match="sensors must be named front, front-close"):
        SelfDrivingCarEnv(sensors=DEFAULT_SENSORS[::-1])


def test_layout_is_data():
    names = [s.name for s in DEFAULT_SENSORS]
    assert names == list(SelfDrivingCarEnv.schema.feature_names[:8])
    walls = (Rect(-10, -10, 90, 1), Rect(-10, 49, 90, 60), Rect(-10, -10, 1, 60), Rect(79, -10, 90, 60))
    wide = tuple(Sensor(s.name, s.forward, 2 * s.left, s.radius) for s in DEFAULT_SENSORS)
    readings = []
    for sensors in (DEFAULT_SENSORS, wide):
        env = SelfDrivingCarEnv(obstacles=walls, sensors=sensors)
        env.reset(seed=0)
        _place(env, 40.0 - 0.3, 3.2, 0)  # 2.2 m above the bottom wall's face, facing +x
        obs, *_ = env.step(DO_NOTHING)
        readings.append(obs[7])  # "right": 1.25 m out by default, 2.5 m in the wide layout
    assert readings == [0.0, 1.0]


@pytest.mark.parametrize("clone", ["pickle", "deepcopy"])
def test_env_can_be_pickled_and_copied(clone):
    import copy
    import pickle

    env = SelfDrivingCarEnv()
    env.reset(seed=4)
    twin = pickle.loads(pickle.dumps(env)) if clone == "pickle" else copy.deepcopy(env)
    assert twin.track.space is not env.track.space
    for action in [0, 0, 2, 2, 4, 3, 1] * 10:
        (o1, *rest1), (o2, *rest2) = env.step(action)[:4], twin.step(action)[:4]
        assert o1.tobytes() == o2.tobytes() and rest1 == rest2
