"""rdrkit test: cornerstones and case files as tests; hostile case files get located errors."""

import json
from pathlib import Path
from xml.etree import ElementTree as ET

import pytest

from rdrkit.cli import main

KBS = Path(__file__).resolve().parents[2] / "knowledge_bases"
MC = str(KBS / "mc_full.rdr")
TAUGHT = """@feature velocity number [-1, 1]
IF 1 == 1: EXPLORE
  IF velocity > 0: GO RIGHT
    @cornerstone velocity=0.5
    IF velocity > 0.2: GO LEFT
      @cornerstone velocity=0.3
"""


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_bytes(text.encode() if isinstance(text, str) else text)
    return str(p)


def test_passing_cases_exit_0(tmp_path, capsys):
    cases = write(
        tmp_path, "c.csv", "position,velocity,expected,name\n-0.5,0.01,GO RIGHT,right\n-0.5,-0.01,GO LEFT,\n"
    )
    code, out, _ = run(capsys, "test", MC, cases)
    assert code == 0 and "all 2 tests passed (0 cornerstones, 2 cases)" in out


def test_failing_case_names_row_rule_line_and_trace(tmp_path, capsys):
    cases = write(tmp_path, "c.csv", "position,velocity,expected\n-0.5,0.01,GO RIGHT\n-0.5,0,GO RIGHT\n")
    code, out, _ = run(capsys, "test", MC, cases)
    assert code == 1
    assert f"{cases}:3: expected GO RIGHT, got GO LEFT (rule at {MC}:18)" in out
    assert f"{MC}:16: IF velocity > 0  failed  velocity=0" in out


def test_a_cornerstone_captured_by_a_later_rule_fails(tmp_path, capsys):
    kb = write(tmp_path, "t.rdr", TAUGHT)
    code, out, _ = run(capsys, "test", kb)
    assert code == 1
    assert f"{kb}:3: expected GO RIGHT, got GO LEFT (rule at {kb}:5)" in out
    fixed = write(tmp_path, "ok.rdr", TAUGHT.replace("velocity=0.5", "velocity=0.1"))
    assert run(capsys, "test", fixed)[0] == 0


def test_junit_report_has_the_shape_ci_reads(tmp_path, capsys):
    cases = write(tmp_path, "c.csv", "position,velocity,expected\n-0.5,0.01,GO RIGHT\n-0.5,0,GO RIGHT\n")
    kb = write(tmp_path, "t.rdr", TAUGHT)
    out_file = tmp_path / "report.xml"
    code, _, _ = run(capsys, "test", kb, "--format", "junit", "--output", str(out_file))
    assert code == 1
    root = ET.parse(out_file).getroot()
    assert root.tag == "testsuites" and root.get("tests") == "2" and root.get("failures") == "1"
    for suite in root:
        assert suite.tag == "testsuite"
        assert {"name", "tests", "failures", "errors"} <= set(suite.attrib)
        assert int(suite.get("tests")) == len(suite.findall("testcase"))
        for case in suite:
            assert case.tag == "testcase" and {"name", "classname"} <= set(case.attrib)
            for child in case:
                assert child.tag == "failure" and child.get("message")
    failing = root.findall(".//failure")
    assert len(failing) == 1 and "expected GO RIGHT, got GO LEFT" in failing[0].get("message")
    code, out, _ = run(capsys, "test", MC, cases, "--format", "json")
    doc = json.loads(out)
    assert code == 1 and doc["failed"] == 1 and doc["tests"][1]["rule_line"] == 18


@pytest.mark.parametrize(
    "text, located, message",
    [
        ("position,velocty,expected\n1,2,GO LEFT\n", ":1:10:", "did you mean 'velocity'?"),
        ("position,velocity\n-0.5,0.01\n", ":1:1:", "no 'expected' column"),
        ("position,expected\n-0.5,GO LEFT\n", ":1:1:", "lacks the feature(s) velocity"),
        ("position,velocity,expected\n-0.5,abc,GO LEFT\n", ":2:6:", "'abc' is not a number"),
        ("position,velocity,expected\n-0.5,nan,GO LEFT\n", ":2:6:", "not a finite number"),
        ("position,velocity,expected\n-0.5,0.01,GO LFT\n", ":2:11:", "did you mean 'GO LEFT'?"),
        ("position,velocity,expected\n-0.5,0.01\n", ":2:1:", "2 cells, the header 3"),
        ("position,velocity,expected\n-0.5,,GO LEFT\n", ":2:6:", "the cell is empty"),
        ("", ":1:1:", "the case file is empty"),
        ("position,velocity,expected,expected\n-0.5,0.01,GO LEFT,GO RIGHT\n", ":1:28:", "appears twice"),
        ("position,,velocity,expected\n-0.5,1,0.01,GO LEFT\n", ":1:10:", "an empty column name"),
        (b"position,velocity,expected\n-0.5,\xff,GO LEFT\n", ":2:6:", "invalid UTF-8"),
    ],
)
def test_hostile_case_files_are_located_errors(tmp_path, capsys, text, located, message):
    cases = write(tmp_path, "c.csv", text)
    code, out, err = run(capsys, "test", MC, cases)
    assert code == 2 and out == ""
    assert f"{cases}{located}" in err and message in err and "Traceback" not in err


def test_missing_files_and_bad_kb_exit_2(tmp_path, capsys):
    assert run(capsys, "test", MC, str(tmp_path / "none.csv"))[0] == 2
    bad = write(tmp_path, "bad.rdr", "IF velocity => 0: B\n")
    code, _, err = run(capsys, "test", bad)
    assert code == 2 and f"{bad}:1:13:" in err


def test_test_diff_and_show_dot_import_no_heavy_packages():
    import subprocess
    import sys

    code = (
        "import sys; from rdrkit.cli import main; "
        f"main(['diff', {MC!r}, {MC!r}]); main(['test', {MC!r}]); main(['show', {MC!r}, '--format', 'dot']); "
        "print(sorted(m for m in ('numpy', 'gymnasium', 'textual') if m in sys.modules))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip().splitlines()[-1] == "[]"


def test_an_output_that_cannot_be_written_is_an_rdrkit_error(tmp_path, capsys):
    cases = write(tmp_path, "c.csv", "position,velocity,expected\n-0.5,0.01,GO RIGHT\n")
    folder = tmp_path / "out"
    folder.mkdir()
    code, _, err = run(capsys, "test", MC, cases, "--format", "junit", "--output", str(folder))
    assert code == 2 and f"rdrkit: error: cannot write {folder}: " in err


def test_a_named_fifo_nobody_writes_does_not_hang(tmp_path, capsys):
    import os

    fifo = tmp_path / "cases.csv"
    os.mkfifo(fifo)
    code, _, err = run(capsys, "test", MC, str(fifo))  # refused before it is opened for reading
    assert code == 2 and "not a regular file" in err and "Traceback" not in err
