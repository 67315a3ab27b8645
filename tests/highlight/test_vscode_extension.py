"""The VS Code extension's manifest agrees with the grammar and the language server.

The extension itself is built and its grammar tested by ``.ci/run`` (``npm test``, ``vsce
package`` in editors/vscode); these checks need no node.
"""

from __future__ import annotations

import json
import re

from .reference import ROOT

VSCODE = ROOT / "editors" / "vscode"


def _json(name: str) -> dict:
    return json.loads((VSCODE / name).read_text(encoding="utf-8"))


def test_the_manifest_names_the_grammar_the_language_and_the_server():
    manifest = _json("package.json")
    contributes = manifest["contributes"]
    (language,) = contributes["languages"]
    assert language["id"] == "rdr" and language["extensions"] == [".rdr"]
    (grammar,) = contributes["grammars"]
    tm = json.loads((VSCODE / grammar["path"]).read_text(encoding="utf-8"))
    assert grammar["scopeName"] == tm["scopeName"] == "source.rdr"
    settings = contributes["configuration"]["properties"]
    assert settings["rdrkit.path"]["default"] == "rdrkit" and settings["rdrkit.args"]["default"] == ["lsp"]
    assert "vscode-languageclient" in manifest["dependencies"]
    extension = (VSCODE / manifest["main"]).read_text(encoding="utf-8")
    assert 'get("path", "rdrkit")' in extension and "LanguageClient" in extension


def test_comments_and_indentation_follow_the_language():
    config = _json("language-configuration.json")
    assert config["comments"]["lineComment"] == "#"
    indent = re.compile(config["indentationRules"]["increaseIndentPattern"])
    # a rule line that wraps after its colon puts its conclusion one level deeper
    assert indent.match("  IF right OR right-front-close:")
    assert indent.match("IF velocity > 0:   # the conclusion follows")
    assert not indent.match("  IF velocity > 0: GO RIGHT")
    assert not indent.match("@feature velocity number")


def test_nothing_built_or_installed_is_committed():
    ignored = (VSCODE / ".gitignore").read_text(encoding="utf-8").split()
    assert "node_modules/" in ignored and "*.vsix" in ignored
    assert (VSCODE / "package-lock.json").is_file()
