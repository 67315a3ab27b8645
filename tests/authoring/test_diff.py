"""rdrkit diff: exact regions where two trees conclude differently, each with a witness."""

import json
import shutil
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdrkit.authoring.semdiff import semantic_diff
from rdrkit.cli import main
from rdrkit.conditions import And, Compare, Feature, FeatureTest, Not, Number, Or, evaluate
from rdrkit.engine import classify
from rdrkit.kb import Case, FeatureSpec, Header, KnowledgeBase, Node
from rdrkit.syntax import BUNDLED, bundled_kb, format_kb, parse, parse_condition
from tests.profiles import examples

ROOT = Path(__file__).resolve().parents[2]
KBS = ROOT / "knowledge_bases"


def advice(kb, case):
    c = classify(kb, case).conclusion
    return None if c is None or c == kb.no_advice else c


def check_changes(old, new, changes):
    """Every witness lies in its region and really gets the two conclusions reported."""
    for ch in changes:
        assert advice(old, ch.witness) != advice(new, ch.witness)
        assert (classify(old, ch.witness).conclusion or old.no_advice) == ch.old
        assert (classify(new, ch.witness).conclusion or new.no_advice) == ch.new
        assert evaluate(parse_condition(ch.region), ch.witness)


@pytest.mark.parametrize("name", sorted(BUNDLED))
def test_a_formatted_bundled_kb_is_equivalent(name):
    kb = bundled_kb(name)
    assert semantic_diff(kb, parse(format_kb(kb))) == []


def test_cli_json_gives_verified_witnesses(capsys):
    old, new = KBS / "mc_full.rdr", KBS / "mc_half.rdr"
    assert main(["diff", str(old), str(new), "--format", "json"]) == 1
    doc = json.loads(capsys.readouterr().out)
    assert doc["equivalent"] is False and doc["changes"]
    okb, nkb = parse(old.read_text()), parse(new.read_text())
    for ch in doc["changes"]:
        assert set(ch) == {"region", "witness", "old", "new", "old_line", "new_line"}
        w = Case.of(ch["witness"])
        assert (
            classify(okb, w).conclusion == ch["old"]
            and classify(okb, w).classification_node.line == ch["old_line"]
        )
        assert (
            classify(nkb, w).conclusion == ch["new"]
            and classify(nkb, w).classification_node.line == ch["new_line"]
        )


@pytest.mark.parametrize(
    "argv, message",
    [
        (["diff", "nope.rdr", "nope2.rdr"], "cannot read"),
        (
            ["diff", str(KBS / "mc_full.rdr"), str(KBS / "mc_half.rdr"), "--env", "rdrkit/MountainCr-v0"],
            "did you mean",
        ),
        (["diff", str(KBS / "mc_full.rdr"), str(KBS / "mc_half.rdr"), "extra"], "give two files"),
    ],
)
def test_cli_errors_exit_2_without_traceback(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_cli_syntax_error_is_located(tmp_path, capsys):
    bad = tmp_path / "bad.rdr"
    bad.write_bytes(b"IF 1==1: A\n  IF x => 0: B\n")
    assert main(["diff", str(KBS / "mc_full.rdr"), str(bad)]) == 2
    assert f"{bad}:2:" in capsys.readouterr().err


# Random trees over a small feature space, where thresholds come from a short list, so a
# grid through every threshold and between them meets every cell of both partitions.
_T = [-1.0, -0.5, 0.0, 0.5, 1.0]
_GRID = sorted({*_T, -2.0, 2.0, *((a + b) / 2 for a, b in zip([-2.0, *_T], [*_T, 2.0], strict=True))})
SPECS = (
    FeatureSpec("x", "number", -2.0, 2.0),
    FeatureSpec("y", "number", -2.0, 2.0),
    FeatureSpec("b", "bool"),
)
HEADER = Header(features=SPECS)
_atoms = st.one_of(
    st.builds(
        lambda f, op, k: Compare(Feature(f), op, Number(k)),
        st.sampled_from("xy"),
        st.sampled_from(["<", "<=", ">", ">=", "==", "!="]),
        st.sampled_from(_T),
    ),
    st.just(FeatureTest("b")),
    st.just(Not(FeatureTest("b"))),
)
_conds = st.one_of(
    _atoms,
    st.builds(lambda a, b: And((a, b)), _atoms, _atoms),
    st.builds(lambda a, b: Or((a, b)), _atoms, _atoms),
)
_concl = st.sampled_from(["A", "B", "EXPLORE"])


@st.composite
def trees(draw, max_nodes=7):
    kb = KnowledgeBase(root=Node(Compare(Number(1.0), "==", Number(1.0)), "EXPLORE"), header=HEADER)
    for _ in range(draw(st.integers(0, max_nodes))):
        slots = [p + s for p, n in kb.nodes() for s, c in (("T", n.true), ("F", n.false)) if c is None]
        kb = kb.replace_node(draw(st.sampled_from(slots)), Node(draw(_conds), draw(_concl)))
    return kb


@st.composite
def edited(draw):
    kb = draw(trees())
    paths = [p for p, _ in kb.nodes()]
    path = draw(st.sampled_from(paths))
    node = kb.node_at(path)
    kind = draw(st.sampled_from(["condition", "conclusion", "add", "remove"]))
    if kind == "condition" and path:
        new = kb.replace_node(path, replace(node, condition=draw(_conds)))
    elif kind == "conclusion":
        new = kb.replace_node(path, replace(node, conclusion=draw(_concl)))
    elif kind == "remove" and path and node.true is None and node.false is None:
        parent = kb.node_at(path[:-1])
        new = kb.replace_node(path[:-1], replace(parent, **{"true" if path[-1] == "T" else "false": None}))
    else:
        slots = [p + s for p, n in kb.nodes() for s, c in (("T", n.true), ("F", n.false)) if c is None]
        new = kb.replace_node(draw(st.sampled_from(slots)), Node(draw(_conds), draw(_concl)))
    return kb, new


def _exact(pair):
    old, new = pair
    changes = semantic_diff(old, new)
    check_changes(old, new, changes)
    regions = [parse_condition(ch.region) for ch in changes]
    for x in _GRID:
        for y in _GRID:
            for b in (False, True):
                case = Case.of(x=x, y=y, b=b)
                differ = advice(old, case) != advice(new, case)
                inside = any(evaluate(r, case) for r in regions)
                assert differ == inside, (case, changes)


@settings(max_examples=examples(0.6))
@given(edited())
def test_diff_is_exact_on_random_single_rule_edits(pair):
    _exact(pair)


@pytest.mark.slow
@settings(max_examples=examples(30))
@given(edited())
def test_diff_is_exact_on_many_random_single_rule_edits(pair):
    _exact(pair)


def _git(cwd, *args):
    return subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True, check=True).stdout


@pytest.mark.skipif(shutil.which("git") is None, reason="needs git")
def test_git_external_diff_driver_in_a_real_repository(tmp_path):
    repo = tmp_path / "repo"
    repo.mkdir()
    _git(repo, "init", "-q")
    _git(repo, "config", "user.email", "t@example.org")
    _git(repo, "config", "user.name", "t")
    _git(repo, "config", "diff.rdr.command", f"{sys.executable} -m rdrkit diff --git")
    (repo / ".gitattributes").write_text("*.rdr diff=rdr\n")
    shutil.copy(KBS / "mc_full.rdr", repo / "kb.rdr")
    _git(repo, "add", ".")
    _git(repo, "commit", "-qm", "kb")
    text = (repo / "kb.rdr").read_text().replace("IF velocity > 0: GO RIGHT", "IF velocity > 0.01: GO RIGHT")
    (repo / "kb.rdr").write_text(text)
    out = _git(repo, "diff")
    assert "-  IF velocity > 0: GO RIGHT" in out and "+  IF velocity > 0.01: GO RIGHT" in out
    assert "semantic diff: a/kb.rdr -> b/kb.rdr: 1 region classified differently" in out
    assert "velocity > 0 AND velocity <= 0.01" in out
    # A reformat: the text differs, the behaviour does not.
    (repo / "kb.rdr").write_text(format_kb(parse((KBS / "mc_full.rdr").read_text())))
    assert "are equivalent" in _git(repo, "diff")


@pytest.mark.skipif(shutil.which("bash") is None, reason="needs bash")
def test_process_substitution_as_in_the_issue():
    kb = KBS / "mc_full.rdr"
    rdrkit = f"{sys.executable} -m rdrkit"
    shell = f"{rdrkit} diff {kb} <({rdrkit} fmt - < {kb})"
    done = subprocess.run(["bash", "-c", shell], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "are equivalent" in done.stdout
