"""mkdocs hook: the pages made at build time, so that none of them is a hand-copied text.

- ``index.md``: the README (its links to ``docs/`` made relative to the site);
- ``reproduction.md``: REPRODUCTION.md, and ``figures.md``'s images: the figures the
  reproduction's committed runs drew (``experiments/*/figures/``);
- ``cli.md``: every command's ``--help``, from the parsers themselves;
- ``knowledge-bases.md``: the bundled knowledge bases, highlighted;
- ``notebook.md``: the notebook ``docs/notebook.ipynb``, as text and code.

The lint rule pages are ``docs/rules/``, written by ``python -m rdrkit.lint.docs`` from the
rule modules (a test checks they are current).
"""

from __future__ import annotations

import contextlib
import io
import os
import re
from pathlib import Path

from mkdocs.structure.files import File, Files

ROOT = Path(__file__).resolve().parents[2]
# The terminal screenshots: the teaching session's own SVG snapshots (tests/tui pins them).
SCREENSHOTS = {
    "img/teach-terminal.svg": "test_main_screen[size0].svg",
    "img/teach-step-in.svg": "test_step_in_screen_with_cornerstone[size0].svg",
}
SNAPSHOTS = ROOT / "tests" / "tui" / "__snapshots__" / "test_snapshots"
FIGURES = {
    "figures/full-run": ROOT / "experiments" / "full-run" / "figures",
    "figures/sweep-run": ROOT / "experiments" / "sweep-run" / "figures",
    "figures/why": ROOT / "experiments" / "why",
}
_LINK = re.compile(r"\]\((?!https?:|#)([^)\s]+)\)")


def _relinked(markdown: str) -> str:
    """A top-level file's links, as the site's pages see them."""

    def move(m: re.Match[str]) -> str:
        target = m.group(1)
        if target.startswith("docs/"):
            target = target[len("docs/") :]
            if target.rstrip("/") == "rules":
                target = "rules/README.md"
        elif target == "REPRODUCTION.md":
            target = "reproduction.md"
        elif target.rstrip("/") == "knowledge_bases":
            target = "knowledge-bases.md"
        elif target.startswith("experiments/") and target.endswith(".png"):  # a figure, in FIGURES
            target = "figures/" + target[len("experiments/") :].replace("/figures/", "/", 1)
        return f"]({target})"

    return _LINK.sub(move, markdown)


def _with_figures(markdown: str) -> str:
    """REPRODUCTION.md with each figure drawn under its heading ("### Figure 4: ... (`x.png`)")."""

    def draw(m: re.Match[str]) -> str:
        heading, name = m.group(0), m.group(2)
        return f"{heading}\n\n![{m.group(1)}](figures/full-run/{name})"

    return re.sub(r"^### (Figure \d+: [^\n(]*)\(`([\w-]+\.png)`\)$", draw, markdown, flags=re.M)


def cli_markdown() -> str:
    """Every command's help, as ``rdrkit COMMAND --help`` prints it (at 80 columns, the width of the page's code blocks)."""
    from rdrkit.cli import SUMMARIES, main

    def helped(argv: list[str]) -> str:
        out = io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.suppress(SystemExit):
            main(argv)
        return out.getvalue().rstrip()

    old = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "80"
    try:
        parts = [
            "# Command line\n",
            "Generated from the command line's own parsers when the site is built: each section is "
            "what `rdrkit COMMAND --help` prints.\n",
            f"```text\n{helped(['--help'])}\n```\n",
        ]
        for name, summary in SUMMARIES.items():
            parts.append(f"## rdrkit {name}\n\n{summary[0].upper()}{summary[1:]}.\n")
            parts.append(f"```text\n{helped([name, '--help'])}\n```\n")
    finally:
        if old is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = old
    return "\n".join(parts)


def knowledge_bases_markdown() -> str:
    """The bundled knowledge bases, each with its text."""
    from rdrkit.syntax import BUNDLED, bundled_kb, bundled_text

    parts = [
        "# Bundled knowledge bases\n",
        "The paper's rule-based simulated users, shipped with rdrkit (`knowledge_bases/`); "
        '`rdrkit.syntax.bundled_kb("mc_full")` reads one, `--demo rules:mc_full` teaches with it.\n',
    ]
    for name in BUNDLED:
        kb = bundled_kb(name)
        parts.append(f"## {kb.header.title or name}\n\n{kb.header.description or ''}\n")
        parts.append(f"```rdr\n{bundled_text(name).rstrip()}\n```\n")
    return "\n".join(parts)


def notebook_markdown() -> str:
    """docs/notebook.ipynb as a page: its text and its code (CI runs it, tests/docs)."""
    import json

    cells = json.loads((ROOT / "docs" / "notebook.ipynb").read_text(encoding="utf-8"))["cells"]
    parts = []
    for cell in cells:
        source = "".join(cell["source"]).rstrip()
        parts.append(source if cell["cell_type"] == "markdown" else f"```python\n{source}\n```")
    parts.insert(1, "Download [the notebook](notebook.ipynb) to run it (`pip install rdrkit jupyter`).")
    return "\n\n".join(parts) + "\n"


def on_files(files: Files, config: dict, **_: object) -> Files:
    """Add the generated pages and the figures to the site's files."""
    pages = {
        "index.md": _relinked((ROOT / "README.md").read_text(encoding="utf-8")),
        "reproduction.md": _with_figures(_relinked((ROOT / "REPRODUCTION.md").read_text(encoding="utf-8"))),
        "cli.md": cli_markdown(),
        "knowledge-bases.md": knowledge_bases_markdown(),
        "notebook.md": notebook_markdown(),
    }
    for uri, content in pages.items():
        files.append(File.generated(config, uri, content=content))
    for prefix, folder in FIGURES.items():
        for image in sorted(folder.glob("*.png")):
            files.append(File.generated(config, f"{prefix}/{image.name}", abs_src_path=str(image)))
    for uri, snapshot in SCREENSHOTS.items():
        files.append(File.generated(config, uri, abs_src_path=str(SNAPSHOTS / snapshot)))
    return files


def _nav_pages(nav: list) -> set[str]:
    pages: set[str] = set()
    for entry in nav:
        value = next(iter(entry.values())) if isinstance(entry, dict) else entry
        if isinstance(value, list):
            pages |= _nav_pages(value)
        else:
            pages.add(value)
    return pages


def on_config(config: dict, **_: object) -> dict:
    """One nav entry per lint rule, in the rules' order, under "Lint"; and any page of docs/
    the nav does not name yet under "More" (a new page is never left out of the site)."""
    from rdrkit.lint.rules import RULES

    nav = config["nav"]
    for section in nav:
        if isinstance(section, dict) and "Lint" in section:
            section["Lint"] += [f"rules/{rule.name}.md" for rule in RULES]
    docs = ROOT / "docs"
    named = _nav_pages(nav)
    more = sorted(
        str(page.relative_to(docs))
        for page in docs.rglob("*.md")
        if "hooks" not in page.parts and str(page.relative_to(docs)) not in named
    )
    if more:
        nav.append({"More": more})
    return config
