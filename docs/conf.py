"""Sphinx configuration: the Markdown pages (MyST) and the API reference (autodoc + numpydoc)."""

import pt_active_mount

project = "pt_active_mount"
author = "pt_active_mount developers"
release = pt_active_mount.__version__
extensions = ["sphinx.ext.autodoc", "sphinx.ext.autosummary", "sphinx.ext.mathjax", "numpydoc",
              "myst_parser"]
autosummary_generate = True
autosummary_imported_members = True
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build"]
templates_path = ["_templates"]
myst_heading_anchors = 3
myst_enable_extensions = ["dollarmath", "amsmath"]
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
autodoc_member_order = "bysource"
default_role = "py:obj"
nitpicky = True
# no network for intersphinx: references into other packages stay plain text
nitpick_ignore_regex = [
    (r"py:.*", r"(control|numpy|np|scipy|matplotlib|concurrent|pint|dask|os|pathlib|tqdm)(\..*)?"),
    (r"py:.*", r"(ndarray|array_like|array|callable|optional|sequence|iterable|mapping|dict|list|"
               r"tuple|str|int|float|bool|complex|bytes|None|object|type|Figure|Axes|Line2D|"
               r"Executor|ControlPlot|TransferFunction|StateSpace|FrequencyResponseData|"
               r"TimeResponseData|Path|PathLike|Any|Callable)"),
]
numpydoc_xref_param_type = False
html_theme = "alabaster"
html_static_path = []
suppress_warnings = ["myst.xref_missing"]
