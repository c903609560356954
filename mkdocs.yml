site_name: auvpath
site_description: Path-following control of autonomous underwater vehicles (LS07, LJ08, Z21)
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Scenario format: scenario-format.md
  - Controllers:
      - Kinematic (LS07 Prop. 1): controllers/kinematic.md
      - Dynamic (LS07 Prop. 2): controllers/dynamic.md
      - Robust (LJ08): controllers/robust.md
      - Adaptive fuzzy (Z21): controllers/fuzzy.md
      - Fuzzy SMC (Z21 baseline): controllers/fsmc.md
      - Line of sight (PLOS, ILOS, ALOS): controllers/los.md
  - Ocean currents: currents.md
  - Realistic conditions: realistic.md
  - Vehicles (6-DOF, REMUS 100): vehicles.md
  - MSS's ALOS waypoint mission: mss-mission.md
  - Gallery: gallery.md
  - Studies: studies.md
  - Python API: api.md
  - Rust crate: rust.md
  - Firmware and C API: firmware.md
markdown_extensions:
  - tables
  - admonition
  - attr_list
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.superfences
  - toc:
      permalink: true
extra_javascript:
  - javascripts/mathjax.js
  - https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: numpy
            show_root_heading: true
            show_source: false
            members_order: source
            filters: ["!^_"]
