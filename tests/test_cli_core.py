"""rdrkit check / fmt / show / classify, as `rdrkit --help` and docs/language.md fix them."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from rdrkit.cli import main

ROOT = Path(__file__).resolve().parents[1]
KBS = ROOT / "knowledge_bases"
MESSY = (
    "IF 1==1 :EXPLORE\n  IF velocity>0 GO RIGHT   # right\n    NO TRUE NODE\n    IF velocity <=0 GO LEFT\n"
)
CANON = "IF 1 == 1: EXPLORE\n  IF velocity > 0: GO RIGHT  # right\n    NO TRUE NODE\n    IF velocity <= 0: GO LEFT\n"


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_check_valid_files(capsys):
    files = sorted(KBS.glob("*.rdr"))
    assert len(files) == 7  # the paper's five users and the retention study's two
    code, out, err = run(capsys, "check", *(str(p) for p in files))
    assert code == 0 and err == ""
    assert out.count(": ok (") == 7


def test_check_invalid_file_is_located_and_exit_1(tmp_path, capsys):
    bad = tmp_path / "bad.rdr"
    bad.write_text("IF 1==1: A\n  IF velocity => 0: B\n")
    good = tmp_path / "good.rdr"
    good.write_text("IF 1==1: A\n")
    code, out, err = run(capsys, "check", str(good), str(bad))
    assert code == 1
    assert f"{good}: ok" in out
    lines = err.splitlines()
    assert lines[0].startswith(f"{bad}:2:15: ")
    assert lines[1] == "    IF velocity => 0: B" and lines[2].strip() == "^"
    assert lines[3] == "hint: did you mean >=?"


@pytest.mark.parametrize(
    ("env", "says"),
    [
        ("Nope-v0", "unknown environment 'Nope-v0'"),
        (":", "'' is not a module name"),  # the fuzz campaign's: an import of '' raised ValueError
        ("a..b:X", "'a..b' is not a module name"),
        ("Pendulum-v1", "rules need a Discrete one"),
    ],
)
def test_check_refuses_an_env_that_teach_could_not_open(tmp_path, capsys, env, says):
    f = tmp_path / "env.rdr"
    f.write_text(f"@env {env}\nIF x > 0 : A\n")
    code, out, err = run(capsys, "check", str(f))
    assert code == 1 and "ok" not in out
    assert err.startswith(f"{f}:1:1: error: ") and says in err and "[RDR205 schema-mismatch]" in err


def test_check_accepts_a_gymnasium_id_it_does_not_know_by_heart(tmp_path, capsys):
    f = tmp_path / "env.rdr"
    f.write_text("@env CartPole-v0\nIF 1==1 : EXPLORE\n")  # CartPole-v0: not in KNOWN_ENV_IDS
    code, out, _ = run(capsys, "check", str(f))
    assert code == 0 and ": ok (" in out


def test_check_missing_file_is_exit_2(tmp_path, capsys):
    code, _, err = run(capsys, "check", str(tmp_path / "nope.rdr"))
    assert code == 2 and "cannot read" in err


def test_check_binary_file_is_a_located_error(tmp_path, capsys):
    f = tmp_path / "bin.rdr"
    f.write_bytes(b"IF a: A\n\x00\x01\x02")
    code, _, err = run(capsys, "check", str(f))
    assert code == 1 and err.startswith(f"{f}:2:1: ") and "NUL" in err


def test_fmt_in_place_check_and_diff(tmp_path, capsys):
    f = tmp_path / "kb.rdr"
    f.write_text(MESSY)
    os.chmod(f, 0o640)
    code, _, err = run(capsys, "fmt", "--check", str(f))
    assert code == 1 and "would reformat" in err and f.read_text() == MESSY
    code, out, _ = run(capsys, "fmt", "--diff", str(f))
    assert (
        code == 1 and "-IF 1==1 :EXPLORE" in out and "+IF 1 == 1: EXPLORE" in out and f.read_text() == MESSY
    )
    code, _, err = run(capsys, "fmt", str(f))
    assert code == 0 and "reformatted" in err
    assert f.read_text() == CANON
    assert os.stat(f).st_mode & 0o777 == 0o640  # the file keeps its mode
    assert [p.name for p in tmp_path.iterdir()] == ["kb.rdr"]  # no temporary file left
    code, _, err = run(capsys, "fmt", "--check", str(f))
    assert code == 0 and err == ""


def test_fmt_leaves_an_invalid_file_alone(tmp_path, capsys):
    f = tmp_path / "kb.rdr"
    f.write_text("IF a: A\n  IF b\n")
    code, _, err = run(capsys, "fmt", str(f))
    assert code == 1 and "no conclusion" in err
    assert f.read_text() == "IF a: A\n  IF b\n"


def test_fmt_stdin_to_stdout():
    done = subprocess.run(
        [sys.executable, "-m", "rdrkit", "fmt", "-"],
        input=MESSY,
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=60,
    )
    assert done.returncode == 0 and done.stdout == CANON


def test_show_draws_the_tree(capsys):
    code, out, _ = run(capsys, "show", "--ascii", str(KBS / "typeset" / "mc_half.rdr"))
    assert code == 0
    lines = out.splitlines()
    assert lines[0] == "MC-HALF  (rdrkit/MountainCar-v0, 4 rules, depth 3)"
    assert lines[1].startswith("IF 1 == 1 -> EXPLORE")
    assert lines[2].startswith("`- TRUE  IF position < -0.53 -> GO RIGHT")
    assert lines[3].startswith("   |- TRUE  IF velocity >= 0 -> GO RIGHT")
    assert lines[4].startswith("   `- FALSE IF velocity < 0 -> GO LEFT")


def test_classify_text(capsys):
    code, out, _ = run(
        capsys, "classify", str(KBS / "typeset" / "mc_half.rdr"), "--case", "position=-0.2,velocity=-0.01"
    )
    assert code == 0
    assert out.splitlines()[0].startswith("conclusion: GO LEFT")
    assert "failed" in out and "position=-0.2" in out


def test_classify_json(capsys):
    code, out, _ = run(
        capsys,
        "classify",
        str(KBS / "sc_avoid.rdr"),
        "--json",
        "--case",
        "left=1,right=0,right-front-close=false,left-front-close=0",
    )
    assert code == 0
    data = json.loads(out)
    assert data["conclusion"] == "TURN RIGHT" and data["advice"] == "TURN RIGHT"
    assert data["classification_line"] == data["insertion_line"]
    assert data["slot"] == "true"
    assert [(s["path"], s["held"]) for s in data["trace"]] == [("", True), ("T", False), ("TF", True)]
    assert data["trace"][1]["values"] == {"right": False, "right-front-close": False}
    assert data["case"]["left"] is True  # 1 read as true: the header says left is bool


def test_classify_no_advice_and_false_slot(capsys):
    _, out, _ = run(
        capsys,
        "classify",
        str(KBS / "typeset" / "mc_half.rdr"),
        "--json",
        "--case",
        "position=0,velocity=0.01",
    )
    data = json.loads(out)
    assert data["conclusion"] == "EXPLORE" and data["advice"] is None
    assert data["slot"] == "false" and data["insertion_line"] == 24


def test_classify_bad_case_is_exit_2(capsys):
    code, _, err = run(
        capsys, "classify", str(KBS / "typeset" / "mc_half.rdr"), "--case", "positon=0,velocity=0"
    )
    assert code == 2 and "did you mean 'position'" in err
    code, _, err = run(capsys, "classify", str(KBS / "typeset" / "mc_half.rdr"), "--case", "position=")
    assert code == 2 and "--case:1:" in err


def test_no_traceback_whatever_the_input(tmp_path):
    f = tmp_path / "x.rdr"
    f.write_bytes(b"\xff\xfe\x00garbage(((\n\t  IF")
    for cmd in (["check"], ["fmt"], ["show"], ["classify", "--case", "a=1"]):
        done = subprocess.run(
            [sys.executable, "-m", "rdrkit", *cmd, str(f)],
            capture_output=True,
            text=True,
            cwd=ROOT,
            timeout=60,
        )
        assert done.returncode in (1, 2)
        assert "Traceback" not in done.stderr and "internal error" not in done.stderr


@pytest.mark.parametrize("command", ["check", "fmt --check", "show", "classify --case position=0,velocity=0"])
def test_core_commands_import_no_heavy_modules(command):
    code = (
        "import sys; from rdrkit.cli import main; main(sys.argv[1:]);"
        "print(sorted(m for m in ('numpy', 'gymnasium', 'textual') if m in sys.modules), file=sys.stderr)"
    )
    args = command.split()
    done = subprocess.run(
        [sys.executable, "-c", code, args[0], str(KBS / "mc_full.rdr"), *args[1:]],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=60,
    )
    assert done.stderr.strip().splitlines()[-1] == "[]"


# -- one verdict, one error style, every option checked -------------------------------------

TYPO = "@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n  IF velocty > 0 : GO RIGHT\n"


def test_check_rejects_a_feature_the_header_does_not_declare(tmp_path, capsys):
    p = tmp_path / "typo.rdr"
    p.write_text(TYPO)
    for argv in (["check", str(p)], ["classify", str(p), "--case", "velocity=0.01"], ["show", str(p)]):
        code, _, err = run(capsys, *argv)
        assert code == 1 and f"{p}:3:6: error: unknown feature 'velocty'; did you mean 'velocity'?" in err


def test_syntax_errors_say_error(tmp_path, capsys):
    p = tmp_path / "bad.rdr"
    p.write_text("IF 1==1: A\n  IF velocity => 0: B\n")
    assert run(capsys, "check", str(p))[2].startswith(f"{p}:2:15: error: unexpected '=>'")


def test_bundled_knowledge_bases_by_name(capsys):
    code, out, _ = run(capsys, "show", "mc_full")
    assert code == 0 and out.startswith("MC-FULL")
    assert run(capsys, "check", "rules:mc_half")[0] == 0
    code, _, err = run(capsys, "show", "mc_fulll")
    assert code == 2 and "did you mean the bundled knowledge base 'mc_full'?" in err


@pytest.mark.parametrize(
    ("case", "message"),
    [
        (["velocity=0.01", "velocity=0.02"], "--case gives velocity twice"),
    ],
)
def test_case_values_are_checked(case, message, capsys):
    argv = ["classify", "mc_full"] + [a for c in case for a in ("--case", c)]
    code, _, err = run(capsys, *argv)
    assert code == 2 and message in err


def test_a_case_missing_a_feature_is_located_at_the_rule(tmp_path, capsys):
    p = tmp_path / "x.rdr"
    p.write_text("IF 1==1: A\n  IF x > 0: B\n")
    code, _, err = run(capsys, "classify", str(p), "--case", "y=1")
    assert code == 2 and f"{p}:2:3: error: this rule reads 'x'" in err


def test_usage_errors_name_the_command(capsys):
    for argv in (["check", "--quite", "x.rdr"], ["check", "--quite"]):  # not "FILE is required"
        code, _, err = run(capsys, *argv)
        assert code == 2 and err.startswith("usage: rdrkit check"), err
        assert "unrecognized option --quite; did you mean --quiet?" in err
    code, _, err = run(capsys, "chek", "x.rdr")
    assert code == 2 and "unknown command 'chek'; did you mean 'check'?" in err
    code, out, _ = run(capsys, "help", "fmt")
    assert code == 0 and out.startswith("usage: rdrkit fmt")
    code, _, err = run(capsys, "validate", "mc_full", "--seed", "-1")
    assert code == 2 and "--seed: must be 0 or more" in err
    code, _, err = run(capsys, "lint", "mc_full", "--unsafe-fixes")
    assert code == 2 and "--unsafe-fixes only takes effect with --fix" in err


def test_diff_takes_bundled_knowledge_bases_by_name(capsys):
    code, out, err = run(capsys, "diff", "mc_full", "rules:mc_half")
    assert code == 1 and "regions classified differently" in out, err


def test_validate_takes_the_environment_from_the_header(capsys):
    code, out, _ = run(capsys, "validate", "mc_full", "--states", "20")
    assert code == 0 and "rdrkit/MountainCar-v0" in out


def test_lint_fix_on_stdin_prints_the_fixed_text(monkeypatch, capsys):
    import io

    text = "IF 1==1 : EXPLORE\n\tIF velocity > 0 : GO RIGHT\n"
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(text.encode())))
    monkeypatch.setattr(sys, "stdout", io.TextIOWrapper(io.BytesIO(), write_through=True))
    assert main(["lint", "--fix", "-"]) == 0
    sys.stdout.buffer.seek(0)
    assert sys.stdout.buffer.read() == text.replace("\t", "  ").encode()


def test_hidden_unsafe_fixes_are_counted(tmp_path, capsys):
    p = tmp_path / "typo.rdr"
    p.write_text(TYPO)
    code, out, _ = run(capsys, "lint", str(p))
    assert (
        code == 1
        and "No fixes available (1 hidden fix can be enabled with the --unsafe-fixes option)." in out
    )
    code, out, err = run(capsys, "lint", str(p), "--fix", "--unsafe-fixes")
    assert code == 0 and "applied 1 fix" in err and "velocity > 0" in p.read_text()


def test_lint_does_not_loop_on_a_symlink_cycle(tmp_path, capsys):
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "kb.rdr").write_text("IF 1==1 : EXPLORE\n")
    (tmp_path / "a" / "loop").symlink_to(tmp_path / "a")
    code, out, err = run(capsys, "lint", str(tmp_path))
    assert code == 0 and "internal error" not in err and "1 file" not in out


def test_summaries_have_one_source():
    import importlib

    from rdrkit.cli import COMMANDS, SUMMARIES

    for name, module in COMMANDS.items():
        assert not hasattr(importlib.import_module(f"rdrkit.commands.{module}"), "HELP"), name
    assert "one experiment" not in SUMMARIES["experiment"]  # a config holds several


@pytest.mark.parametrize(
    "argv",
    [
        ["test", "mc_full", "--format", "json", "{cases}"],
        ["check", str(KBS / "mc_full.rdr"), "--quiet", str(KBS / "mc_half.rdr")],
        ["lint", str(KBS / "mc_full.rdr"), "--format", "concise", str(KBS / "mc_half.rdr")],
        ["fmt", str(KBS / "mc_full.rdr"), "--check", str(KBS / "mc_full.rdr")],
        ["diff", "mc_full", "--format", "json", "mc_half"],
        ["validate", str(KBS / "mc_full.rdr"), "--states", "20", str(KBS / "mc_half.rdr")],
        ["show", "--ascii", "mc_full", "--format", "text"],
        ["classify", "mc_full", "--case", "position=0,velocity=0.01", "--json"],
    ],
)
def test_options_may_stand_between_positionals(argv, tmp_path, capsys):
    cases = tmp_path / "cases.csv"
    cases.write_text("velocity,position,expected\n0.01,0,GO RIGHT\n")
    code, _, err = run(capsys, *(a.format(cases=cases) for a in argv))
    assert "unrecognized arguments" not in err and "usage:" not in err, err
    assert code in (0, 1), err  # fmt --check of a file not in canonical layout says so: 1


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["teach", "mc_full", "--speed", "-1"], "argument --speed: must be a number 0 or more"),
        (["teach", "mc_full", "--speed", "nan"], "argument --speed: must be a number 0 or more"),
        (["teach", "mc_full", "--demo-speed", "0"], "argument --demo-speed: must be a number above 0"),
        (["teach", "mc_full", "--serve", "--port", "70000"], "argument --port: must be at most 65535"),
        (
            ["fit", "{new}", "--cases", "{cases}", "--max-passes", "0"],
            "argument --max-passes: must be at least 1",
        ),
        (["fit", "{new}", "--cases", "{cases}", "--seed", "-3"], "argument --seed: must be 0 or more"),
        (["validate", "mc_full", "--states", "100000000"], "argument --states: must be at most 1000000"),
    ],
)
def test_every_option_is_checked_before_anything_runs_or_is_written(argv, message, tmp_path, capsys):
    new, cases = tmp_path / "new.rdr", tmp_path / "cases.csv"
    cases.write_text("velocity,position,expected\n0.01,0,GO RIGHT\n")
    code, _, err = run(capsys, *(a.format(new=new, cases=cases) for a in argv))
    assert code == 2 and message in err, err
    assert not new.exists()


def test_lint_and_check_do_not_import_a_module_the_file_names(tmp_path, capsys, monkeypatch):
    # Rules are data: linting or checking a file must not run code it names in `@env module:Id`.
    (tmp_path / "named_by_a_rule_file.py").write_text(f"open({str(tmp_path / 'ran')!r}, 'w').close()\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    f = tmp_path / "env.rdr"
    f.write_text("@env named_by_a_rule_file:X-v0\n@feature x number\nIF x > 0 : A\n")
    assert run(capsys, "check", str(f))[0] == 0
    run(capsys, "lint", str(f))
    assert not (tmp_path / "ran").exists()


def test_the_schema_of_an_uncatalogued_env_is_a_file_check_accepts(tmp_path, capsys):
    # Its generated conclusions used to be `ACTION 0`, which no rule line can write.
    code, out, _ = run(capsys, "schema", "--env", "CartPole-v0")
    assert code == 0 and "@conclusion ACTION-0 -> 0" in out
    f = tmp_path / "cp.rdr"
    f.write_text(out + "IF x0 > 0 : ACTION-1\n")
    code, out, err = run(capsys, "check", str(f))
    assert code == 0 and ": ok (" in out, err
