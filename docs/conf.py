"""Sphinx configuration of the hrl-edu course site (built by tools/build_docs.py; see docs/instructor_guide.md)."""

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

project = "hrl-edu"
author = "the hrl-edu authors"
copyright = "hrl-edu authors"

# sphinx-mathjax-offline: MathJax 3 copied into the site's _static/mathjax (the package ships it), so the maths
# renders with the network off; no CDN is contacted
extensions = ["myst_nb", "sphinx.ext.autodoc", "sphinx.ext.napoleon", "sphinx.ext.mathjax", "sphinx-mathjax-offline"]
exclude_patterns = ["_build", "**.ipynb_checkpoints", "_assignments"]
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3

# notebooks: executed at the budget of HRL_EDU_BUDGET (the kernel inherits the environment); a cell error fails
# the build. HRL_EDU_DOCS_EXECUTE=off renders them as committed (without outputs).
nb_execution_mode = os.environ.get("HRL_EDU_DOCS_EXECUTE", "force")
nb_execution_timeout = int(os.environ.get("HRL_EDU_DOCS_CELL_TIMEOUT", "900"))
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_merge_streams = True
# the widgets (the tutorials' figure sliders) are drawn by the site's own script from the state the executed
# notebook saved, not by the CDN's widget manager: offline they show too (a static page has no kernel to redraw)
nb_ipywidgets_js = {"hrl-widgets.js": {}}
html_static_path = ["_static"]
html_css_files = ["hrl-edu.css"]

autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
autodoc_mock_imports = []

html_theme = "alabaster"
html_title = "hrl-edu: hierarchical RL you can read, run and check"
html_theme_options = {"description": "Hierarchical RL you can read, run and check", "page_width": "1180px",
                      "sidebar_width": "240px"}
