"""rdrkit fit: RDR-style building from labelled cases, through the Expert protocol."""

import random
from pathlib import Path

import pytest

import rdrkit
from rdrkit.authoring.cases import LabelledCase
from rdrkit.authoring.expert import Answer, AutoExpert, Query
from rdrkit.authoring.fit import fit
from rdrkit.cli import main
from rdrkit.conditions import Compare, Feature, Number
from rdrkit.kb import Case, KnowledgeBase
from rdrkit.syntax import parse, parse_file

KBS = Path(__file__).resolve().parents[2] / "knowledge_bases"
ENV = "rdrkit/MountainCar-v0"


def mc_cases(n, seed, label=None):
    """Uniform Mountain Car states, labelled by pushing the way the car moves (rest: right)."""
    rng = random.Random(seed)
    rows = []
    for _ in range(n):
        p, v = rng.uniform(-1.2, 0.6), rng.choice([0.0, rng.uniform(-0.07, 0.07)])
        rows.append((p, v, label(p, v) if label else ("GO LEFT" if v < 0 else "GO RIGHT")))
    return rows


def write_csv(path, rows):
    path.write_text("position,velocity,expected\n" + "".join(f"{p!r},{v!r},{e}\n" for p, v, e in rows))
    return str(path)


def test_fit_from_nothing_then_test_passes(tmp_path, capsys):
    cases = write_csv(tmp_path / "train.csv", mc_cases(300, 0))
    kb = tmp_path / "new.rdr"
    assert main(["fit", str(kb), "--cases", cases, "--env", ENV]) == 0
    out = capsys.readouterr().out
    assert "accuracy 300/300 (100.00%)" in out and "depth" in out and "added" in out
    tree = parse_file(kb)
    assert tree.header.env == ENV
    assert all(n.provenance is not None and n.provenance.by == "fit:auto" for _, n in tree.nodes())
    assert main(["test", str(kb), cases]) == 0


def test_fit_keeps_every_line_of_the_file_and_its_line_ends(tmp_path, capsys):
    original = (KBS / "mc_half.rdr").read_bytes().replace(b"\n", b"\r\n")
    kb = tmp_path / "half.rdr"
    kb.write_bytes(b"\xef\xbb\xbf" + original)
    cases = write_csv(tmp_path / "c.csv", mc_cases(200, 1))
    assert main(["fit", str(kb), "--cases", cases]) == 0
    new = kb.read_bytes()
    assert new.startswith(b"\xef\xbb\xbf") and b"\n" not in new.replace(b"\r\n", b"")
    old_lines, new_lines = original.split(b"\r\n"), new[3:].split(b"\r\n")
    it = iter(new_lines)
    assert all(line in it for line in old_lines)  # the old lines, in order, none changed
    assert len(new_lines) > len(old_lines)
    assert main(["test", str(kb), cases]) == 0


class Person:
    """A person at the keyboard, as the teaching session would implement the protocol."""

    name = "user:ann"

    def __init__(self):
        self.asked = []

    def rule_for(self, query: Query) -> Answer | None:
        self.asked.append(query)
        op = "<" if query.expected == "GO LEFT" else ">="
        return Answer(Compare(Feature("velocity"), op, Number(0.0)), query.expected, "velocity decides")


def test_a_person_implements_the_public_protocol():
    person = Person()
    assert isinstance(person, rdrkit.Expert) and isinstance(AutoExpert(), rdrkit.Expert)
    rows = [
        LabelledCase("c.csv", i + 2, Case.of(position=p, velocity=v), e)
        for i, (p, v, e) in enumerate(mc_cases(100, 2))
    ]
    report = fit(KnowledgeBase(), rows, person)
    assert report.accuracy == 1.0 and report.added == 3  # default rule, then one rule per action
    assert person.asked[0].cornerstone is None  # the default rule has no cornerstone
    notes = [n.provenance.note for _, n in report.kb.nodes() if n.cornerstone is not None]
    assert all(note.startswith("c.csv:") and note.endswith("velocity decides") for note in notes)


def test_an_expert_who_disagrees_leaves_the_case_wrong(tmp_path, capsys):
    cases = write_csv(tmp_path / "c.csv", [(-0.5, 0.01, "GO LEFT")])
    kb = tmp_path / "x.rdr"
    code = main(["fit", str(kb), "--cases", cases, "--env", ENV, "--expert", "rules:mc_full"])
    out = capsys.readouterr().out
    assert code == 1 and f"{cases}:2: still wrong" in out


@pytest.mark.parametrize("expert", ["rules:mc_full", "informative-optimistic"])
def test_simulated_users_through_their_adapters(tmp_path, capsys, expert):
    cases = write_csv(tmp_path / "c.csv", mc_cases(150, 3, lambda p, v: "GO RIGHT" if v > 0 else "GO LEFT"))
    kb = tmp_path / "x.rdr"
    assert main(["fit", str(kb), "--cases", cases, "--env", ENV, "--expert", expert]) == 0
    tree = parse_file(kb)
    assert {n.provenance.by for p, n in tree.nodes() if p} == {
        f"fit:sim:{'MC-FULL' if expert.startswith('rules') else expert}"
    }


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--expert", "informative-optimist"], "did you mean"),
        (["--max-passes", "0"], "at least 1"),
    ],
)
def test_fit_usage_errors(tmp_path, capsys, argv, message):
    cases = write_csv(tmp_path / "c.csv", mc_cases(5, 4))
    assert main(["fit", str(tmp_path / "k.rdr"), "--cases", cases, "--env", ENV, *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert not (tmp_path / "k.rdr").exists()


def test_fit_refuses_stdin_and_bad_cases(tmp_path, capsys):
    assert main(["fit", "-", "--cases", "x.csv"]) == 2
    bad = tmp_path / "c.csv"
    bad.write_text("position,speed,expected\n1,2,GO LEFT\n")
    assert main(["fit", str(tmp_path / "k.rdr"), "--cases", str(bad), "--env", ENV]) == 2
    assert f"{bad}:1:10: error: unknown feature 'speed'" in capsys.readouterr().err


@pytest.mark.slow
def test_fit_5000_mountain_car_states_generalises(tmp_path, capsys):
    """Set before the run: held-out accuracy >= 99% (the issue's threshold)."""
    import numpy as np

    from rdrkit.envs.policies import push_with_motion
    from rdrkit.envs.schemas import schema_for

    schema = schema_for(ENV)

    def policy(p, v):  # the reference policy labels the states
        return schema.conclusion_of(int(push_with_motion(np.array([p, v]))))

    train = write_csv(tmp_path / "train.csv", mc_cases(5000, 10, policy))
    held = write_csv(tmp_path / "held.csv", mc_cases(5000, 11, policy))
    kb = tmp_path / "mc.rdr"
    assert main(["fit", str(kb), "--cases", train, "--env", ENV]) == 0
    assert main(["test", str(kb), train]) == 0
    tree = parse(kb.read_text())
    from rdrkit.authoring.cases import read_cases
    from rdrkit.authoring.testing import run_tests

    outcomes = run_tests(tree, read_cases(held, tree.header.features))
    cases = [o for o in outcomes if o.kind == "case"]
    accuracy = sum(o.passed for o in cases) / len(cases)
    print(f"held-out accuracy {accuracy:.4f}")
    assert accuracy >= 0.99


@pytest.mark.parametrize("name", ["mc_full", "mc_half", "mc_quarter", "mc_middle"])
def test_rules_go_into_the_papers_layouts_without_reformatting(tmp_path, capsys, name):
    kb = tmp_path / f"{name}.rdr"
    kb.write_bytes((KBS / f"{name}.rdr").read_bytes())
    label = lambda p, v: "DO NOTHING" if p > 0.3 else ("GO LEFT" if v < 0 else "GO RIGHT")  # noqa: E731
    cases = write_csv(tmp_path / "c.csv", mc_cases(300, 5, label))
    assert main(["fit", str(kb), "--cases", cases]) == 0
    _, err = capsys.readouterr()
    assert "canonical layout" not in err
    # Every line stays, in order, except a placeholder whose slot a new rule now fills.
    old_lines = [ln for ln in (KBS / f"{name}.rdr").read_text().splitlines() if "NO TRUE NODE" not in ln]
    it = iter(kb.read_text().splitlines())
    assert all(line in it for line in old_lines)
    assert main(["test", str(kb), cases]) == 0


class FakePerson:
    """Stands in for the teaching session's HumanAdvisor: a rule-giving Advisor."""

    kind = "rules"
    name = "user:bo"

    def __init__(self):
        self.stepped_in = 0

    def step_in(self):
        self.stepped_in += 1

    def advise(self, opportunity):
        from rdrkit.agents.advice import Advice

        assert opportunity.case["velocity"] is not None and self.stepped_in
        left = opportunity.case["velocity"] < 0
        op, conclusion = ("<", "GO LEFT") if left else (">=", "GO RIGHT")
        return Advice(
            action=0 if left else 2,
            condition=Compare(Feature("velocity"), op, Number(0.0)),
            conclusion=conclusion,
        )


def test_a_rule_giving_advisor_answers_through_its_adapter():
    from rdrkit.authoring.simulated import AdvisorExpert

    person = FakePerson()
    expert = AdvisorExpert(person, ENV)
    assert isinstance(expert, rdrkit.Expert) and expert.name == "user:bo"
    rows = [
        LabelledCase("c.csv", i + 2, Case.of(position=p, velocity=v), e)
        for i, (p, v, e) in enumerate(mc_cases(60, 6))
    ]
    report = fit(KnowledgeBase(), rows, expert)
    assert report.accuracy == 1.0 and person.stepped_in == 2


def test_an_output_that_cannot_be_written_is_an_rdrkit_error(tmp_path, capsys):
    cases = write_csv(tmp_path / "train.csv", mc_cases(20, 0))
    folder = tmp_path / "out"
    folder.mkdir()
    assert (
        main(["fit", str(tmp_path / "k.rdr"), "--cases", cases, "--env", ENV, "--output", str(folder)]) == 2
    )
    err = capsys.readouterr().err
    assert f"rdrkit: error: cannot write {folder}: " in err and "the rules above were not saved" in err


def test_the_api_without_features_builds_the_tree_the_cli_builds(tmp_path, capsys):
    from rdrkit.authoring.cases import read_cases
    from rdrkit.authoring.schema import schema_of
    from rdrkit.syntax import parse_file

    cases_file = write_csv(tmp_path / "train.csv", mc_cases(400, 3))
    path = tmp_path / "cli.rdr"
    path.write_text(f"@env {ENV}\nIF 1 == 1: EXPLORE\n")
    kb = parse_file(path)
    cases = read_cases(cases_file, schema_of(kb, None).features)
    from_api = fit(kb, cases, AutoExpert())  # no features=: the KB's schema, as the CLI gives it
    assert main(["fit", str(path), "--cases", cases_file]) == 0
    from_cli = parse_file(path)
    strip = lambda k: [(p, str(n.condition), n.conclusion) for p, n in k.nodes()]  # noqa: E731
    assert strip(from_api.kb) == strip(from_cli)
