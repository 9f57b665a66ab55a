"""Sphinx configuration: the Markdown pages (MyST), the API reference (autodoc + numpydoc),
the gallery of examples/ (sphinx-gallery, every script run at build time) and the command
line's reference (its own ``--help``, written at build time)."""

import pathlib
import re
import sys

import pt_active_mount

HERE = pathlib.Path(__file__).parent
sys.path.insert(0, str(HERE))        # _gallery, the scripts' glue to sphinx-gallery

project = "pt_active_mount"
author = "pt_active_mount developers"
release = pt_active_mount.__version__
extensions = ["sphinx.ext.autodoc", "sphinx.ext.autosummary", "sphinx.ext.mathjax", "numpydoc",
              "myst_parser", "sphinx_gallery.gen_gallery"]
autosummary_generate = True
autosummary_imported_members = True
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "generated/cli-help.md", "auto_examples/*.ipynb", "auto_examples/*.py",
                    "auto_examples/*.zip", "auto_examples/*.json"]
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
html_theme = "pydata_sphinx_theme"
html_title = f"pt_active_mount {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version", "theme-version"],
}
html_static_path = ["_static"]
html_css_files = ["pam.css"]

sphinx_gallery_conf = {
    "examples_dirs": "../examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r".*\.py$",             # run every script, not only plot_*.py
    "image_scrapers": ("_gallery.saved_figures",),
    "reset_argv": "_gallery.reset_argv",
    "within_subsection_order": "_gallery.PaperOrder",
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": True,
    "show_memory": False,
    "min_reported_time": 1e9,                   # timings vary by machine: not printed
    "capture_repr": (),
    "matplotlib_animations": False,
}


def _cli_reference(app):
    """docs/generated/cli-help.md: ``--help`` of the command and of every subcommand."""
    import os

    from pt_active_mount.presentation import cli

    os.environ["COLUMNS"] = "88"           # argparse wraps to the terminal: fixed here
    parser = cli._parser()
    commands = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    parts = ["## pt-active-mount\n", "```text", parser.format_help().rstrip(), "```\n"]
    for name, sub in commands.choices.items():
        parts += [f"## pt-active-mount {name}\n", "```text", sub.format_help().rstrip(),
                  "```\n"]
    target = HERE / "generated" / "cli-help.md"
    target.parent.mkdir(exist_ok=True)
    text = "\n".join(parts)
    if not target.exists() or target.read_text() != text:
        target.write_text(text)


def _by_suffix(app, env, node, contnode):
    """A bare name in a docstring (`solve_modes`) resolves to the one documented object of that
    name: in `pt_active_mount`, else in `pt_active_mount.core`, else anywhere unique.  A name
    documented nowhere stays unresolved, and nitpicky mode says so."""
    if node.get("refdomain") != "py":
        return None
    from sphinx.util.nodes import make_refnode

    objects = env.get_domain("py").objects
    target = node["reftarget"].lstrip("~.")
    matches = [name for name in objects if name.endswith("." + target)]
    for preferred in (f"pt_active_mount.{target}", f"pt_active_mount.core.{target}"):
        if preferred in matches:
            matches = [preferred]
    if len(matches) != 1:
        return None
    entry = objects[matches[0]]
    return make_refnode(app.builder, node["refdoc"], entry.docname, entry.node_id, contnode,
                        matches[0])


#: A warning as Python prints it: ``<file>:<line>: <Kind>: <message>``, then the source line.
_WARNING = re.compile(r"^( *)\S+\.py:\d+: (\w+Warning): (.*)\n\1  \S.*\n", re.M)


def _no_machine_paths(app, docname, source):
    """The gallery's pages name no path of this machine: a warning is its kind and message
    (not the file and line that raised it), the scripts' output folder is OUTPUT_DIR and a
    shipped file is named from the package (``pt_active_mount/rig/data/...``)."""
    if docname.startswith("auto_examples/"):
        import _gallery

        text = _WARNING.sub(r"\1\2: \3\n", source[0])
        # the output folder of this build or of an earlier one (a page it did not rerun)
        text = re.sub(r"\S*" + re.escape(_gallery.OUTPUT.name.rsplit("-", 1)[0]) + r"-[^/\s]+",
                      "OUTPUT_DIR", text)
        source[0] = text.replace(str(pathlib.Path(pt_active_mount.__file__).parent),
                                 "pt_active_mount")


def setup(app):
    app.connect("builder-inited", _cli_reference)
    app.connect("missing-reference", _by_suffix)
    app.connect("source-read", _no_machine_paths)

suppress_warnings = ["myst.xref_missing"]
