# The project's documentation: theory and conventions, a tutorial, how to extend, and the API
# reference built from the numpydoc docstrings. Built with warnings as errors by .ci/run:
#   .venv/bin/mkdocs build --strict --site-dir "$(mktemp -d)"
site_name: meshtumble
site_description: From a CAD part to its mass properties and its tumbling in space.
docs_dir: docs
site_dir: site
# the build's own hook is code, not a page
exclude_docs: |
  hooks/
strict: true
theme:
  name: mkdocs
  navigation_depth: 3
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code
  - admonition
hooks:
  - docs/hooks/study_pictures.py
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_submodules: false
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
            heading_level: 2
            # the packages' "Modules" sections list what the page shows next
            show_docstring_modules: false
nav:
  - Home: index.md
  - Theory and conventions:
      - "Euler's equations": euler.md
      - The exact solution: exact-solution.md
      - Separatrix and verdict: stability.md
      - Integrators: integrators.md
      - Mass properties: mass-properties.md
      - Meshes that are not solids: open-meshes.md
      - Frames, units and signs: conventions.md
      - Torque models: torques.md
      - References: references.md
  - Tutorial - the article's study: tutorial.md
  - How to extend: extending.md
  - Layering: layering.md
  - API reference:
      - api/index.md
      - api/core.md
      - api/geometry.md
      - api/readers.md
      - api/shapes.md
      - api/massprops.md
      - api/dynamics.md
      - api/runs.md
      - api/outputs.md
      - api/exports.md
      - api/batch.md
      - api/robots.md
      - api/edge.md
