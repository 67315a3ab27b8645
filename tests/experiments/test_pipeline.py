"""The outputs of a run: summary.json schema, CSV, tables, figures; determinism across jobs."""

from __future__ import annotations

import csv
import io
import json
from dataclasses import replace

import jsonschema
import pytest

from rdrkit.experiments import paper_specs, run_experiments
from rdrkit.experiments.paper import PAPER_INTERACTIONS
from rdrkit.experiments.progress import PlainProgress
from rdrkit.experiments.summary import PER_RUN, REQUIRED_KEYS
from tests.experiments.conftest import FAKE_ENGINE, tiny_specs

NAMES = (
    "UQL",
    "NPE-O",
    "NPE-R",
    "NPE-P",
    "NPI-O",
    "NPI-R",
    "NPI-P",
    "PE-O",
    "PE-R",
    "PE-P",
    "PI-O",
    "PI-R",
    "PI-P",
    "PI-R-NOPPR",
    "MCP-FULL",
    "MCP-HALF",
    "MCP-QUAR",
    "MCP-MID",
    "MCRDR-FULL",
    "MCRDR-HALF",
    "MCRDR-QUAR",
    "MCRDR-MID",
    "SC-UQL",
    "SC-STATE",
    "SC-RDR",
)


def summary_schema(runs: int, episodes: int) -> dict:
    """docs/experiments.md: every short name, each with the required fields."""
    per_episode = {"type": "array", "items": {"type": "number"}, "minItems": episodes, "maxItems": episodes}
    entry = {
        "type": "object",
        "required": list(REQUIRED_KEYS),
        "properties": {
            "runs": {"const": runs},
            "episodes": {"const": episodes},
            "mean_interactions": {"type": "number", "minimum": 0},
            "interaction_pct": {"type": "number", "minimum": 0, "maximum": 100},
            "mean_steps": per_episode,
            "mean_reward": per_episode,
            "per_run": {  # one number per run for every measure the claims test
                "type": "object",
                "required": list(PER_RUN),
                "additionalProperties": {
                    "type": "array",
                    "items": {"type": "number"},
                    "minItems": runs,
                    "maxItems": runs,
                },
            },
        },
    }
    return {
        "type": "object",
        "required": ["experiments"],
        "properties": {
            "experiments": {
                "type": "object",
                "required": list(NAMES),
                "additionalProperties": entry,
                "properties": {n: entry for n in NAMES},
            }
        },
    }


def _run(specs, out, **kw):
    kw.setdefault("jobs", 1)
    return run_experiments(specs, out, engine=FAKE_ENGINE, progress=PlainProgress(io.StringIO()), **kw)


@pytest.fixture(scope="module")
def paper_run(tmp_path_factory):
    """Every paper experiment (quick, 2 runs of 3 episodes): the outcome and its directory.

    One run for the tests that read its summary, tables and figures (they only read them).
    """
    out = tmp_path_factory.mktemp("paper")
    specs = tuple(replace(s, runs=2, episodes=3) for s in paper_specs(quick=True))
    return specs, _run(specs, out), out


def test_summary_of_every_paper_experiment_follows_the_schema(paper_run):
    specs, _, tmp_path = paper_run
    summary = json.loads((tmp_path / "summary.json").read_text())
    jsonschema.validate(summary, summary_schema(runs=2, episodes=3))
    assert list(summary["experiments"]) == [s.name for s in specs]
    assert summary["experiments"]["PI-R"]["paper"] == {"mean_interactions": 255, "interaction_pct": "0.01%"}


def test_summary_numbers_follow_their_definitions(tmp_path):
    from tests.experiments.fake_engine import run_batch

    spec = tiny_specs(runs=3, episodes=4, names=("NPI-R",))[0]
    _run((spec,), tmp_path)
    entry = json.loads((tmp_path / "summary.json").read_text())["experiments"]["NPI-R"]
    raw = run_batch(spec, [0, 1, 2])
    assert entry["mean_steps"] == [round(float(v), 4) for v in raw.steps.mean(axis=0)]
    assert entry["mean_interactions"] == round(float(raw.interactions.sum(axis=1).mean()), 3)
    assert entry["interaction_pct"] == round(100 * raw.interactions.sum() / raw.steps.sum(), 5)
    low, high = entry["steps_ci95"]
    assert all(lo <= m <= hi for lo, m, hi in zip(low, entry["mean_steps"], high, strict=False))


def test_results_do_not_depend_on_jobs_or_chunking(tmp_path):
    specs = tiny_specs(runs=5, episodes=4)
    _run(specs, tmp_path / "a", jobs=1, chunk_runs=5)
    _run(specs, tmp_path / "b", jobs=2, chunk_runs=2)
    for name in ("summary.json", "episodes.csv", "tables.md"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes(), name


def test_episodes_csv_is_tidy_one_row_per_episode(tmp_path):
    specs = tiny_specs(runs=3, episodes=4)
    _run(specs, tmp_path)
    rows = list(csv.DictReader((tmp_path / "episodes.csv").open()))
    assert list(rows[0]) == ["experiment", "run", "episode", "steps", "reward", "interactions"]
    assert len(rows) == 3 * 3 * 4
    assert {(r["experiment"], r["run"]) for r in rows} == {(s.name, str(i)) for s in specs for i in range(3)}
    assert sorted({int(r["episode"]) for r in rows}) == [1, 2, 3, 4]
    assert all(int(r["steps"]) >= int(r["interactions"]) >= 0 for r in rows)


def test_tables_put_our_numbers_beside_the_papers(paper_run):
    _, _, tmp_path = paper_run
    tables = (tmp_path / "tables.md").read_text()
    summary = json.loads((tmp_path / "summary.json").read_text())["experiments"]
    assert "## Table 5" in tables and "## Table 6" in tables and "## Table 7" in tables
    row = next(
        line for line in tables.splitlines() if line.startswith("| Informative agent / Realistic user")
    )
    ours = f"{summary['NPI-R']['mean_interactions']:,.0f} ({summary['NPI-R']['interaction_pct']:.2f}%)"
    assert ours in row and "134,590 (47.31%)" in row and "255 (0.01%)" in row
    for name, (count, _) in PAPER_INTERACTIONS.items():
        assert f"{count:,}" in tables, name


def test_figures_are_pngs_of_the_paper_figures_present(paper_run):
    _, outcome, tmp_path = paper_run
    figures = sorted(p.name for p in (tmp_path / "figures").iterdir())
    assert figures == ["mc_rules.png", "ppr_compare.png", "sc_rules.png", "state_based.png"]
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in (tmp_path / "figures").iterdir())
    assert {p.name for p in outcome.outputs} >= {"summary.json", "episodes.csv", "tables.md", *figures}


def test_a_custom_config_gets_only_its_figures(tmp_path):
    specs = tiny_specs(runs=2, episodes=3, names=("UQL", "PI-R", "PI-R-NOPPR"))  # 2 of Figure 4's 3 assisted
    _run(specs, tmp_path / "paper")
    assert sorted(p.name for p in (tmp_path / "paper" / "figures").iterdir()) == ["ppr_compare.png"]
    mine = tuple(replace(s, name=f"my-{s.name}") for s in specs)
    _run(mine, tmp_path / "mine")
    assert [p.name for p in (tmp_path / "mine" / "figures").iterdir()] == ["experiments.png"]


def test_the_steps_band_never_goes_below_zero_steps():
    from rdrkit.experiments.figures import _panel

    drawn = {}

    class Axes:  # records what the panel draws
        def fill_between(self, x, low, high, **kw):
            drawn["low"] = list(low)

        def __getattr__(self, name):  # every other call (and xaxis.set_major_locator) draws nothing
            return Axes()

        def __call__(self, *args, **kw):
            return None

        def __getitem__(self, key):  # ax.spines[...]
            return Axes()

    entry = {
        "mean_steps": [5.0, 3.0],
        "steps_ci95": [[-20.0, 1.0], [30.0, 5.0]],
        "spec": {"max_steps": None},
        "env": "rdrkit/SelfDrivingCar-v0",
    }
    _panel(Axes(), "car", "steps", ("SC-RDR",), {"SC-RDR": entry})
    assert drawn["low"] == [0.0, 1.0]
