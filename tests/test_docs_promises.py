"""What the docs promise is so: git's drivers, the lint example, the hover text."""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from rdrkit.cli import main

ROOT = Path(__file__).resolve().parents[1]


def _git(repo, *args):
    return subprocess.run(["git", *args], cwd=repo, capture_output=True, text=True, check=True).stdout


@pytest.mark.skipif(shutil.which("git") is None, reason="needs git")
def test_git_log_and_show_run_the_driver_only_with_ext_diff_as_the_docs_say(tmp_path):
    repo = tmp_path / "repo"
    repo.mkdir()
    _git(repo, "init", "-q")
    _git(repo, "config", "user.email", "t@example.org")
    _git(repo, "config", "user.name", "t")
    _git(repo, "config", "diff.rdr.command", f"{sys.executable} -m rdrkit diff --git")
    (repo / ".gitattributes").write_text("*.rdr diff=rdr\n")
    shutil.copy(ROOT / "knowledge_bases" / "mc_full.rdr", repo / "kb.rdr")
    _git(repo, "add", ".")
    _git(repo, "commit", "-qm", "kb")
    text = (repo / "kb.rdr").read_text().replace("IF velocity > 0: GO RIGHT", "IF velocity > 0.01: GO RIGHT")
    (repo / "kb.rdr").write_text(text)
    _git(repo, "commit", "-qam", "edit")
    assert "semantic diff:" not in _git(repo, "show")
    assert "semantic diff:" in _git(repo, "show", "--ext-diff")
    assert "semantic diff:" in _git(repo, "log", "-p", "--ext-diff", "-1")
    doc = (ROOT / "docs" / "authoring.md").read_text()
    assert "`git log -p --ext-diff`" in doc and "`git show --ext-diff`" in doc


def test_the_lint_example_in_docs_lint_md_is_what_lint_prints(capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    doc = (ROOT / "docs" / "lint.md").read_text()
    block = re.search(r"```console\n\$ rdrkit (lint [^\n]+)\n(.*?)```", doc, re.S)
    assert block is not None
    main(block.group(1).split())
    assert capsys.readouterr().out == block.group(2)


def test_the_language_doc_says_which_files_hold_the_typeset_reading():
    doc = (ROOT / "docs" / "language.md").read_text()
    assert "the files keep the paper's\nversion" not in doc and "knowledge_bases/typeset/" in doc


def test_hover_says_the_root_needs_no_cornerstone_only_on_the_root():
    from rdrkit.lsp.analysis import analyse
    from rdrkit.lsp.language import hover

    found = analyse("@env rdrkit/MountainCar-v0\nIF 1==1 : EXPLORE\n  IF velocity < 0: GO LEFT\n", "k.rdr")
    assert "the root needs none" in hover(found, 2, 2)
    below = hover(found, 3, 4)
    assert "the root needs none" not in below and "none recorded" in below
