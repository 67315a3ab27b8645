"""The commands on a @kind multiple knowledge base: check, fmt, show, classify, diff, test, fit."""

from __future__ import annotations

import json

import pytest

from rdrkit.authoring.semdiff import semantic_diff
from rdrkit.cli import main
from rdrkit.multiple import classify_all
from rdrkit.syntax import format_kb, parse
from tests.random_trees import cases, mcrdr_kb

MC = """\
@title "MC-MULTI"
@env rdrkit/MountainCar-v0
@kind multiple
@no-advice EXPLORE

IF TRUE: EXPLORE
  IF velocity > 0: GO RIGHT
    @cornerstone position=-0.5, velocity=0.01
    IF position > 0.5: STOP
      @cornerstone position=0.55, velocity=0.01
  IF velocity < 0: GO LEFT
    @cornerstone position=-0.5, velocity=-0.01
  IF position < -1.1: GO RIGHT
    @cornerstone position=-1.15, velocity=-0.01
"""


@pytest.fixture
def kb_file(tmp_path):
    path = tmp_path / "mc.rdr"
    path.write_text(MC)
    return path


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_check_fmt_and_lint_accept_it(kb_file, capsys):
    assert run(capsys, "check", kb_file)[:2] == (0, f"{kb_file}: ok (5 rules, depth 3)\n")
    code, out, _ = run(capsys, "fmt", "--check", kb_file)
    assert code == 0
    code, out, _ = run(capsys, "lint", kb_file)
    assert (code, out.strip()) == (0, "All checks passed!")


def test_classify_gives_a_set_in_text_and_json(kb_file, capsys):
    code, out, _ = run(capsys, "classify", kb_file, "--case", "position=-1.15,velocity=-0.01")
    assert code == 0
    assert out.splitlines()[:3] == [
        "conclusions: GO LEFT, GO RIGHT  (advice: GO LEFT, GO RIGHT)",
        "  GO LEFT  from the rule on line 11",
        "  GO RIGHT  from the rule on line 13",
    ]
    code, out, _ = run(capsys, "classify", kb_file, "--case", "position=0.6,velocity=0.01", "--json")
    doc = json.loads(out)
    assert doc["kind"] == "multiple" and doc["conclusions"] == [] and doc["advice"] == []
    assert [r["line"] for r in doc["stopped"]] == [9]
    assert [r["line"] for r in doc["satisfied"]] == [6, 7, 9]
    code, out, _ = run(capsys, "classify", kb_file, "--case", "position=0.6,velocity=0.01")
    assert out.splitlines()[:2] == [
        "conclusions: none (a stopping rule withdrew every conclusion)",
        "  stopped: the rule on line 9 withdrew GO RIGHT (line 7)",
    ]


def test_show_draws_children_as_exceptions(kb_file, capsys):
    code, out, _ = run(capsys, "show", kb_file, "--ascii")
    assert code == 0
    assert out.splitlines()[1:4] == [
        "IF TRUE -> EXPLORE  [line 6]",
        "|- IF velocity > 0 -> GO RIGHT  [line 7]",
        "|  |    cornerstone: position=-0.5, velocity=0.01",
    ]
    assert "multiple classification" in out.splitlines()[0]
    code, out, _ = run(capsys, "show", kb_file, "--format", "json")
    doc = json.loads(out)
    assert doc["kind"] == "multiple"
    assert [c["line"] for c in doc["root"]["children"]] == [7, 11, 13]
    assert doc["root"]["children"][0]["children"][0]["conclusion"] == "STOP"
    code, out, _ = run(capsys, "show", kb_file, "--format", "dot", "--case", "position=0.6,velocity=0.01")
    assert 'n_root -> n_TF [label="except"' in out
    assert (
        'n_TT [label="line 9: IF position > 0.5\\nSTOP", fillcolor="palegreen", style="rounded,filled,dotted"]'
        in out
    )


def test_diff_compares_conclusion_sets(kb_file, tmp_path, capsys):
    new = tmp_path / "new.rdr"
    new.write_text(MC.replace("position > 0.5: STOP", "position > 0.4: STOP"))
    code, out, _ = run(capsys, "diff", kb_file, new)
    assert code == 1
    assert "where position > 0.4 AND position <= 0.5 AND velocity > 0" in out
    assert f"old GO RIGHT ({kb_file}:7), new EXPLORE = no advice ({new}:9)" in out
    assert run(capsys, "diff", kb_file, kb_file)[0] == 0


def test_the_diff_of_random_mcrdr_trees_is_confirmed_by_classification():
    # Exact regions: each witness classifies as the change says; equivalent trees agree on cases.
    for seed in range(8):
        old, new = mcrdr_kb(seed), mcrdr_kb(seed + 100)
        changes = semantic_diff(old, new)
        for change in changes:
            o = classify_all(old, change.witness).advice or (old.no_advice,)
            n = classify_all(new, change.witness).advice or (new.no_advice,)
            assert ", ".join(sorted(o)) == change.old and ", ".join(sorted(n)) == change.new
        if not changes:
            for case in cases(seed, 100):
                assert set(classify_all(old, case).advice) == set(classify_all(new, case).advice)
        assert semantic_diff(old, parse(format_kb(old))) == []


def test_test_reads_several_expected_conclusions(kb_file, tmp_path, capsys):
    csv = tmp_path / "cases.csv"
    csv.write_text(
        "position,velocity,expected\n"
        "-1.15,-0.01,GO LEFT|GO RIGHT\n"
        "-1.15,-0.01,GO RIGHT|GO LEFT\n"
        "0.6,0.01,EXPLORE\n"
        "-0.5,0.01,GO LEFT\n"
    )
    code, out, _ = run(capsys, "test", kb_file, csv)
    assert code == 1
    assert out.splitlines() == [
        f"{csv}:5: expected GO LEFT, got GO RIGHT (rule at {kb_file}:7)",
        "1 of 8 tests failed (4 cornerstones, 4 cases)",
    ]
    csv.write_text("position,velocity,expected\n0,0,GO LEFT|\n")
    code, _, err = run(capsys, "test", kb_file, csv)
    assert code == 2 and "the 'expected' cell is empty" in err
    csv.write_text("position,velocity,expected\n0,0,GO LEFT|GO LEFT\n")
    code, _, err = run(capsys, "test", kb_file, csv)
    assert code == 2 and "names a conclusion twice" in err


def test_a_broken_cornerstone_fails_its_test(tmp_path, capsys):
    path = tmp_path / "broken.rdr"
    path.write_text(MC.replace("IF position > 0.5: STOP", "IF position > -1: STOP"))
    code, out, _ = run(capsys, "test", path)
    assert code == 1
    assert "an exception of its rule holds on it" in out


def test_correct_lists_the_plan_and_refuses_a_change_to_a_cornerstone(kb_file, capsys):
    before = kb_file.read_text()
    code, out, _ = run(
        capsys, "correct", kb_file, "--case", "position=-1.15,velocity=-0.01", "--want", "GO LEFT"
    )
    assert code == 0
    assert "  stop GO RIGHT: a STOP rule under line 13" in out.splitlines()
    code, out, err = run(
        capsys, "correct", kb_file, "--case", "position=-1.15,velocity=-0.01",
        "--if", "velocity < 0", "--then", "STOP", "--under", "13",
    )  # fmt: skip
    assert code == 1 and "not added: 1 cornerstone(s) would change" in err
    assert (
        "review: the cornerstone of line 13 (position=-1.15, velocity=-0.01) would get GO LEFT "
        "instead of GO LEFT, GO RIGHT"
    ) in out
    assert kb_file.read_text() == before


def test_correct_adds_a_rule_that_changes_no_cornerstone(kb_file, capsys):
    code, out, _ = run(
        capsys, "correct", kb_file, "--case", "position=-1.15,velocity=-0.03",
        "--if", "velocity < -0.02", "--then", "STOP", "--under", "13",
    )  # fmt: skip
    assert code == 0 and "now: conclusions: GO LEFT  (advice: GO LEFT)" in out
    kb = parse(kb_file.read_text())
    assert kb.node_at("TFFT").conclusion == "STOP"
    assert classify_all(kb, kb.node_at("TFFT").cornerstone).conclusions == ("GO LEFT",)
    assert run(capsys, "lint", kb_file)[0] == 0


def test_correct_refuses_what_it_cannot_do(kb_file, tmp_path, capsys):
    single = tmp_path / "single.rdr"
    single.write_text("IF TRUE: EXPLORE\n")
    assert run(capsys, "correct", single, "--case", "x=1")[0] == 2
    code, _, err = run(capsys, "correct", kb_file, "--case", "position=0,velocity=0", "--if", "TRUE")
    assert code == 2 and "--if COND and --then CONCLUSION together" in err
    code, _, err = run(
        capsys,
        "correct",
        kb_file,
        "--case",
        "position=0,velocity=0",
        "--if",
        "TRUE",
        "--then",
        "GO LEFT",
        "--under",
        "8",
    )
    assert code == 2 and "no rule of" in err and "starts on line 8" in err
    code, _, err = run(
        capsys, "correct", kb_file, "--case", "position=0,velocity=0", "--if", "TRUE", "--then", "GO LEFTT"
    )
    assert code == 2 and "--then 'GO LEFTT'" in err and "did you mean 'GO LEFT'?" in err


def test_teach_takes_mcrdr_and_fit_refuses_a_simulated_user_for_it(kb_file, tmp_path, capsys):
    csv = tmp_path / "cases.csv"
    csv.write_text("position,velocity,expected\n0,0,EXPLORE\n")
    code, _, err = run(capsys, "fit", kb_file, "--cases", csv, "--expert", "rules:mc_full")
    assert code == 2 and "@kind multiple" in err and "--expert auto" in err
    code, _, err = run(capsys, "fit", kb_file, "--cases", csv, "--kind", "single")
    assert code == 2 and "--kind is for a new file" in err
    code, _, err = run(capsys, "teach", kb_file)  # the session opens it (tests/tui/test_multiple_teach.py)
    assert code == 2 and "needs a terminal" in err and "rdrkit correct" not in err


def _weather_cases(n: int) -> str:
    import random

    rnd = random.Random(1)
    rows = ["weather,temperature,wind,expected"]
    for _ in range(n):
        w, t, wind = (
            rnd.choice(["sunny", "rain", "snow"]),
            round(rnd.uniform(-20, 35), 1),
            round(rnd.uniform(0, 30), 1),
        )
        out = (["take umbrella"] if w != "sunny" else []) + (["STAY IN"] if t < 0 else [])
        out += ["FLY KITE"] if wind > 20 and w != "snow" else []
        rows.append(f"{w},{t},{wind},{'|'.join(out) or 'EXPLORE'}")
    return "\n".join(rows) + "\n"


def test_fit_builds_an_mcrdr_tree_whose_cases_get_their_conclusion_sets(tmp_path, capsys):
    csv = tmp_path / "cases.csv"
    csv.write_text(_weather_cases(200))
    one, two = tmp_path / "one.rdr", tmp_path / "two.rdr"
    code, out, err = run(capsys, "fit", one, "--kind", "multiple", "--cases", csv)
    assert code == 0, err
    assert "accuracy 200/200" in out
    text = one.read_text()
    assert text.startswith("@kind multiple\n") and ': "take umbrella"' in text
    kb = parse(text)
    assert kb.header.multiple and len(kb) >= 4
    assert classify_all(kb, {"weather": "snow", "temperature": -5.0, "wind": 25.0}).conclusions in (
        ("take umbrella", "STAY IN"),
        ("STAY IN", "take umbrella"),
    )
    assert run(capsys, "test", one, csv)[0] == 0  # every case and every cornerstone
    assert run(capsys, "lint", one)[0] == 0
    assert run(capsys, "fit", two, "--kind", "multiple", "--cases", csv)[0] == 0
    assert two.read_text() == text  # same cases, same tree


def test_fit_extends_an_mcrdr_file_and_keeps_its_cornerstones(kb_file, tmp_path, capsys):
    csv = tmp_path / "cases.csv"
    # stop GO RIGHT where the car is far left and slow; add DO NOTHING where it stands still
    csv.write_text(
        "position,velocity,expected\n-1.15,-0.01,GO LEFT\n-0.5,0,DO NOTHING\n-0.5,0.01,GO RIGHT\n"
        "0.55,0.01,EXPLORE\n-1.15,0.02,GO RIGHT\n"
    )
    before = len(parse(kb_file.read_text()))
    code, out, _ = run(capsys, "fit", kb_file, "--cases", csv)
    kb = parse(kb_file.read_text())
    assert code == 1, out  # -1.15,-0.01 is the cornerstone of GO RIGHT's rule: it stays wrong, said so
    assert "cornerstone of line" in out and len(kb) > before
    assert classify_all(kb, {"position": -0.5, "velocity": 0.0}).conclusions == ("DO NOTHING",)
    assert all(o.passed for o in __import__("rdrkit.authoring.testing", fromlist=["x"]).run_tests(kb))


def test_the_classify_example_in_docs_language_md_is_what_classify_prints(capsys, monkeypatch):
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    monkeypatch.chdir(root)
    doc = (root / "docs" / "language.md").read_text()
    block = re.search(r"```console\n\$ rdrkit (classify [^\n]+)\n(.*?)```", doc, re.S)
    assert block is not None
    main(block.group(1).split())
    assert capsys.readouterr().out == block.group(2)


def test_the_worked_example_in_docs_language_md_classifies_as_its_table_says():
    import re
    from pathlib import Path

    from rdrkit.syntax import parse_case

    doc = (Path(__file__).resolve().parents[1] / "docs" / "language.md").read_text()
    section = doc[doc.index("## Multiple classification") :]
    example = section.split("```\n")[3]  # the syntax block, its end, then the worked example
    kb = parse(example)
    rows = re.findall(r"^\| `(position=[^`]+)` \| ([^|]+) \|", section, re.M)
    assert len(rows) == 6
    for case, want in rows:
        got = classify_all(kb, parse_case(case)).advice
        assert ", ".join(got) == ("" if want.startswith("none") else want.strip()), case


def test_a_verified_rewrite_compares_mcrdr_conclusion_sets():
    # lint --fix writes only what keeps every answer; under @kind multiple an answer is a set.
    from rdrkit.rewrite import RewriteRefused, verify

    both = "@kind multiple\nIF 1==1 : EXPLORE\n  IF position < -0.53 : GO RIGHT\n"
    old = parse(both + "    IF velocity >= 0 : GO RIGHT\n    IF position < -1 : GO LEFT\n")
    with pytest.raises(RewriteRefused, match="would get GO LEFT instead of GO RIGHT, GO LEFT"):
        verify(both + "    IF position < -1 : GO LEFT\n", "x.rdr", same_answers_as=old)
    alone = parse(both + "    IF velocity >= 0 : GO RIGHT\n")
    assert verify(both, "y.rdr", same_answers_as=alone) == parse(both, "y.rdr")


def test_lint_fix_on_an_mcrdr_file_keeps_its_answers(tmp_path, capsys):
    path = tmp_path / "fix.rdr"
    text = "@kind multiple\nIF 1==1 : EXPLORE\n  IF position < -0.53 : STOP\n    IF velocity >= 0 : STOP\n  IF velocity > 0 : GO RIGHT\n"
    path.write_text(text)
    assert run(capsys, "lint", path, "--fix")[0] == 0
    assert path.read_text() == text.replace("    IF velocity >= 0 : STOP\n", "")


WEATHER = """\
@kind multiple
@feature weather category {sunny, rain, snow}
@feature temperature number [-30, 45]
@conclusion "take umbrella"
@conclusion STAY IN
IF TRUE: EXPLORE
  IF weather == rain: "take umbrella"
    @cornerstone weather=rain, temperature=12
"""


def test_correct_adds_a_rule_on_a_header_category_and_a_quoted_conclusion(tmp_path, capsys):
    # The header declares the category, so the file reads `weather == snow` as a value: the rule
    # --if adds must be the same (it was read as two features, and the write was refused after
    # "added:" had been printed).
    path = tmp_path / "w.rdr"
    path.write_text(WEATHER)
    case = "weather=snow,temperature=-5"
    code, out, err = run(
        capsys,
        "correct",
        path,
        "--case",
        case,
        "--if",
        "weather == snow AND temperature < 0",
        "--then",
        "STAY IN",
    )
    assert code == 0, err
    assert "IF weather == snow AND temperature < 0: STAY IN" in path.read_text()
    code, out, err = run(
        capsys, "correct", path, "--case", "weather=snow,temperature=5", "--if", "weather in {rain, snow} AND "
        "temperature > 0", "--then", '"take umbrella"', "--want", '"take umbrella"',
    )  # fmt: skip
    assert code == 0, err  # the label as the language writes it, quotes and all
    assert "replace EXPLORE by take umbrella" in out
    kb = parse(path.read_text())
    assert classify_all(kb, {"weather": "snow", "temperature": 5}).conclusions == ("take umbrella",)
    assert classify_all(kb, {"weather": "snow", "temperature": -5}).conclusions == ("STAY IN",)
    assert run(capsys, "lint", path)[0] == 0


def test_a_rule_added_from_python_reads_a_header_category_as_the_file_does():
    from rdrkit import engine, multiple
    from rdrkit.syntax import format_checked, parse_condition

    kb = parse(WEATHER)
    done = multiple.add_rule(
        kb, {"weather": "snow", "temperature": -5}, parse_condition("weather == snow"), "STAY IN"
    )
    assert parse(format_checked(done.kb)) == done.kb
    single = parse(WEATHER.replace("@kind multiple\n", ""))
    added = engine.add_rule(
        single, {"weather": "snow", "temperature": 1}, parse_condition("weather != rain"), "STAY IN"
    )
    assert parse(format_checked(added.kb)) == added.kb


def test_fit_writes_mcrdr_rules_into_the_file_s_own_layout(tmp_path, capsys):
    kb_file, csv = tmp_path / "mine.rdr", tmp_path / "cases.csv"
    own = (
        "@env rdrkit/MountainCar-v0\n@kind multiple\n# a hand-written file: comments and four spaces\n"
        "IF TRUE: EXPLORE\n    IF velocity > 0: GO RIGHT   # right when moving right\n"
        "        @cornerstone position=-0.5, velocity=0.01\n        IF position > 0.5: STOP\n"
        "            @cornerstone position=0.55, velocity=0.01\n    IF velocity < 0: GO LEFT\n"
        "        @cornerstone position=-0.5, velocity=-0.01\n# the end\n"
    )
    kb_file.write_text(own)
    csv.write_text("position,velocity,expected\n-0.5,0,DO NOTHING\n-1.0,0.0,GO RIGHT\n0.55,0.02,DO NOTHING\n")
    code, out, err = run(capsys, "fit", kb_file, "--cases", csv)
    assert code == 0 and "could not be placed" not in err, (out, err)
    text = kb_file.read_text()
    kept = [ln for ln in text.splitlines() if "@added" not in ln]
    assert own.splitlines()[:10] == kept[:10] and text.endswith("# the end\n")  # every old line as it was
    new = [ln for ln in text.splitlines() if ln not in own.splitlines()]
    assert new and all(ln.startswith("    ") for ln in new)  # at the file's own four spaces
    assert run(capsys, "test", kb_file, csv)[0] == 0


def _taxi_moves(n: int) -> str:
    """Taxi states labelled with every move towards the passenger (or the destination)."""
    import random

    from rdrkit.envs.schemas import schema_for

    schema, rnd = schema_for("Taxi-v3"), random.Random(0)
    stands = {"red": (0, 0), "green": (0, 4), "yellow": (4, 0), "blue": (4, 3)}
    rows = ["taxi-row,taxi-col,passenger,destination,expected"]
    for _ in range(n):
        c = schema.case_from_observation(rnd.randrange(500))
        r, col, p, d = int(c["taxi-row"]), int(c["taxi-col"]), c["passenger"], c["destination"]
        tr, tc = stands[d] if p == "in-taxi" else stands[p]
        acts = [
            a
            for a, go in (("SOUTH", r < tr), ("NORTH", r > tr), ("EAST", col < tc), ("WEST", col > tc))
            if go
        ]
        rows.append(f"{r},{col},{p},{d},{'|'.join(acts) or ('DROPOFF' if p == 'in-taxi' else 'PICKUP')}")
    return "\n".join(rows) + "\n"


def test_fit_of_taxi_s_acceptable_moves_is_lint_clean(tmp_path, capsys):
    # A cut beyond a feature's values (`taxi-row < 4.5` of 0..4) is always true: no rule is made of it.
    csv, kb = tmp_path / "moves.csv", tmp_path / "taxi.rdr"
    csv.write_text(_taxi_moves(80))
    code, out, err = run(capsys, "fit", kb, "--env", "Taxi-v3", "--kind", "multiple", "--cases", csv)
    assert code == 0 and "accuracy 80/80" in out, (out, err)
    assert run(capsys, "lint", kb)[0] == 0
    assert run(capsys, "test", kb, csv)[0] == 0


def test_correct_refuses_an_output_that_is_kb_itself_and_leaves_it_unchanged(kb_file, tmp_path, capsys):
    link = tmp_path / "out.rdr"
    link.symlink_to(kb_file)
    before = kb_file.read_bytes()
    for out in (kb_file, link):
        code, _, err = run(
            capsys, "correct", kb_file, "--case", "position=-1.15,velocity=-0.03",
            "--if", "velocity < -0.02", "--then", "STOP", "--under", "13", "--output", out,
        )  # fmt: skip
        assert code == 2 and "one of this command's inputs" in err
        assert kb_file.read_bytes() == before
