"""A faster MCRDR fit builds the very tree it built before, byte for byte.

The expected files in ``data/fit_multiple`` were written by ``rdrkit fit`` at d6d271b (before
the cornerstone review and the scoring of candidates were made incremental). ``taxi400.csv``
holds 400 Taxi states (a seeded sample of those whose passenger is not at its destination),
each labelled with the set of its optimal actions (value iteration on gymnasium's transition
table, ties kept): the input on which the fit took about 24 s.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from rdrkit.authoring.cases import LabelledCase
from rdrkit.authoring.fit_multiple import fit_multiple
from rdrkit.cli import main
from rdrkit.kb import KnowledgeBase
from rdrkit.multiple import classify_all
from rdrkit.syntax import format_checked
from tests.random_trees import cases, mcrdr_kb

DATA = Path(__file__).parent / "data" / "fit_multiple"


def _fit_taxi(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, rows: int) -> str:
    monkeypatch.chdir(tmp_path)
    lines = (DATA / "taxi400.csv").read_text().splitlines(keepends=True)
    Path(f"taxi{rows}.csv").write_text("".join(lines[: rows + 1]))
    code = main(
        [
            "fit",
            "new.rdr",
            "--env",
            "Taxi-v3",
            "--kind",
            "multiple",
            "--cases",
            f"taxi{rows}.csv",
            "-o",
            "out.rdr",
        ]
    )
    assert code == 0
    assert not Path("new.rdr").exists()  # -o leaves KB as it was: not there
    return Path("out.rdr").read_text()


def test_120_taxi_states_give_the_tree_of_before(tmp_path, monkeypatch):
    assert _fit_taxi(tmp_path, monkeypatch, 120) == (DATA / "taxi120.expected.rdr").read_text()


@pytest.mark.slow
def test_400_taxi_states_give_the_tree_of_before(tmp_path, monkeypatch):
    assert _fit_taxi(tmp_path, monkeypatch, 400) == (DATA / "taxi400.expected.rdr").read_text()


@pytest.mark.parametrize("seed", range(6))
def test_random_mcrdr_trees_give_the_trees_of_before(seed):
    truth = mcrdr_kb(seed)
    train = [
        LabelledCase("c.csv", i + 2, c, "|".join(classify_all(truth, c).conclusions) or truth.no_advice)
        for i, c in enumerate(cases(100 + seed, 120))
    ]
    report = fit_multiple(KnowledgeBase(header=truth.header, source="f.rdr"), train)
    assert format_checked(report.kb) == (DATA / f"random{seed}.expected.rdr").read_text()
