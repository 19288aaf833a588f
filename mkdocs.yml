# The documentation site: `make docs` builds it into site/ (strict: a broken link, a page
# missing from the nav or a docstring warning fails the build); `make docs-media` re-renders the
# committed animations in docs/assets/envs/.
site_name: ddpg-suite
site_description: >-
  Gymnasium environments and a Stable-Baselines3 DDPG that reproduce Lillicrap et al.,
  "Continuous control with deep reinforcement learning".
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  *.py
  __pycache__/

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
  not_found: warn

theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - navigation.top
    - content.code.copy
    - search.suggest
  palette:
    - scheme: default
      toggle: {icon: material/brightness-7, name: Dark mode}
    - scheme: slate
      toggle: {icon: material/brightness-4, name: Light mode}

hooks:
  - docs/hooks.py

plugins:
  - search
  - gen-files:
      scripts:
        - docs/gen_pages.py
  - literate-nav:
      nav_file: SUMMARY.md
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            # Docstrings are Google style in places and Sphinx style (:param x:) in others.
            docstring_style: auto
            # Grouped Google-style parameters ("a, b: ...") and untyped returns are how these
            # docstrings are written, not mistakes: no warnings for them. Other warnings stay
            # (strict mode fails on them).
            docstring_options:
              per_style_options:
                google: {warn_unknown_params: false, warn_missing_types: false}
                sphinx: {warn_unknown_params: false, warn_missing_types: false}
            extensions:
              - docs/docstrings.py:RstToMarkdown
            show_source: false
            docstring_section_style: list
            show_root_heading: true
            show_root_full_path: false
            show_symbol_type_heading: true
            show_signature_annotations: true
            separate_signature: true
            signature_crossrefs: true
            members_order: source
            merge_init_into_class: true
            filters: ["!^_"]
            heading_level: 2

markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.highlight
  - pymdownx.inlinehilite
  - pymdownx.superfences

nav:
  - Home: index.md
  - Environments: envs/
  - PaperDDPG: paper-ddpg.md
  - Zoo training: zoo.md
  - Benchmark harness: benchmark.md
  - Scaling: scaling.md
  - Reference planner: planner.md
  - Reproducibility: reproducibility.md
  - Architecture: architecture.md
  - Results: results/
  - API reference:
      - reference/index.md
      - ddpg_envs: reference/ddpg_envs.md
      - Wrappers: reference/wrappers.md
      - Planning: reference/planning.md
      - PaperDDPG: reference/paper_ddpg.md
      - Policies, noise, buffers: reference/sb3_parts.md
      - Multi-seed training: reference/multiseed.md
      - Benchmark harness: reference/bench.md
