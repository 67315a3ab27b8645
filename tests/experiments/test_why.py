"""The Q-value trace of advised states (REPRODUCTION.md's "why" figure)."""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pytest

from rdrkit.experiments.why import advised_state_trace, main


def test_the_trace_reads_the_advised_states_q_values_and_greedy_ties():
    q = np.array([[-1.0, 0.0, 0.0], [0.0, 0.0, 0.0], [-5.0, -2.0, -9.0], [3.0, 3.0, 3.0]])
    trainer = SimpleNamespace(q=q, retained_action=np.array([0, 2, 1, -1]))
    got = advised_state_trace(trainer)
    assert got["advised_states"] == 3  # state 3 holds no advice
    assert got["advised_q"] == pytest.approx((-1.0 + 0.0 - 2.0) / 3)
    assert got["other_q"] == pytest.approx((0.0 + 0.0 - 5.0) / 3)
    # state 0: another action is greedy (0); state 1: a three-way tie (1/3); state 2: advised is best (1)
    assert got["greedy_follows"] == pytest.approx((0 + 1 / 3 + 1) / 3)
    empty = advised_state_trace(SimpleNamespace(q=q, retained_action=np.full(4, -1)))
    assert empty["advised_states"] == 0 and empty["greedy_follows"] == 0.0


def test_the_script_writes_its_figure_and_numbers(tmp_path, capsys):
    assert main(["--out", str(tmp_path), "--runs", "1", "--episodes", "2"]) == 0
    document = json.loads((tmp_path / "q_values.json").read_text())
    assert len(document["readings"]) == 3 and document["runs"] == 1
    for trace in document["readings"].values():
        assert len(trace["steps"]) == 2 and all(1 <= s <= 1000 for s in trace["steps"])
        assert 0 <= min(trace["greedy_follows"]) <= max(trace["greedy_follows"]) <= 1
    reuse = [trace["reuse"][0] for trace in document["readings"].values()]
    assert reuse == [0.8, 1.0, 0.8]  # PPR starts at 80%; always following is 100%
    assert (tmp_path / "q_values.png").read_bytes()[:4] == b"\x89PNG"
    (tmp_path / "q_values.png").unlink()
    assert main(["--out", str(tmp_path), "--replot"]) == 0  # redrawn from the numbers, nothing rerun
    assert (tmp_path / "q_values.png").stat().st_size > 0
    assert main(["--out", str(tmp_path), "--runs", "0"]) == 2 and "error" in capsys.readouterr().err
