"""The documentation site: built strict, then read in headless Chromium as a visitor would.

Slow (a full ``mkdocs build`` and a browser): ``pytest -m slow tests/docs``; ``.ci/run`` runs
it. It needs the ``docs`` extra and Debian's ``chromium`` (playwright drives it by its path,
so no browser is downloaded), and skips without them.
"""

from __future__ import annotations

import http.server
import os
import shutil
import subprocess
import sys
import threading
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not Path(CHROMIUM).exists(), reason="needs Debian's chromium package"),
]

# Read in the page: the highlighted pieces of every .rdr block (Pygments' classes: k keyword,
# kc TRUE/FALSE, nv feature, m number, no conclusion, nd @directive, c1 comment), each with
# its colour and the plain colour of its block's code.
_RDR_PIECES = """() => {
  const pieces = [...document.querySelectorAll('div.language-rdr code span[class]')];
  return pieces.map(s => ({
    text: s.textContent, cls: s.className,
    colour: getComputedStyle(s).color, plain: getComputedStyle(s.closest('code')).color,
  }));
}"""
_COLOURED = {"k", "kc", "nv", "m", "no", "nd", "c1"}


@pytest.fixture(scope="module")
def served(site):
    """The built site over HTTP, as a host would serve it (its search runs in a web worker,
    which browsers refuse from file: URLs)."""

    class Handler(http.server.SimpleHTTPRequestHandler):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, directory=str(site), **kwargs)

        def log_message(self, *args):  # keep the test's output to its findings
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}/"
    server.shutdown()
    thread.join(timeout=10)


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    pytest.importorskip("mkdocs", reason="needs the docs extra: pip install -e '.[docs]'")
    out = tmp_path_factory.mktemp("site")
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    done = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        env=env,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    return out


@pytest.mark.parametrize(
    ("page", "heading"),
    [
        ("index.html", "rdrkit"),
        ("rules/redundant-exception.html", "redundant-exception (RDR104)"),
        ("api.html", "Python API"),
    ],
)
def test_the_page_renders_with_highlighted_rdr(served, page, heading):
    playwright = pytest.importorskip("playwright.sync_api")
    with playwright.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        try:
            view = browser.new_page()
            errors: list[str] = []
            view.on("pageerror", lambda err: errors.append(str(err)))
            view.goto(served + page)
            assert view.locator("article h1").first.inner_text().strip().rstrip("¶").strip() == heading
            pieces = view.evaluate(_RDR_PIECES)
            if os.environ.get("RDRKIT_SCREENSHOTS"):
                view.screenshot(path=str(ROOT / "docs" / "img" / f"site-{Path(page).stem}.png"))
        finally:
            browser.close()
    assert errors == []
    assert "IF" in {p["text"] for p in pieces if p["cls"] == "k"}, "no highlighted .rdr block on the page"
    assert {"k", "m", "no"} <= {p["cls"] for p in pieces}
    uncoloured = [p for p in pieces if p["cls"] in _COLOURED and p["colour"] == p["plain"]]
    assert uncoloured == []


def test_the_api_page_documents_the_public_classes(site):
    text = (site / "api.html").read_text(encoding="utf-8")
    for name in (
        "rdrkit.policy.RulePolicy",
        "rdrkit.wrappers.RuleAdvice",
        "rdrkit.kb.KnowledgeBase",
        "rdrkit.agents.trainer.Trainer",
        "rdrkit.authoring.expert.Expert",
    ):
        assert f'id="{name}"' in text, name


def test_the_cli_page_is_every_command_help(site):
    from rdrkit.cli import SUMMARIES

    text = (site / "cli.html").read_text(encoding="utf-8")
    for name in SUMMARIES:
        assert f"usage: rdrkit {name}" in text, name
