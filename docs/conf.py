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

# docstrings write absolute values as |x|: in reST that is a substitution reference, so each is defined to print
# itself (the API pages are .rst files, which get this prolog)
rst_prolog = "\n".join(f".. |{name}| replace:: \\|{name}\\|" for name in ("x", "y", "u", "q1", "pre-tanh"))
napoleon_use_ivar = True          # "Attributes:" sections as fields: no second description of the same attribute
autodoc_inherit_docstrings = False  # gymnasium's own docstrings (Env.step ...) are not ours to render
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
autodoc_mock_imports = []

html_theme = "alabaster"
html_title = "hrl-edu: hierarchical RL you can read, run and check"
html_theme_options = {"description": "Hierarchical RL you can read, run and check", "page_width": "1180px",
                      "sidebar_width": "240px"}


def _skip_builtin_docs(app, what, name, obj, skip, options):
    """A module constant (a dict, a tuple) has its type's docstring ("dict() -> new empty dictionary ..."):
    it is not documentation of the constant, so the constant is left out unless it has a doc-comment."""
    doc = getattr(obj, "__doc__", None)
    if what == "module" and not callable(obj) and doc is not None and doc == type(obj).__doc__:
        return True
    return None


def setup(app):
    app.connect("autodoc-skip-member", _skip_builtin_docs)
