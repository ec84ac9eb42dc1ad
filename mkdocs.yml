# The documentation site: `pip install '.[docs]'`, then `mkdocs build --strict` (CI, .ci/run) or
# `mkdocs serve`. The build needs no network: no social or privacy plugin, no web fonts.
site_name: hydrocreep
site_description: Creep (stick-slip) check of hydraulic transformer designs
docs_dir: docs
strict: true
theme:
  name: material
  font: false
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - How-to:
      - Judge a design: judge.md
      - Units of your choice: units.md
      - Rate a nameplate: nameplate.md
      - Simulate a start-up: simulate.md
      - Adopt the gate in CI: ci.md
      - Fit a rig run: rig.md
      - Fit a steady-state map: fit-map.md
      - Study tolerances: tolerances.md
      - Run on a Dask cluster: dask.md
  - Reference:
      - Write a spec: spec.md
      - Use it as a library: library.md
      - API reference: api.md
  - The model:
      - The model and its errata: model.md
      - The paper's rig: paper-rig.md
      - Derivations: derivations.md
      - Quantities: quantities.md
  - Verification manual: verification.md
  - Benchmarks and tests: benchmarks.md
  - Testing the tests: testing.md
hooks:
  - tools/mkdocs_hooks.py   # Sphinx roles in docstrings shown as code
markdown_extensions:
  - tables
  - toc:
      permalink: true
  - admonition
  - pymdownx.superfences
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            # the numpydoc sections (Parameters, Returns, Raises, Attributes) as tables, one row a
            # quantity; without a style they ran together into one paragraph, and the * of a unit
            # (kg*m^2, N*m) turned the text between two of them italic
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            heading_level: 2
            members_order: source
            filters: ["!^_"]
