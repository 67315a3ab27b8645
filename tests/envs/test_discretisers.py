"""The tabular discretisers: the paper's 400 Mountain Car states and 2304 car states."""

import numpy as np
import pytest

from rdrkit.envs import discretiser
from rdrkit.envs.schemas import CAR_VELOCITIES


def test_mountain_car_bins():
    d = discretiser("rdrkit/MountainCar-v0")
    assert (d.n_states, d.n_actions) == (400, 3)
    obs = np.array([[-1.2, -0.07], [0.6, 0.07], [-1.2 + 0.09 * 3 + 1e-6, 0.0], [-0.3, -0.0699]])
    # position bin 3, velocity bin 10 (0.0 is the lower edge of the upper half)
    assert d.index(obs).tolist() == [0, 399, 3 * 20 + 10, 10 * 20 + 0]
    assert d.index(np.array([-0.5, 0.0], dtype=np.float32)) == 7 * 20 + 10


def test_mountain_car_covers_every_state_once():
    d = discretiser("rdrkit/MountainCar-v0")
    centres = np.array(
        [[-1.2 + 0.09 * (i + 0.5), -0.07 + 0.007 * (j + 0.5)] for i in range(20) for j in range(20)]
    )
    assert d.index(centres).tolist() == list(range(400))


def test_car_patterns_and_velocities():
    d = discretiser("rdrkit/SelfDrivingCar-v0")
    assert (d.n_states, d.n_actions) == (256 * 9, 5)
    rng = np.random.default_rng(0)
    bits = rng.integers(0, 2, size=(500, 8))
    ranks = rng.integers(0, 9, size=500)
    obs = np.column_stack([bits, np.asarray(CAR_VELOCITIES)[ranks]]).astype(np.float32)
    pattern = bits @ (2 ** np.arange(7, -1, -1))
    assert d.index(obs).tolist() == (pattern * 9 + ranks).tolist()


def test_unknown_env():
    with pytest.raises(ValueError, match="did you mean"):
        discretiser("rdrkit/MountainCar-v1")
