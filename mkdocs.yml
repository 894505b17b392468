# The manual: `mkdocs build --strict` (CI, into site/) or `mkdocs serve` while writing.
# docs/hooks.py generates the task-file reference from forcectl's JSON Schema at build time.
site_name: forcectl
site_description: Experiment runner for constraint-based robot motion with force control
docs_dir: docs
site_dir: site
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - search.highlight
    - content.code.copy
  palette:
    - scheme: default
      primary: indigo

extra_css:
  - stylesheets/extra.css

hooks:
  - docs/hooks.py

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: null
            show_source: false
            show_root_toc_entry: false
            members_order: source
            heading_level: 3
            show_root_heading: true
            show_signature_annotations: true
            separate_signature: true

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.inlinehilite

exclude_docs: |
  /hooks.py
  __pycache__/

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Using forcectl:
      - Writing a task: tasks.md
      - Task file reference: reference.md
      - Sweeps: sweeps.md
      - Regression checks: check.md
      - Stability analysis: stability.md
      - The thesis, reproduced: reproduce.md
      - The MuJoCo plant: mujoco.md
      - Sensorless force and friction: sensorless.md
      - Solver backends: solvers.md
      - Log format and Foxglove: log-format.md
      - Bring your own robot: robots.md
  - Developers:
      - Python API: api.md
      - Architecture: architecture.md
      - Benchmarks: benchmarks.md
