"""rdrkit show --format dot|json, with the evaluated path of a case coloured in dot."""

import json
import re
from pathlib import Path

from rdrkit.cli import main

MC = str(Path(__file__).resolve().parents[2] / "knowledge_bases" / "mc_full.rdr")


def edges(dot):
    return {(a, b): attrs for a, b, attrs in re.findall(r"(\w+) -> (\w+) \[(.*)\];", dot)}


def nodes(dot):
    return {n: attrs for n, attrs in re.findall(r"^  (\w+) \[(label=.*)\];$", dot, re.M)}


def test_dot_labels_true_and_false_edges(capsys):
    assert main(["show", MC, "--format", "dot"]) == 0
    dot = capsys.readouterr().out
    assert dot.startswith("digraph rdr {") and dot.rstrip().endswith("}")
    e = edges(dot)
    assert 'label="TRUE"' in e[("n_root", "n_T")] and 'label="FALSE"' in e[("n_T", "n_TF")]
    assert len(nodes(dot)) == 3 and "penwidth" not in dot


def test_dot_colours_the_path_of_a_case(capsys):
    assert main(["show", MC, "--format", "dot", "--case", "position=-0.5,velocity=-0.01"]) == 0
    dot = capsys.readouterr().out
    n, e = nodes(dot), edges(dot)
    assert "palegreen" in n["n_root"] and "mistyrose" in n["n_T"] and "peripheries=2" in n["n_TF"]
    assert all("penwidth=3" in attrs for attrs in e.values())
    assert main(["show", MC, "--format", "dot", "--case", "position=-0.5,velocity=0.01"]) == 0
    n = nodes(capsys.readouterr().out)
    assert "peripheries=2" in n["n_T"] and "fillcolor" not in n["n_TF"]


def test_json_is_the_nested_tree(capsys):
    assert main(["show", MC, "--format", "json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["rules"] == 3 and doc["root"]["true"]["false"]["conclusion"] == "GO LEFT"
    assert doc["root"]["true"]["false"]["line"] == 18


def test_bad_case_is_an_error(capsys):
    assert main(["show", MC, "--format", "dot", "--case", "velcity=1"]) == 2
    assert "did you mean 'velocity'?" in capsys.readouterr().err
    assert main(["show", MC, "--format", "json", "--case", "velocity=1"]) == 2
