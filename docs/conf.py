"""Sphinx configuration: the Markdown pages (MyST) and the API reference (autodoc + numpydoc)."""

import pt_active_mount

project = "pt_active_mount"
author = "pt_active_mount developers"
release = pt_active_mount.__version__
extensions = ["sphinx.ext.autodoc", "sphinx.ext.mathjax", "numpydoc", "myst_parser"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build"]
myst_heading_anchors = 3
myst_enable_extensions = ["dollarmath", "amsmath"]
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
autodoc_member_order = "bysource"
default_role = "py:obj"
nitpicky = False
html_theme = "alabaster"
html_static_path = []
suppress_warnings = ["myst.xref_missing"]
