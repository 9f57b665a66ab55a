"""One public namespace, documented: numpydoc Parameters and Examples on every public object,
and an API reference that lists every public name (like python-control's docstrings test)."""

import inspect
import pathlib
import re

import pytest

import pt_active_mount as pam

DOCS = pathlib.Path(__file__).parent.parent / "docs"


def _public(name):
    """A user name (``harmonic_response``), a kernel (``core.symmetric_solve``) or a name of
    the test rig (``rig.read_uff``)."""
    space, _, rest = name.partition(".")
    if rest and space in ("core", "rig"):
        return getattr(getattr(pam, space), rest)
    return getattr(pam, name)


def _public_callables():
    for name in list(pam.__all__) + [f"core.{n}" for n in pam.core.__all__] + \
            [f"rig.{n}" for n in pam.rig.__all__]:
        obj = _public(name)
        if callable(obj):
            yield name, obj


def _documented_parameters(doc: str, sections=("Parameters",)) -> set:
    """Names of the entries of numpydoc sections (``a, b : type`` counts twice)."""
    names = set()
    for section in sections:
        match = re.search(rf"\n    {section}\n    -+\n(.*?)(\n    \w[\w ]*\n    -+\n|\Z)", doc,
                          re.S)
        if not match:
            continue
        for line in match.group(1).split("\n"):
            if re.match(r"^    \S", line):
                head = line.strip().split(" : ")[0]
                names |= {n.strip().lstrip("*") for n in head.split(",")}
    return names


def _parameters(obj) -> list:
    target = obj.__init__ if inspect.isclass(obj) else obj
    try:
        signature = inspect.signature(target)
    except (TypeError, ValueError):
        return []
    return [p.name for p in signature.parameters.values()
            if p.name not in ("self", "cls") and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]


def test_public_functions_and_classes_have_numpydoc_examples():
    """Every public function and class documents itself with a runnable Examples section."""
    lacking = [name for name, obj in _public_callables()
               if "Examples\n    --------" not in (obj.__doc__ or "")]
    assert not lacking, lacking


def _sections(doc: str) -> list:
    """The numpydoc section titles of a docstring, in order."""
    return re.findall(r"\n    (\w[\w ]*)\n    -{3,}\n", doc)


@pytest.mark.parametrize("name", [n for n, o in _public_callables() if not inspect.isclass(o)])
def test_public_functions_say_what_they_return_and_where_to_go_next(name):
    """Returns (or Yields) and See Also on every public function, in numpydoc's order."""
    sections = _sections(_public(name).__doc__ or "")
    assert "Returns" in sections or "Yields" in sections, f"{name}: no Returns section"
    assert "See Also" in sections, f"{name}: no See Also section"
    order = ["Parameters", "Returns", "Yields", "Raises", "Warns", "See Also", "Notes",
             "References", "Examples"]
    known = [s for s in sections if s in order]
    assert known == sorted(known, key=order.index), f"{name}: sections out of order {sections}"


@pytest.mark.parametrize("name", [n for n, o in _public_callables() if not inspect.isclass(o)])
def test_public_functions_document_every_parameter(name):
    obj = _public(name)
    wanted = _parameters(obj)
    if not wanted:
        return
    documented = _documented_parameters(obj.__doc__ or "")
    assert documented, f"{name} has no Parameters section"
    missing = [p for p in wanted if p not in documented]
    assert not missing, f"{name}: parameters {missing} are not documented"


def test_constructors_document_their_parameters():
    """A class built by users (not a result) documents its constructor's parameters."""
    results = (pam.Result, tuple)
    built = [n for n, o in _public_callables() if inspect.isclass(o)
             and not issubclass(o, results) and not issubclass(o, Exception)
             and "__init__" in vars(o) or (inspect.isclass(o) and hasattr(o, "__post_init__"))]
    lacking = []
    for name in built:
        obj = _public(name)
        if issubclass(obj, pam.Result):
            continue
        wanted = _parameters(obj)
        documented = _documented_parameters(obj.__doc__ or "", ("Parameters", "Attributes"))
        missing = [p for p in wanted if p not in documented]
        if missing:
            lacking.append((name, missing))
    assert not lacking, lacking


def test_the_api_reference_lists_every_public_name():
    """The user API first, then the test rig's (``currentmodule:: pt_active_mount.rig``),
    then the kernels (``currentmodule:: pt_active_mount.core``)."""
    text = (DOCS / "api.rst").read_text()
    users, rest = text.split(".. currentmodule:: pt_active_mount.rig")
    rig, kernels = rest.split(".. currentmodule:: pt_active_mount.core")
    assert sorted(re.findall(r"^   (\w+)$", users, re.M)) == sorted(pam.__all__)
    assert sorted(re.findall(r"^   (\w+)$", rig, re.M)) == sorted(pam.rig.__all__)
    assert sorted(re.findall(r"^   (\w+)$", kernels, re.M)) == sorted(pam.core.__all__)
