"""The paper's five knowledge bases give exactly the findings a careful reader expects."""

from __future__ import annotations

from pathlib import Path

import pytest

from rdrkit.lint.config import LintConfig
from rdrkit.lint.runner import lint_file

KBS = Path(__file__).resolve().parents[2] / "knowledge_bases"

# (file, [(code, line of the rule the finding is on)]). Read literally, MC-HALF, MC-QUARTER and
# MC-MIDDLE refine "GO RIGHT" with "IF velocity >= 0: GO RIGHT": a redundant exception, and
# nothing else is wrong with them (their sibling "IF velocity < 0: GO LEFT" is a reachable FALSE
# alternative, which the finding's note points out).
EXPECTED = {
    "mc_full.rdr": [],
    "sc_avoid.rdr": [],
    "typeset/mc_half.rdr": [("RDR104", "    IF velocity >= 0: GO RIGHT")],
    "typeset/mc_quarter.rdr": [("RDR104", "    IF velocity >= 0: GO RIGHT")],
    "typeset/mc_middle.rdr": [("RDR104", "    IF velocity >= 0: GO RIGHT")],
    # the intended users keep the paper's three rules; their two findings are silenced in place
    "mc_half.rdr": [],
    "mc_quarter.rdr": [],
    "mc_middle.rdr": [],
}


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_paper_kb_findings(name):
    text, findings = lint_file(str(KBS / name), config=LintConfig())
    lines = text.splitlines()
    got = [(f.code, lines[f.line - 1].split("#")[0].rstrip()) for f in findings]
    assert got == EXPECTED[name]


@pytest.mark.parametrize("name", sorted(EXPECTED))
@pytest.mark.parametrize("env", ["rdrkit/MountainCar-v0", "rdrkit/SelfDrivingCar-v0"])
def test_paper_kbs_against_their_live_env(name, env):
    """Against its own environment a paper KB gives the same findings; against the other, errors."""
    own = "rdrkit/SelfDrivingCar-v0" if name.startswith("sc_") else "rdrkit/MountainCar-v0"
    _, plain = lint_file(str(KBS / name), config=LintConfig())
    _, live = lint_file(str(KBS / name), env_id=env, config=LintConfig())
    if env == own:
        assert live == plain
    else:
        assert {f.code for f in live} >= {"RDR202", "RDR205"}


def test_redundant_exception_in_mc_half_explains_the_false_sibling():
    _, findings = lint_file(str(KBS / "typeset" / "mc_half.rdr"), config=LintConfig())
    (f,) = findings
    assert f.witness is not None and f.witness["position"] < -0.53
    assert any("FALSE alternative" in n for n in f.notes)
    assert f.fix is not None and f.fix.edits[0].replacement.splitlines()[-1].strip() == "NO TRUE NODE"


def test_applying_the_fix_leaves_every_answer_unchanged_and_lints_clean():
    from rdrkit.engine import classify
    from rdrkit.syntax import parse

    for name in ("mc_half.rdr", "mc_quarter.rdr", "mc_middle.rdr"):
        text, (f,) = lint_file(str(KBS / "typeset" / name), config=LintConfig())
        lines = text.splitlines(keepends=True)
        e = f.fix.edits[0]
        fixed = "".join(lines[: e.line - 1]) + e.replacement + "".join(lines[e.end_line - 1 :])
        before, after = parse(text), parse(fixed)
        for p in (-1.2, -0.9, -0.7, -0.6, -0.53, -0.5, -0.45, 0.0, 0.5):
            for v in (-0.07, -0.01, 0.0, 0.01, 0.07):
                case = {"position": p, "velocity": v}
                assert classify(before, case).conclusion == classify(after, case).conclusion
        from rdrkit.lint.runner import lint_text

        assert lint_text(fixed, name) == []
