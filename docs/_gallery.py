"""The gallery's glue to sphinx-gallery: the examples run as users run them.

Each script in ``examples/`` runs as ``python script.py OUTPUT_DIR`` would (sphinx-gallery
executes it as ``__main__`` with ``sys.argv[1]`` from `reset_argv`) and saves its figures
there itself, then closes them; `saved_figures` picks up every PNG or GIF the script wrote
and hands it to the page.  `PaperOrder` lists the paper's figures and tables first, in the
paper's order, then the rest by name.
"""

import pathlib
import shutil
import tempfile

from sphinx_gallery.scrapers import figure_rst
from sphinx_gallery.sorting import _SortKey

OUTPUT = pathlib.Path(tempfile.mkdtemp(prefix="pam-gallery-"))
PAPER = ("fig02_fits.py", "eigenvalue_table.py", "frf_methods.py", "fig09_actuator_cases.py",
         "fig10_orientation.py", "fig12_decoupled.py")
_SHOWN: dict = {}


def _folder(src_file) -> pathlib.Path:
    return OUTPUT / pathlib.Path(src_file).stem


def reset_argv(gallery_conf, script_vars) -> list:
    """The script's output folder as its one argument."""
    folder = _folder(script_vars["src_file"])
    folder.mkdir(parents=True, exist_ok=True)
    return [str(folder)]


def saved_figures(block, block_vars, gallery_conf) -> str:
    """The reST of the images the script saved since the last block (PNG and GIF)."""
    folder = _folder(block_vars["src_file"])
    shown = _SHOWN.setdefault(str(folder), set())
    new = sorted(p for p in folder.glob("*") if p.suffix in (".png", ".gif") and p not in shown)
    images = []
    for source, target in zip(new, block_vars["image_path_iterator"]):
        target = pathlib.Path(target).with_suffix(source.suffix)
        shutil.copyfile(source, target)
        shown.add(source)
        images.append(str(target))
    return figure_rst(images, gallery_conf["src_dir"]) if images else ""


class PaperOrder(_SortKey):
    """The paper's items first, in its order; the examples beyond it by file name."""

    def __call__(self, filename) -> tuple:
        name = pathlib.Path(filename).name
        return (PAPER.index(name), "") if name in PAPER else (len(PAPER), name)
