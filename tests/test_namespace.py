"""One public namespace, documented: numpydoc Parameters and Examples on every public object,
and an API reference that lists every public name (like python-control's docstrings test)."""

import inspect
import pathlib
import re

import numpy as np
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


def _frequency_parameters():
    """(where, parameter) for every parameter of a public callable that takes a frequency."""
    import inspect

    import pt_active_mount.rig as rig
    from pt_active_mount import core
    found = []
    for namespace in (pam, rig, core):
        for name in namespace.__all__:
            value = getattr(namespace, name)
            members = [(name, value)] if callable(value) and not inspect.isclass(value) else []
            if inspect.isclass(value):
                members = [(f"{name}.{m}", v) for m, v in vars(value).items()
                           if callable(v) and not m.startswith("_")]
            for where, member in members:
                try:
                    parameters = inspect.signature(member).parameters
                except (TypeError, ValueError):
                    continue
                found += [(namespace.__name__, where, p) for p in parameters
                          if p in ("s", "f", "omega", "w", "freq", "frequency", "frequencies")
                          or "freq" in p or p.startswith("f_") or p.endswith("_hz")]
    return found


def test_every_frequency_argument_names_its_unit():
    """``f_hz`` (or ``*_hz``) wherever an engineer's quantity is evaluated; complex ``s`` only
    in the kernels of ``pam.core`` and in the ``laplace_*`` methods that the formulations use;
    a name python-control has means what it means there (``pam.frf``, not frequency_response)."""
    import control
    found = _frequency_parameters()
    assert ("pt_active_mount", "Rubber.dynamic_stiffness", "f_hz") in found \
        or ("pt_active_mount", "Element.dynamic_stiffness", "f_hz") in found
    for namespace, where, parameter in found:
        if parameter == "s":
            assert namespace == "pt_active_mount.core" or where.split(".")[-1].startswith(
                "laplace_"), f"{namespace}.{where} takes complex s outside the kernels"
        else:
            assert parameter.endswith("_hz") or parameter in ("omega", "frequency_noise"), \
                f"{namespace}.{where}({parameter}=...) does not name its unit"
    shared = set(pam.__all__) & {n for n in dir(control) if callable(getattr(control, n))}
    assert shared == set(), f"pam names that python-control uses for something else: {shared}"


@pytest.mark.parametrize("element", [
    pam.Rubber(280e3, 300.0),
    pam.Rational([1e-3, 30.0, 280e3], [1e-4, 1.0]),
    pam.HydraulicCoefficients((16.2, 103.0, 2590.0), (2.12e-7, 1.36e-6, 8.18e-4),
                              A_r=4123e-6, k_r=127.4e3),
    pam.ActiveHydraulicCoefficients((16.2, 103, 2590), (2.12e-7, 1.36e-6, 8.18e-4),
                                    A_r=4123e-6, A_A=1662e-6, k_r=127.4e3),
], ids=lambda e: type(e).__name__)
def test_dynamic_stiffness_takes_hz_and_is_the_transfer_function_at_j_2_pi_f(element):
    """A witness nobody here wrote: python-control's own evaluation of ``element.tf``."""
    f = np.array([0.0, 5.0, 9.9, 30.0, 200.0])
    expected = np.array([complex(element.tf(2j * np.pi * v)) for v in f])
    np.testing.assert_allclose(element.dynamic_stiffness(f), expected, rtol=1e-12)
    np.testing.assert_allclose(element.dynamic_stiffness(f.reshape(5, 1))[:, 0], expected,
                               rtol=1e-12)
    if element.is_active:
        actuator = np.array([complex(element.actuator_tf(2j * np.pi * v)) for v in f])
        np.testing.assert_allclose(element.actuator_stiffness(f), actuator, rtol=1e-12)


@pytest.mark.parametrize("value, error, words", [
    (2j * np.pi * 10.0, pam.ModelTypeError, "frequencies in Hz are real numbers"),
    (-1.0, pam.ModelError, "f_hz contains -1.0: frequencies must be finite and >= 0 Hz"),
    (np.nan, pam.ModelError, "f_hz contains nan"),
    ("10 Hz", pam.ModelTypeError, "f_hz = '10 Hz'"),
])
def test_a_laplace_variable_where_hz_are_asked_for_is_refused(value, error, words):
    for call in (pam.Rubber(1e5, 10.0).dynamic_stiffness,
                 pam.example("park-singh-active").stiffness_matrix,
                 pam.StructuralDamping(1e5, 0.1).dynamic_stiffness):
        with pytest.raises(error, match=re.escape(words)):
            call(value)


def test_receptance_and_stiffness_matrix_take_hz():
    """Hz against the laplace_* kernels at s = j 2 pi f, and against python-control's state
    space of the receiver (an independent evaluation)."""
    import control
    modal = pam.ModalReceiver([25.0, 60.0], [0.02, 0.05],
                              {"m1": [[0.01, 0.0], [0.0, 0.02], [0.01, -0.01]]})
    f = np.array([1.0, 25.0, 90.0])
    expected = np.asarray(control.frequency_response(modal.state_space(), 2 * np.pi * f).complex)
    for receiver in (modal, pam.LTIReceiver(modal.state_space())):
        np.testing.assert_allclose(np.moveaxis(receiver.receptance(f), 0, 2), expected,
                                   rtol=1e-10)
    system = pam.example("park-singh-active")
    np.testing.assert_allclose(system.stiffness_matrix(f),
                               system.assembly().stiffness_matrix(2j * np.pi * f)[0][:, :6, :6],
                               rtol=1e-14)
