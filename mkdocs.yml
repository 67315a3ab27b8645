# The documentation site: `pip install -e ".[docs]" && mkdocs build --strict` (.ci/run builds it).
site_name: rdrkit
site_description: Ripple-down rules for people who teach reinforcement-learning agents with rules
docs_dir: docs
site_dir: site
strict: true
use_directory_urls: false  # the built site opens from the file system as well as from a server

theme:
  name: material
  font: false  # the system fonts: the site loads nothing from elsewhere
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      toggle: { icon: material/weather-night, name: Dark mode }
    - scheme: slate
      toggle: { icon: material/weather-sunny, name: Light mode }

extra_css:
  - stylesheets/rdr.css

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

hooks:
  - docs/hooks/rdr_examples.py
  - docs/hooks/generated_pages.py

exclude_docs: |
  hooks/
  img/*.py
  notebooks/.ipynb_checkpoints/

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight:
      anchor_linenums: true
      pygments_lang_class: true  # a block says its language (language-rdr), for styles and tests
  - pymdownx.inlinehilite
  - pymdownx.superfences

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            show_source: false
            show_root_heading: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            docstring_style: google
            filters: ["!^_"]

nav:
  - Home: index.md
  - The language: language.md
  - Authoring: authoring.md
  - Teaching: teaching.md
  - Lint:
      - lint.md
      - Rules: rules/README.md  # then one page per rule, added by docs/hooks/generated_pages.py
  - Editors: lsp.md
  - Environments: environments.md
  - Agents: agents.md
  - Experiments: experiments.md
  - Reproduction: reproduction.md
  - Figures: figures.md
  - Reliability: reliability.md
  - Architecture: architecture.md
  - Reference:
      - Command line: cli.md
      - Python API: api.md
      - Bundled knowledge bases: knowledge-bases.md
      - In a notebook: notebook.md
