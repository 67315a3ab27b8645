"""Trial retention where a user asks for it: ``rdrkit sweep``'s retention axis and ``rdrkit teach``."""

from __future__ import annotations

import io
from dataclasses import replace

import numpy as np
import pytest

from rdrkit.cli import main
from rdrkit.commands import teach
from rdrkit.experiments import ConfigError
from rdrkit.experiments.sweep_config import parse_setting, parse_sweep, setting_specs

SWEEP = """
[sweep]
experiments = ["UQL", "PI-R", "MCRDR-FULL"]
runs = 2
episodes = 3

[axes]
retention = ["ppr", "trial"]
"""


def test_trial_is_a_value_of_the_sweeps_retention_axis_for_the_agents_that_keep_advice():
    config = parse_sweep(SWEEP)
    assert [s.name for s in config.settings] == ["retention=ppr", "retention=trial"]
    trial = {s.name: s.retention for s in config.settings[1].specs}
    assert trial == {"UQL": "ppr", "PI-R": "trial", "MCRDR-FULL": "trial"}  # UQL keeps no advice
    from rdrkit.experiments import paper_specs

    assert {s.retention for s in paper_specs()} == {"ppr"}  # rdrkit reproduce: the paper's PPR
    specs = {s.name: s for s in setting_specs(paper_specs(), parse_setting("retention=trial"))}
    assert specs["PE-P"].retention == specs["SC-RDR"].retention == "trial"
    assert specs["SC-UQL"].retention == "ppr"


def test_a_misspelt_trial_on_the_axis_is_located_with_a_suggestion():
    with pytest.raises(ConfigError) as caught:
        parse_sweep(SWEEP.replace('"trial"', '"trail"'), source="s.toml")
    assert any("did you mean 'trial'" in m for _, m in caught.value.problems), caught.value


@pytest.mark.slow
def test_a_sweep_runs_trial_in_the_compiled_engine_as_the_trainer_does(tmp_path):
    from rdrkit.agents import run_reference
    from rdrkit.experiments.progress import PlainProgress
    from rdrkit.experiments.store import ResultStore
    from rdrkit.experiments.sweep import run_sweep, stored_name

    config = parse_sweep(SWEEP.replace('"UQL", "PI-R", ', ""))
    run_sweep(config, tmp_path / "out", figures=False, progress=PlainProgress(io.StringIO()))
    spec = config.settings[1].specs[0]
    assert spec.retention == "trial"
    key = stored_name(spec)  # the store holds each spec under this name
    stored = ResultStore(tmp_path / "out" / "results", (replace(spec, name=key),)).load(key)
    expected = np.array([run_reference(spec, r).steps[0] for r in range(spec.runs)])
    np.testing.assert_array_equal(stored.steps, expected)
    ppr = np.array([run_reference(replace(spec, retention="ppr"), r).steps[0] for r in range(spec.runs)])
    assert not np.array_equal(expected, ppr)  # the axis's value made a difference


def test_teach_offers_trial_and_it_reaches_the_session(tmp_path, monkeypatch):
    import rdrkit.tui.app
    from tests.tui.helpers import new_kb_file

    assert "trial" in teach.RETENTIONS
    seen: dict = {}

    class FakeApp:
        def __init__(self, session, env, **kw):
            seen.update(kw)

        def run(self):
            return 0

    monkeypatch.setattr(teach, "_no_terminal", lambda: None)
    monkeypatch.setattr(rdrkit.tui.app, "TeachApp", FakeApp)
    assert main(["teach", str(new_kb_file(tmp_path)), "--retention", "trial"]) == 0
    assert seen["retention"] == "trial"


def test_the_sessions_trainer_under_trial_judges_each_taught_rule():
    from rdrkit.tui.session import new_kb
    from rdrkit.tui.trainer_factory import make_trainer
    from tests.agents.test_trial import taught

    mc = "rdrkit/MountainCar-v0"
    assert make_trainer(mc, agent="rdr", advisor=None, seed=0, kb=new_kb(mc), retention="ppr").trials is None
    trainer = make_trainer(mc, agent="rdr", advisor=None, seed=0, kb=taught(), retention="trial")
    assert trainer.knobs.retention == "trial"
    assert trainer.trials is not None and list(trainer.trials.units) == ["T", "TF"]
