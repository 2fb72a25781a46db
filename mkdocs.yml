# Documentation site: python3 -m pip install ".[docs]" && mkdocs build --strict
# (or `mkdocs serve` for a local preview at http://127.0.0.1:8000).
site_name: ddaframe
site_description: Discontinuous Deformation Analysis with elastic circular elements (Koike & Mikami 2000)
docs_dir: docs
site_dir: site

theme:
  name: readthedocs

extra_css:
  - css/extra.css

# LaTeX between $...$ and $$...$$ is passed through unchanged (not read as Markdown) and
# typeset by MathJax in the browser; without it the formulas show as their LaTeX text.
markdown_extensions:
  - pymdownx.arithmatex:
      generic: true

extra_javascript:
  - https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js

# Make real problems fail `mkdocs build --strict`: a page left out of the nav, a link to
# a file that is not in docs/, an absolute link, a link to a missing #anchor.
validation:
  omitted_files: warn
  not_found: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Scene reference: scene-reference.md
  - Theory: formulation.md
  - Plugin author guide: plugin-guide.md
  - Output and ParaView: output.md
  - Parameter sweeps: sweeps.md
  - Packings and deposits: packings.md
  - Walls, moving boundaries and quasi-static analysis: walls.md
  - Validation: validation.md
  - Accuracy: accuracy.md
  - Stability: stability.md
  - Performance: performance.md
  - Time to solution: time-to-solution.md
  - Reliability: reliability.md
