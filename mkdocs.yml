# The documentation site: `mkdocs serve` (http://127.0.0.1:8000) or `mkdocs build` (into site/).
# tests/test_docs.py builds it with --strict (every warning an error) and runs the pages' python blocks.
site_name: leg_pin
site_description: Pinocchio, MuJoCo, PyBullet and Drake models of a hydraulic serial-parallel hybrid quadruped leg
docs_dir: docs
# The griffe extension of the API reference is code, not a page.
exclude_docs: |
  /_griffe/
theme:
  name: readthedocs
  navigation_depth: 3
dev_addr: 127.0.0.1:8000
strict: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code
  - admonition
nav:
  - Home: index.md
  - "Tutorial: study your own leg": tutorial.md
  - User guide:
      - Commands: commands.md
      - Conventions and file formats: conventions.md
      - The model and its dynamics: model.md
      - Loading the models in other tools: loading.md
      - MuJoCo, PyBullet and Drake: simulators.md
      - Walking: walking.md
      - The paper's analyses: paper.md
      - Designing the leg: design.md
      - Recorded motion in the browser: viewer.md
  - Measured results: results.md
  - API reference:
      - Overview: api/index.md
      - leg_pin: api/leg_pin.md
      - leg_pin.model: api/model.md
      - leg_pin.hydraulics: api/hydraulics.md
      - leg_pin.loaders: api/loaders.md
      - leg_pin.dynamics: api/dynamics.md
      - leg_pin.motion: api/motion.md
      - leg_pin.quadruped: api/quadruped.md
      - leg_pin.control: api/control.md
      - leg_pin.baselines: api/baselines.md
      - leg_pin.sim: api/sim.md
      - leg_pin.analysis: api/analysis.md
      - leg_pin.viewer: api/viewer.md
      - leg_pin.design: api/design.md
      - leg_pin.errors: api/errors.md
  - Development: development.md
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            extensions:
              - docs/_griffe/rst_roles.py:SphinxRoles
            docstring_style: google
            show_root_heading: true
            show_root_full_path: true
            show_source: false
            show_submodules: false
            members_order: source
            filters: ["!^_"]
            heading_level: 2
            merge_init_into_class: true
            show_signature_annotations: true
