"""docs/lsp.md's editor setups, run in the real editors as Debian installs them.

Each test takes the setup from docs/lsp.md word for word, starts the editor headless on a file
with a misspelt feature, and waits for the language server's diagnostic to reach the editor's
own diagnostics (Neovim's ``vim.diagnostic``, Emacs's flymake). ``rdrkit`` is found on the
``PATH`` as the docs say, so the virtual environment's ``bin`` is put first. Skipped without
the editor (``apt-get install neovim``; ``apt-get install emacs-nox elpa-eglot``) or without
the lsp extra.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
LSP_MD = ROOT / "docs" / "lsp.md"
BAD = "@env rdrkit/MountainCar-v0\nIF TRUE: EXPLORE\n  IF velocty > 0: GO RIGHT\n"
EXPECTED = "unknown feature 'velocty'; did you mean 'velocity'?"

pytest.importorskip("pygls", reason="needs the lsp extra: pip install 'rdrkit[lsp]'")


def setup_from_docs(heading: str, language: str) -> str:
    """The first ```language block after ``heading`` in docs/lsp.md."""
    text = LSP_MD.read_text(encoding="utf-8")
    at = text.index(f"\n{heading}\n")
    m = re.compile(rf"^```{language}\n(.*?)^```$", re.M | re.S).search(text, at)
    assert m is not None, f"no {language} block under {heading!r} in docs/lsp.md"
    return m.group(1)


def _env(tmp_path: Path) -> dict[str, str]:
    # The rdrkit this test runs under, first on the PATH; a home of its own (no user config).
    bin_dir = str(Path(sys.executable).parent)
    assert (Path(bin_dir) / "rdrkit").exists(), "the rdrkit console script is not beside python"
    home = tmp_path / "home"
    home.mkdir()
    return {**os.environ, "PATH": bin_dir + os.pathsep + os.environ["PATH"], "HOME": str(home)}


@pytest.mark.skipif(shutil.which("nvim") is None, reason="needs Neovim (apt-get install neovim)")
def test_neovim_07_setup_shows_the_servers_diagnostics(tmp_path):
    (tmp_path / "init.lua").write_text(setup_from_docs("### Neovim 0.7 (Debian 12)", "lua"), encoding="utf-8")
    (tmp_path / "bad.rdr").write_text(BAD, encoding="utf-8")
    (tmp_path / "check.lua").write_text(
        """vim.wait(60000, function() return #vim.diagnostic.get(0) > 0 end, 100)
local lines = {}
for _, d in ipairs(vim.diagnostic.get(0)) do
  local message = d.message:gsub("\\n", " ")
  table.insert(lines, string.format("%d\\t%d\\t%s", d.lnum + 1, d.severity, message))
end
vim.fn.writefile(lines, "out.txt")
vim.cmd("qa!")
""",
        encoding="utf-8",
    )
    done = subprocess.run(
        ["nvim", "--headless", "-u", "init.lua", "-c", "luafile check.lua", "bad.rdr"],
        cwd=tmp_path,
        env=_env(tmp_path),
        capture_output=True,
        text=True,
        timeout=120,
        stdin=subprocess.DEVNULL,
    )
    out = tmp_path / "out.txt"
    assert done.returncode == 0 and out.exists(), done.stdout + done.stderr
    found = out.read_text(encoding="utf-8").splitlines()
    assert found, "no diagnostic reached Neovim"
    line, severity, message = found[0].split("\t", 2)
    assert (line, severity) == ("3", "1") and EXPECTED in message  # line 3, an error


@pytest.mark.skipif(
    shutil.which("emacs") is None, reason="needs Emacs (apt-get install emacs-nox elpa-eglot)"
)
def test_emacs_eglot_setup_shows_the_servers_diagnostics(tmp_path):
    (tmp_path / "init.el").write_text(setup_from_docs("## Emacs", "elisp"), encoding="utf-8")
    (tmp_path / "bad.rdr").write_text(BAD, encoding="utf-8")
    (tmp_path / "check.el").write_text(
        """(find-file (expand-file-name "bad.rdr"))
;; What the command loop does after a command: eglot-ensure connects from post-command-hook.
(run-hooks 'post-command-hook)
(let ((deadline (+ (float-time) 60)))
  (while (and (null (flymake-diagnostics)) (< (float-time) deadline))
    (accept-process-output nil 0.2)))
(let ((found (mapcar (lambda (d)
                       (format "%s\\t%s\\t%s\\n" (line-number-at-pos (flymake-diagnostic-beg d))
                               (flymake-diagnostic-type d)
                               (replace-regexp-in-string "\\n" " " (flymake-diagnostic-text d))))
                     (flymake-diagnostics))))
  (with-temp-file (expand-file-name "out.txt") (apply #'insert found)))
(kill-emacs 0)
""",
        encoding="utf-8",
    )
    # --eval (package-initialize): what Emacs does before init.el, activating Debian's elpa-eglot
    # (a no-op where eglot is built in).
    done = subprocess.run(
        ["emacs", "--batch", "--eval", "(package-initialize)", "-l", "init.el", "-l", "check.el"],
        cwd=tmp_path,
        env=_env(tmp_path),
        capture_output=True,
        text=True,
        timeout=120,
        stdin=subprocess.DEVNULL,
    )
    out = tmp_path / "out.txt"
    if done.returncode != 0 and "Cannot open load file" in done.stderr and "eglot" in done.stderr:
        pytest.skip("needs eglot (apt-get install elpa-eglot, or Emacs 29)")
    assert done.returncode == 0 and out.exists(), done.stdout + done.stderr
    found = out.read_text(encoding="utf-8").splitlines()
    assert found, "no diagnostic reached flymake"
    line, kind, message = found[0].split("\t", 2)
    assert (line, kind) == ("3", "eglot-error") and EXPECTED in message
