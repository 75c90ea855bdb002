# The fsm-engine docs site: `pip install -e '.[docs]'`, then `mkdocs build --strict` (or serve).
# Works offline: no remote fonts, and diagrams are SVG files, never mermaid.js from a CDN
# (Mermaid blocks on the machine pages stay code blocks here; GitHub draws them).
site_name: fsm-engine
site_description: Run robot behaviour written as YAML state-machine tables.
docs_dir: docs
strict: true

theme:
  name: material
  font: false
  features:
    - navigation.sections
    - content.code.copy

markdown_extensions:
  - tables
  - toc:
      permalink: true
  - admonition
  - pymdownx.highlight
  - pymdownx.superfences

hooks:
  - mkdocs_hooks.py  # the schemas, published at their $id

plugins:
  - search  # lunr in the browser: works offline, nothing fetched
  # The API reference (reference.md) from the docstrings; static analysis, nothing imported.
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            heading_level: 3
            show_root_heading: true
            show_root_full_path: true
            show_source: false
            members_order: source
            show_signature_annotations: true
            separate_signature: true

validation:
  nav:
    # A page missing from the nav below fails the strict build: nothing written goes unseen.
    omitted_files: warn
  links:
    not_found: warn
    absolute_links: warn
    unrecognized_links: warn

nav:
  - Home: index.md
  - Machine format: format.md
  - Guard language: guards.md
  - Semantics: semantics.md
  - Command line: cli.md
  - Checking a machine: analysis.md
  - Architecture: architecture.md
  - Python API: api.md
  - API reference: reference.md
  - Diagnostic codes: errors.md
  - Limits: limits.md
  - Testing your machines: testing.md
  - Editors: editors.md
  - Hooks and CI: hooks.md
  - Simulation: simulation.md
  - On the robot: robot.md
  - Code generation: generate.md
  - Machines:
      - machines/index.md
      - Obstacle avoider: machines/obstacle_avoider.md
      - Escape avoider: machines/escape_avoider.md
      - Mealy avoider: machines/mealy_avoider.md
      - Sonar avoider: machines/sonar_avoider.md
      - Traffic light: machines/traffic_light.md
  - Performance: performance.md
