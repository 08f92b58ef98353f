# The documentation site: `mkdocs build --strict` (tests/unit/test_docs_site.py builds it in CI, warnings
# as errors). MkDocs rather than Sphinx: the pages are already Markdown, the hooks that generate the
# case-file reference, the equation index and the API pages and execute the examples are plain Python,
# and the build takes seconds.
site_name: coaxrotor
site_description: Aerodynamic analysis and design of coaxial rotors and proprotors
docs_dir: docs
site_dir: site
strict: true
theme:
  name: mkdocs
hooks:
  - docs/site_hooks/hooks.py
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            show_source: false
            docstring_style: numpy
            show_root_heading: true
            heading_level: 2
            members_order: source
            filters: ["!^_"]
exclude_docs: |
  site_hooks/
nav:
  - Getting started: index.md
  - Examples: examples.md
  - Theory: theory.md
  - Equations of the paper: equations.md
  - Case files: case_files.md
  - Bring your own rotor: own_rotor.md
  - Airfoil sections: airfoils.md
  - Optimum design: design.md
  - Free-vortex wake: fvm.md
  - Propellers: propeller.md
  - Design-space sweeps: sweeps.md
  - Validation: validation.md
  - API reference: api.md
