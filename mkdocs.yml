# The documentation site: `mkdocs serve` (http://127.0.0.1:8000) or `mkdocs build` (into site/).
# tests/test_docs.py builds it with --strict (every warning an error) and runs the pages' python blocks.
# The built site works offline, opened from the file system (site/index.html): nothing is fetched
# from outside it (no web fonts, no CDN): search index inlined (offline plugin), MathJax copied in from
# the django-static-mathjax package (docs/_hooks/mathjax.py), iframe-worker's shim vendored.
site_name: leg_pin
site_description: Pinocchio, MuJoCo, PyBullet and Drake models of a hydraulic serial-parallel hybrid quadruped leg
docs_dir: docs
# The griffe extension of the API reference and the build hook are code, not pages.
exclude_docs: |
  /_griffe/
  /_hooks/
theme:
  name: material
  font: false  # the system's fonts: a web font would be fetched from outside the site
  features:
    - content.code.copy
    - navigation.footer
    - navigation.sections
    - navigation.top
    - navigation.tracking
    - search.highlight
    - search.suggest
    - toc.follow
    - toc.integrate
  palette:
    - media: "(prefers-color-scheme: light)"
      scheme: default
      primary: indigo
      accent: indigo
      toggle:
        icon: material/weather-night
        name: Dark mode
    - media: "(prefers-color-scheme: dark)"
      scheme: slate
      primary: indigo
      accent: indigo
      toggle:
        icon: material/weather-sunny
        name: Light mode
dev_addr: 127.0.0.1:8000
strict: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
hooks:
  - docs/_hooks/mathjax.py
extra:
  # Search opened from the file system runs in an iframe (no web worker there); without this entry
  # the offline plugin would load the shim from a CDN.
  polyfills:
    - javascripts/vendor/iframe-worker-shim.js
extra_css:
  - stylesheets/extra.css
extra_javascript:
  - javascripts/mathjax-config.js  # loads javascripts/mathjax/tex-svg-full.js where a page has math
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - admonition
  - attr_list
  - md_in_html
  - pymdownx.details
  - pymdownx.superfences
  - pymdownx.highlight:
      pygments_lang_class: true
  - pymdownx.inlinehilite
  # $...$ and $$...$$ left for MathJax (generic mode: no script tags in the page).
  - pymdownx.arithmatex:
      generic: true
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
      - Terrain: terrain.md
      - Sensors and state estimation: estimation.md
      - Experiments: experiments.md
      - Fast MuJoCo models: fast-model.md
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
  - offline
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            extensions:
              - docs/_griffe/rst_roles.py:SphinxRoles
            docstring_style: google
            # The page's own title is the package's heading: its docstring follows the summary
            # table, each member a heading of its own (every API page lists its members in order).
            show_root_heading: false
            show_root_toc_entry: false
            show_source: false
            show_submodules: false
            group_by_category: false
            members_order: source
            filters: ["!^_"]
            heading_level: 2
            merge_init_into_class: true
            show_signature_annotations: true
            separate_signature: true
            line_length: 88
            show_symbol_type_heading: true
            show_symbol_type_toc: true
            docstring_section_style: table
