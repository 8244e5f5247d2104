# The documentation site: `mkdocs build --strict` (CI) or `mkdocs serve`, with the extra `docs`.
# Only docs/ is the site (docs_drafts/ and the rest of the tree are not); docs/hooks.py inserts the
# generated references (the commands, the configuration keys, the API modules) at every build.
site_name: humanoid_srf
site_description: >-
  Certified humanoid walking: a LIPM walking MPC whose strong recursive feasibility is proven by an
  exact verifier before the Talos humanoid walks in MuJoCo
docs_dir: docs
strict: true
hooks:
  - docs/hooks.py
exclude_docs: |
  hooks.py
validation:
  links:
    anchors: warn
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: ["."]
          options:
            docstring_style: google
            # Parameters documented in groups ("a, b: ...") are prose here, not errors.
            docstring_options:
              warn_unknown_params: false
              warn_missing_types: false
            show_source: false
            show_root_heading: true
            heading_level: 2
            members_order: source
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Concepts:
      - Architecture: architecture.md
      - The formulation: formulation.md
  - The verifier:
      - The certificate: certificate.md
      - Robust SRF: robust.md
      - Turning: turning.md
  - The robot:
      - Walking: walking.md
      - Bring your own humanoid: robots.md
      - Campaigns and Ray: campaigns.md
      - Faults and hostile input: faults.md
      - Benchmarks: benchmarks.md
  - Reference:
      - Command line: reference/cli.md
      - Configuration: reference/configuration.md
      - API:
          - reference/api/index.md
          - reference/api/core.md
          - reference/api/feasibility.md
          - reference/api/walking.md
          - reference/api/robot.md
          - reference/api/campaigns.md
          - reference/api/recording.md
          - reference/api/cli.md
  - Changelog: changelog.md
