"""Schemas for gymnasium's own environments: from the spaces, the catalogue, a names file, a header."""

from __future__ import annotations

import numpy as np
import pytest

from rdrkit.cli import main
from rdrkit.envs import discretiser
from rdrkit.envs.catalogue import GYM_IDS
from rdrkit.envs.schemas import register_schema, schema_for, schema_from_header
from rdrkit.envs.spaces import load_names, schema_from_env
from rdrkit.errors import RdrkitError, RdrValueError
from rdrkit.syntax import parse

FIVE = ["CartPole-v1", "Acrobot-v1", "MountainCar-v0", "FrozenLake-v1", "Taxi-v3"]


@pytest.mark.parametrize("env_id", GYM_IDS)
def test_the_catalogue_matches_the_live_spaces(env_id):
    assert schema_for(env_id) == schema_from_env(env_id)


def test_cartpole_names_ranges_and_bins():
    s = schema_for("CartPole-v1")
    assert s.feature_names == ("cart-position", "cart-velocity", "pole-angle", "pole-angular-velocity")
    assert s.conclusion_names == ("PUSH LEFT", "PUSH RIGHT", "EXPLORE")
    assert (s.features[0].low, s.features[0].high) == (-4.8, 4.8)
    assert (s.features[1].low, s.features[1].high) == (-3.0, 3.0)  # a working range: the space is unbounded
    assert discretiser("CartPole-v1").n_states == 1 * 1 * 12 * 28


def test_taxi_decodes_as_gymnasium_encodes():
    import gymnasium

    import rdrkit  # noqa: F401  (registers Taxi-v3)

    env = gymnasium.make("Taxi-v3").unwrapped
    s = schema_for("Taxi-v3")
    for state in (0, 1, 77, 328, 499):
        assert tuple(s.observation_values(state)) == tuple(float(v) for v in env.decode(state))
    assert [discretiser("Taxi-v3").index(i) for i in (0, 328, 499)] == [0, 328, 499]
    assert s.case_from_observation(np.int64(328))["passenger"] == "yellow"  # code 2, by name


def test_frozen_lake_is_row_and_column():
    s = schema_for("FrozenLake-v1")
    assert s.case_from_observation(6).as_dict() == {"row": 1.0, "col": 2.0}
    assert [discretiser("FrozenLake-v1").index(i) for i in range(16)] == list(range(16))


@pytest.mark.parametrize("env_id", FIVE)
def test_the_schema_command_prints_a_header_that_reads_back(env_id, capsys):
    assert main(["schema", "--env", env_id]) == 0
    kb = parse(capsys.readouterr().out)
    assert kb.root is None and kb.header.env == env_id
    assert schema_from_header(kb.header) == schema_for(env_id)


def test_an_env_without_a_table_gets_default_names(tmp_path):
    s = schema_from_env("CliffWalking-v1", None)
    assert s.feature_names == ("row", "col")  # the catalogue's
    names = tmp_path / "names.toml"
    names.write_text(
        'features = ["a", "b", "c", "d"]\nactions = ["L", "R"]\n[ranges]\nb = [-1, 1]\n[bins]\nc = 5\n'
    )
    named = schema_from_env("CartPole-v1", load_names(names))
    assert named.feature_names == ("a", "b", "c", "d")
    assert (named.features[1].low, named.features[1].high, named.features[2].bins) == (-1.0, 1.0, 5)
    assert named.conclusion_names == ("L", "R", "EXPLORE")


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('features = ["a"]\n', "4 components, but 1 feature names"),
        ('actions = ["push left"]\n', "is not a conclusion"),
        ("[bins]\nq = 0\n", "whole number"),
        ("colour = 1\n", "unknown key 'colour'"),
        ("features = [\n", "not valid TOML"),
    ],
)
def test_a_bad_names_file_is_a_clear_error(tmp_path, text, message):
    names = tmp_path / "names.toml"
    names.write_text(text)
    with pytest.raises(RdrValueError, match=message):
        schema_from_env("CartPole-v1", load_names(names))


@pytest.mark.parametrize(
    ("env_id", "message"),
    [("Pendulum-v1", "needs? a Discrete|rules need a Discrete")],
)
def test_unsupported_spaces_say_why(env_id, message):
    with pytest.raises(RdrValueError, match=message):
        schema_for(env_id)


def test_a_header_registers_its_own_names():
    kb = parse(
        "@env CliffWalking-v1\n"
        "@feature y number [0, 3] {0, 1, 2, 3}\n@feature x number [0, 11] bins=12\n"
        "@conclusion N -> 0\n@conclusion E -> 1\n@conclusion S -> 2\n@conclusion W -> 3\n"
    )
    schema = schema_from_header(kb.header)
    register_schema(schema)
    try:
        assert schema_for("CliffWalking-v1").feature_names == ("y", "x")
        assert discretiser("CliffWalking-v1").index(np.array([3.0, 11.0])) == 3 * 12 + 11
    finally:
        from rdrkit.envs import schemas

        schemas._REGISTERED.pop("CliffWalking-v1")
    with pytest.raises(RdrValueError, match="built-in schema"):
        register_schema(schema.__class__("rdrkit/MountainCar-v0", schema.features, schema.conclusions))


def test_the_schema_command_refuses_what_it_cannot_do(capsys):
    assert main(["schema", "--env", "CartPol-v1"]) == 2
    assert "did you mean 'CartPole-v1'?" in capsys.readouterr().err
    assert main(["schema", "--env", "rdrkit/MountainCar-v0", "--names", "x.toml"]) == 2
    assert "built-in schema" in capsys.readouterr().err


def test_the_paper_envs_keep_their_schemas_and_discretisers():
    assert schema_for("rdrkit/MountainCar-v0").feature_names == ("position", "velocity")
    assert discretiser("rdrkit/MountainCar-v0").n_states == 400
    assert discretiser("rdrkit/SelfDrivingCar-v0").n_states == 2304


OWN = "tests.envs.corridor_env:Corridor-v0"


def test_an_env_of_ones_own_by_module_and_id(tmp_path, capsys):
    import tests.envs.corridor_env  # noqa: F401  (from Python: imported by the program itself)

    assert schema_for(OWN).feature_names == ("x0",)
    names = tmp_path / "names.toml"
    names.write_text('features = ["cell"]\nactions = ["BACK", "FORWARD"]\n[bins]\ncell = 10\n')
    assert main(["schema", "--env", OWN, "--names", str(names)]) == 0
    kb_file = tmp_path / "corridor.rdr"
    kb_file.write_text(capsys.readouterr().out + "IF TRUE : EXPLORE\n  IF cell < 9 : FORWARD\n")
    try:
        # validate reads the header's own names for an env that is not the paper's
        assert main(["validate", str(kb_file), "--env", OWN, "--states", "50"]) == 0
        assert "50 states" in capsys.readouterr().out
        assert schema_for(OWN).feature_names == ("cell",)
    finally:
        from rdrkit.envs import schemas

        schemas._REGISTERED.pop(OWN, None)
    with pytest.raises(RdrValueError, match="only when you name it on the command line"):
        schema_for("no_such_module:X-v0")
    from rdrkit.envs.modules import name_on_command_line

    name_on_command_line("no_such_module:X-v0")
    with pytest.raises(RdrValueError, match="cannot import 'no_such_module'"):
        schema_for("no_such_module:X-v0")


def test_a_names_file_that_is_not_utf8_or_not_a_file_is_a_clear_error(tmp_path):
    names = tmp_path / "names.toml"
    names.write_bytes(b"\xff\xfe features")
    with pytest.raises(RdrValueError, match="not UTF-8 text"):
        load_names(names)
    with pytest.raises(RdrkitError, match="not a regular file"):
        load_names("/dev/zero")  # bounded: never reads a device to the end


def test_a_names_file_names_the_categories_of_a_discrete_component(tmp_path):
    names = tmp_path / "names.toml"
    names.write_text(
        'features = ["cell"]\n[categories]\ncell = '
        + str([f"c{i}" for i in range(16)]).replace("'", '"')
        + "\n"
    )
    s = schema_from_env("FrozenLake-v1", load_names(names))
    (cell,) = s.features
    assert cell.type == "category" and cell.categories[5] == "c5"
    assert s.case_from_observation(5)["cell"] == "c5"
    wrong = tmp_path / "wrong.toml"
    wrong.write_text('features = ["cell"]\n[categories]\ncell = ["a", "b"]\n')
    with pytest.raises(RdrValueError, match="16 values from 0, but 2 category names"):
        schema_from_env("FrozenLake-v1", load_names(wrong))
    bad = tmp_path / "bad.toml"
    bad.write_text('[categories]\ncell = ["A"]\n')
    with pytest.raises(RdrValueError, match="category names"):
        load_names(bad)


def test_blackjack_is_one_feature_per_component():
    s = schema_for("Blackjack-v1")
    assert s.feature_names == ("player-sum", "dealer-card", "usable-ace")
    assert s.case_from_observation((14, 10, 1)).as_dict() == {
        "player-sum": 14.0,
        "dealer-card": 10.0,
        "usable-ace": True,
    }
