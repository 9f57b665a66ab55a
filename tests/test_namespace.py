"""One public namespace: every public name of every module is exported."""

import importlib
import pkgutil

import pt_active_mount as pam


def test_every_module_all_is_in_the_namespace():
    for info in pkgutil.iter_modules(pam.__path__):
        if info.name.startswith("_") or info.name in ("cli", "units"):
            continue
        module = importlib.import_module(f"pt_active_mount.{info.name}")
        missing = [n for n in getattr(module, "__all__", []) if n not in pam.__all__]
        assert not missing, (info.name, missing)
    assert len(set(pam.__all__)) == len(pam.__all__)
    assert all(hasattr(pam, name) for name in pam.__all__)


def test_public_functions_and_classes_have_numpydoc_examples():
    """Every public function and class documents itself with a runnable Examples section."""
    lacking = [name for name in pam.__all__ if callable(getattr(pam, name))
               and "Examples\n    --------" not in (getattr(pam, name).__doc__ or "")]
    assert not lacking, lacking
