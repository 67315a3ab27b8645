# pre-commit hooks for repositories that keep ripple-down rule knowledge bases (.rdr files).
#
#   repos:
#     - repo: <this repository>
#       rev: <a tag or commit>
#       hooks:
#         - id: rdrkit-lint
#         - id: rdrkit-fmt
#
# rdrkit-lint fails the commit on findings (configure rules in [tool.rdrkit.lint] of the
# repository's pyproject.toml, or pass args: ["--fail-level", "error"]); rdrkit-fmt rewrites
# files into the canonical layout, which pre-commit reports as a change to review and stage.
- id: rdrkit-lint
  name: rdrkit lint
  description: Find mistakes in ripple-down rule knowledge bases (unreachable rules, unknown features, ...).
  entry: rdrkit lint
  language: python
  files: \.rdr$
  types: [text]
- id: rdrkit-fmt
  name: rdrkit fmt
  description: Rewrite ripple-down rule knowledge bases in the canonical layout.
  entry: rdrkit fmt
  language: python
  files: \.rdr$
  types: [text]
