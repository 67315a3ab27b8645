"""The environment schemas: names, cases, the conclusion <-> action mapping, purity."""

import subprocess
import sys

import pytest

from rdrkit.envs.schemas import (
    ENV_IDS,
    SENSOR_NAMES,
    schema_for,
)
from rdrkit.errors import RdrValueError

MC, CAR = "rdrkit/MountainCar-v0", "rdrkit/SelfDrivingCar-v0"


def test_known_ids():
    assert ENV_IDS == (MC, CAR)


def test_mountain_car_names_and_actions():
    s = schema_for(MC)
    assert s.feature_names == ("position", "velocity")
    assert [(c.name, c.action) for c in s.conclusions] == [
        ("GO LEFT", 0),
        ("DO NOTHING", 1),
        ("GO RIGHT", 2),
    ]
    assert (s.features[0].low, s.features[0].high) == (-1.2, 0.6)
    assert (s.features[1].low, s.features[1].high) == (-0.07, 0.07)


def test_car_names_and_actions():
    s = schema_for(CAR)
    assert s.feature_names == SENSOR_NAMES + ("velocity",)
    assert {"left", "right", "left-front-close", "right-front-close"} <= set(SENSOR_NAMES)
    assert all(f.type == "bool" for f in s.features[:8])
    assert s.features[8].values == (1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0)
    assert s.conclusion_names == (
        "ACCELERATE",
        "DECELERATE",
        "TURN LEFT",
        "TURN RIGHT",
        "DO NOTHING",
        "EXPLORE",
    )
    # 2^8 sensor patterns x 9 velocities x 5 actions, as the paper counts
    assert 2**8 * len(s.features[8].values) * s.n_actions == 11520


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_action_conclusion_round_trip(env_id):
    s = schema_for(env_id)
    for action in range(s.n_actions):
        assert s.action_of(s.conclusion_of(action)) == action
    assert s.action_of("EXPLORE") is None
    with pytest.raises(RdrValueError):
        s.conclusion_of(s.n_actions)


def test_unknown_conclusion_suggests():
    with pytest.raises(RdrValueError, match="did you mean 'GO RIGHT'"):
        schema_for(MC).action_of("GO RIHGT")


def test_unknown_env_suggests():
    with pytest.raises(RdrValueError, match="did you mean 'rdrkit/MountainCar-v0'"):
        schema_for("rdrkit/MountainCar-v1")
    with pytest.raises(ValueError, match="known: rdrkit/MountainCar-v0"):
        schema_for("NoSuchThing-v9")
    # gymnasium's own Mountain Car is a generic environment now, with its own 200-step cap
    assert schema_for("MountainCar-v0").env_id == "MountainCar-v0"


def test_header_declares_schema_and_no_advice():
    h = schema_for(CAR).header()
    assert h.env == CAR
    assert h.feature("left-front-close").type == "bool"
    assert h.conclusion("TURN LEFT").action == 2
    assert h.conclusion("EXPLORE").action is None
    assert h.no_advice_conclusion == "EXPLORE"


def test_case_from_observation_types():
    case = schema_for(CAR).case_from_observation([1, 0, 0, 1, 0, 0, 1, 0, 2.5])
    assert case["front"] is True and case["front-close"] is False
    assert case["left"] is True and case["right"] is False
    assert case["velocity"] == 2.5 and isinstance(case["velocity"], float)
    mc = schema_for(MC).case_from_observation((-0.5, 0.01))
    assert list(mc.items()) == [("position", -0.5), ("velocity", 0.01)]
    with pytest.raises(RdrValueError, match="expected an observation of 2 values"):
        schema_for(MC).case_from_observation([0.1])


def test_schemas_import_neither_numpy_nor_gymnasium():
    code = (
        "import sys, rdrkit.envs.schemas, rdrkit.envs; "
        "bad = {'numpy', 'gymnasium', 'pymunk'} & set(sys.modules); print(sorted(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
