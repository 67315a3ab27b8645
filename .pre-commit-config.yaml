# pre-commit for rdrkit's own repository (.pre-commit-hooks.yaml is the hooks rdrkit offers to
# other repositories). Every hook runs a tool of the development environment, at the version
# pyproject.toml's `dev` extra pins, so the hooks, CI (.ci/run) and a developer's shell agree:
#
#   pip install -e ".[dev]" && pre-commit install
repos:
  - repo: local
    hooks:
      - id: ruff-format
        name: ruff format
        entry: ruff format
        language: system
        types_or: [python, pyi]
      - id: ruff-check
        name: ruff check
        entry: ruff check --fix
        language: system
        types_or: [python, pyi]
      - id: mypy
        name: mypy
        entry: mypy  # the files and strictness are in [tool.mypy]
        language: system
        pass_filenames: false
        types_or: [python, pyi]
      - id: rdrkit-check
        name: rdrkit check (the bundled knowledge bases)
        entry: rdrkit check --quiet
        language: system
        files: \.rdr$
