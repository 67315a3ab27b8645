"""A [low, high] range is a working range: every command agrees (docs/language.md)."""

import numpy as np

from rdrkit.cli import main

CARTPOLE = """@env CartPole-v1
@feature cart-position number [-4.8, 4.8]
@feature cart-velocity number [-3, 3]
@feature pole-angle number [-0.41887903, 0.41887903]
@feature pole-angular-velocity number [-3.5, 3.5]
@conclusion PUSH LEFT -> 0
@conclusion PUSH RIGHT -> 1
IF TRUE: EXPLORE
  IF cart-velocity > 2: PUSH LEFT
"""
CASE = "cart-position=0,cart-velocity=4,pole-angle=0,pole-angular-velocity=0"


def test_classify_classifies_a_case_beyond_the_range_with_a_warning(tmp_path, capsys):
    kb = tmp_path / "cp.rdr"
    kb.write_text(CARTPOLE)
    assert main(["classify", str(kb), "--case", CASE]) == 0
    out, err = capsys.readouterr()
    assert "PUSH LEFT" in out and "outside its working range [-3, 3]" in err


def test_test_reads_rows_beyond_the_range_and_warns_once(tmp_path, capsys):
    kb = tmp_path / "cp.rdr"
    kb.write_text(CARTPOLE)
    cases = tmp_path / "c.csv"
    cases.write_text(
        "cart-position,cart-velocity,pole-angle,pole-angular-velocity,expected\n"
        "0,4,0,0,PUSH LEFT\n0,5,0,0,PUSH LEFT\n0,0,0,0,EXPLORE\n"
    )
    assert main(["test", str(kb), str(cases)]) == 0
    err = capsys.readouterr().err
    assert f"{cases}:2: warning: cart-velocity=4.0 is outside its working range [-3, 3] (and 1 more" in err


def test_rule_policy_advises_beyond_the_range_as_classify_does(tmp_path):
    from rdrkit import RulePolicy

    kb = tmp_path / "cp.rdr"
    kb.write_text(CARTPOLE)
    policy = RulePolicy(str(kb))
    assert policy(np.array([0.0, 4.0, 0.0, 0.0], dtype=np.float32)) == 0  # PUSH LEFT


def test_lint_says_a_rule_beyond_the_range_fires_for_no_case_in_it(tmp_path, capsys):
    kb = tmp_path / "cp.rdr"
    kb.write_text(CARTPOLE.replace("cart-velocity > 2", "cart-velocity > 5"))
    main(["lint", str(kb)])
    out = capsys.readouterr().out
    assert (
        "always false in the working range [-3, 3]" in out and "fires for no case in the working range" in out
    )


def test_check_accepts_a_cornerstone_beyond_the_range_but_not_outside_a_value_set(tmp_path, capsys):
    kb = tmp_path / "cp.rdr"
    kb.write_text(CARTPOLE + f"    @cornerstone {CASE.replace('=', '=').replace(',', ', ')}\n")
    assert main(["check", str(kb)]) == 0, capsys.readouterr().err
    car = tmp_path / "car.rdr"
    car.write_text(
        "@env rdrkit/SelfDrivingCar-v0\nIF 1==1 : EXPLORE\n  IF front : DECELERATE\n"
        "    @cornerstone front=true, front-close=false, left-front=false, left-front-close=false, "
        "right-front=false, right-front-close=false, left=false, right=false, velocity=1.2\n"
    )
    assert main(["check", str(car)]) == 1
    assert "not one of the values" in capsys.readouterr().err
