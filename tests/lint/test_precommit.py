"""The pre-commit hooks work on a scratch repository.

pre-commit itself would build a virtualenv and install rdrkit from the hook repository (a
download), so the first test runs each hook's ``entry`` the way pre-commit does: on the
staged files that match ``files``, in the repository's folder, failing when the command
fails or changes a file. The second uses the real tool with ``repo: local`` when it is
installed, and is skipped otherwise.
"""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
HOOKS = {h["id"]: h for h in yaml.safe_load((ROOT / ".pre-commit-hooks.yaml").read_text())}
MESSY = "IF 1==1 : EXPLORE\n  IF velocity > 0: GO RIGHT\n    NO TRUE NODE\n    IF velocity <=0 GO LEFT\n"
BROKEN = "IF 1==1 : EXPLORE\n  IF velocity > 0 AND velocity < -0.01 : GO RIGHT\n"


def git(repo: Path, *args: str) -> str:
    env = dict(
        os.environ,
        GIT_AUTHOR_NAME="t",
        GIT_AUTHOR_EMAIL="t@example.org",
        GIT_COMMITTER_NAME="t",
        GIT_COMMITTER_EMAIL="t@example.org",
    )
    return subprocess.run(
        ["git", *args], cwd=repo, check=True, capture_output=True, text=True, env=env
    ).stdout


@pytest.fixture
def repo(tmp_path):
    git(tmp_path, "init", "-q")
    (tmp_path / "kb").mkdir()
    (tmp_path / "kb" / "full.rdr").write_text(MESSY)
    (tmp_path / "notes.txt").write_text("not a rule file\n")
    git(tmp_path, "add", ".")
    return tmp_path


def run_hook(repo: Path, hook_id: str) -> tuple[int, bool, str]:
    """(exit code, whether files changed, output) of one hook on the staged files, as pre-commit runs it."""
    hook = HOOKS[hook_id]
    files = [f for f in git(repo, "diff", "--cached", "--name-only").split() if re.search(hook["files"], f)]
    before = {f: (repo / f).read_bytes() for f in files}
    argv = shlex.split(hook["entry"])
    assert argv[0] == "rdrkit"  # the console script; here run as the module, from this checkout
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.run(
        [sys.executable, "-m", "rdrkit", *argv[1:], *hook.get("args", []), *files],
        cwd=repo,
        capture_output=True,
        text=True,
        env=env,
    )
    changed = any((repo / f).read_bytes() != b for f, b in before.items())
    return proc.returncode, changed, proc.stdout + proc.stderr


def test_hooks_are_declared_for_rdr_files():
    assert set(HOOKS) == {"rdrkit-lint", "rdrkit-fmt"}
    for hook in HOOKS.values():
        assert hook["language"] == "python" and re.search(hook["files"], "a/b.rdr")
        assert not re.search(hook["files"], "notes.txt")


def test_hooks_on_a_scratch_repository(repo):
    code, changed, out = run_hook(repo, "rdrkit-lint")
    assert (code, changed) == (0, False), out  # the paper's MC-FULL lints clean
    code, changed, _ = run_hook(repo, "rdrkit-fmt")
    assert changed  # pre-commit fails a hook that modifies files
    git(repo, "add", ".")
    assert run_hook(repo, "rdrkit-fmt")[:2] == (0, False)  # formatted: a second run changes nothing
    (repo / "kb" / "bad.rdr").write_text(BROKEN)
    git(repo, "add", ".")
    code, changed, out = run_hook(repo, "rdrkit-lint")
    assert code == 1 and not changed and "unsatisfiable-condition" in out


@pytest.mark.skipif(shutil.which("pre-commit") is None, reason="pre-commit is not installed")
def test_with_the_real_pre_commit_tool(repo):
    config = {
        "repos": [
            {
                "repo": "local",
                "hooks": [
                    {
                        **HOOKS["rdrkit-lint"],
                        "language": "system",
                        "entry": f"{sys.executable} -m rdrkit lint",
                    },
                ],
            }
        ]
    }
    (repo / ".pre-commit-config.yaml").write_text(yaml.safe_dump(config))
    git(repo, "add", ".")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    ok = subprocess.run(
        ["pre-commit", "run", "--all-files"], cwd=repo, capture_output=True, text=True, env=env
    )
    assert ok.returncode == 0, ok.stdout + ok.stderr
    (repo / "kb" / "bad.rdr").write_text(BROKEN)
    git(repo, "add", ".")
    bad = subprocess.run(
        ["pre-commit", "run", "--all-files"], cwd=repo, capture_output=True, text=True, env=env
    )
    assert bad.returncode == 1 and "unsatisfiable-condition" in bad.stdout
