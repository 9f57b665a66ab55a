"""The layout is the architecture: data flows one way between the layers, no module reaches
into another's private names, imports sit at the top of the module."""

import ast
import pathlib

import pytest

import pt_active_mount as pam

PACKAGE = pathlib.Path(pam.__file__).parent

#: The layers, in the order data flows; a module may import from its own layer and earlier ones.
LAYERS = ["errors", "units", "validation", "results", "core", "elements", "model", "formulations", "analyses", "studies",
          "io", "rig", "presentation"]

#: Imports allowed inside functions: plotting (matplotlib and its mpl_toolkits) and slow
#: optional imports (pint, pandas, pyuff), and the command line, which imports per
#: subcommand to start fast.
LAZY_MODULES = ("matplotlib", "mpl_toolkits", "pint", "pandas", "pyuff")
LAZY_FILES = {"presentation/cli.py", "__main__.py"}

#: Public without being in a namespace: the command line run from Python, ``main(["modes", ...])``.
ENTRY_POINTS = {"pt_active_mount.presentation.cli.main"}

#: Underscore names of the standard library that are its public interface.
STANDARD_PRIVATE = {("os", "_exit")}


def _modules():
    return sorted(p for p in PACKAGE.rglob("*.py"))


def _name(path: pathlib.Path) -> str:
    return ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts)


def _layer(module: str):
    parts = module.split(".")
    if len(parts) < 2 or parts[1] in ("__init__", "__main__"):
        return None
    return LAYERS.index(parts[1])


def _resolve(path: pathlib.Path, node: ast.ImportFrom) -> str:
    package = _name(path).split(".")
    if path.name != "__init__.py":
        package = package[:-1]
    if node.level:
        base = package[:len(package) - node.level + 1]
        return ".".join(base + ([node.module] if node.module else []))
    return node.module or ""


def _functions(tree):
    """Map each node id to the name of the function that encloses it (None at module level)."""
    owner = {}

    def visit(node, function):
        for child in ast.iter_child_nodes(node):
            name = child.name if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)) \
                else function
            owner[id(child)] = function
            visit(child, name)
    visit(tree, None)
    return owner


def _delegates_plot(path, node, owner) -> bool:
    """A result's ``plot()`` may import the presentation layer lazily (it delegates to it)."""
    return (isinstance(node, ast.ImportFrom) and owner.get(id(node)) == "plot"
            and _resolve(path, node).startswith("pt_active_mount.presentation"))


def _imports(path):
    tree = ast.parse(path.read_text(), str(path))
    owner = _functions(tree)
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if not _delegates_plot(path, node, owner):
                yield node, _resolve(path, node)
        elif isinstance(node, ast.Import):
            for alias in node.names:
                yield node, alias.name


def _private(path: pathlib.Path) -> bool:
    """A private sibling module (``_figures.py``): shared inside its subpackage, never exported."""
    return path.name.startswith("_") and not path.name.startswith("__")


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_a_private_module_serves_its_own_subpackage_only(path):
    """No private module is imported across a subpackage, and nothing of one is in pam.*."""
    here = _name(path).rsplit(".", 1)[0] if path.name != "__init__.py" else _name(path)
    for node, target in _imports(path):
        parts = target.split(".")
        private = [i for i, part in enumerate(parts) if part.startswith("_")
                   and not part.startswith("__")]
        if target.startswith("pt_active_mount.") and private:
            owner = ".".join(parts[:private[0]])
            assert owner == here, f"{_name(path)}:{node.lineno} imports {target} of {owner}"
    if _private(path):
        module = __import__(_name(path), fromlist=["x"])
        leaked = [n for n in pam.__all__ if getattr(pam, n) is not None and
                  getattr(getattr(pam, n), "__module__", None) == module.__name__]
        assert leaked == [], f"{_name(path)} is private but pam exports {leaked}"


def test_every_module_belongs_to_a_layer():
    for path in _modules():
        module = _name(path)
        if module.count(".") >= 1 and not module.endswith(("__init__", "__main__")):
            assert module.split(".")[1] in LAYERS, module


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_upward_import(path):
    source = _layer(_name(path))
    if source is None:
        return
    for node, target in _imports(path):
        if not target.startswith("pt_active_mount."):
            continue
        layer = _layer(target + ".x" if target.count(".") == 1 else target)
        assert layer is None or layer <= source, (
            f"{_name(path)} (layer {LAYERS[source]}) imports {target} (layer {LAYERS[layer]}), "
            f"line {node.lineno}")


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_imports_are_at_the_top(path):
    relative = str(path.relative_to(PACKAGE))
    tree = ast.parse(path.read_text(), str(path))
    top = {id(node) for node in tree.body}
    owner = _functions(tree)
    for node in ast.walk(tree):
        if isinstance(node, (ast.Import, ast.ImportFrom)) and id(node) not in top \
                and not _delegates_plot(path, node, owner):
            names = [node.module or ""] if isinstance(node, ast.ImportFrom) else \
                [alias.name for alias in node.names]
            allowed = relative in LAZY_FILES or all(n.startswith(LAZY_MODULES) for n in names)
            assert allowed, f"{relative}:{node.lineno} imports {names} inside a function"


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_private_name_crosses_a_subpackage(path):
    """``from x import _name`` only from a sibling module of the same subpackage (harold's
    private-sibling pattern); ``other._name`` (other than self/cls) is refused."""
    tree = ast.parse(path.read_text(), str(path))
    here = _name(path).rsplit(".", 1)[0] if path.name != "__init__.py" else _name(path)
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            private = [a.name for a in node.names if a.name.startswith("_")
                       and not a.name.startswith("__")]
            # ``from . import _sibling`` names a module of the package it resolves to
            source = _resolve(path, node) if node.module is None and node.level \
                else _resolve(path, node).rsplit(".", 1)[0]
            assert not private or source == here, \
                f"{path.name}:{node.lineno} imports private {private} from another subpackage"
        if isinstance(node, ast.Attribute) and node.attr.startswith("_") \
                and not node.attr.startswith("__"):
            owner = node.value
            own = isinstance(owner, ast.Name) and (owner.id in ("self", "cls", "other")
                                                    or (owner.id, node.attr) in STANDARD_PRIVATE)
            assert own, f"{path.name}:{node.lineno} reaches into .{node.attr}"


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_every_module_declares_all(path):
    tree = ast.parse(path.read_text(), str(path))
    if path.name == "__main__.py" or _private(path):
        return
    names = [t.id for node in tree.body if isinstance(node, (ast.Assign, ast.AnnAssign))
             for t in (node.targets if isinstance(node, ast.Assign) else [node.target])
             if isinstance(t, ast.Name)]
    assert "__all__" in names, f"{path.relative_to(PACKAGE)} has no __all__"


def _public_modules():
    for path in _modules():
        if path.name not in ("__init__.py", "__main__.py") and not _private(path):
            yield _name(path), __import__(_name(path), fromlist=["__all__"])


@pytest.mark.parametrize("namespace", [pam, pam.core, pam.rig], ids=["pam", "pam.core", "pam.rig"])
def test_a_namespace_holds_names_of_the_modules_that_define_them(namespace):
    table = namespace._KERNELS if namespace is pam.core else namespace._EXPORTS
    assert list(table) == list(namespace.__all__)
    assert len(set(namespace.__all__)) == len(namespace.__all__), "a name is exported twice"
    for name, module in table.items():
        mod = __import__(f"pt_active_mount.{module}", fromlist=["__all__"])
        assert not name.startswith("_"), name
        assert name in mod.__all__, (module, name)
        assert getattr(namespace, name) is getattr(mod, name), (module, name)


def test_the_user_namespace_is_small_and_apart_from_the_kernels():
    """What users call: at most 160 names (issue 26; 150 until transfer paths and placement), none of them also a kernel or a name of
    the test rig's namespace."""
    assert len(pam.__all__) <= 160, len(pam.__all__)
    assert not set(pam.__all__) & set(pam.core.__all__)
    assert not set(pam.rig.__all__) & (set(pam.__all__) | set(pam.core.__all__))


def test_a_public_name_that_is_not_exported_serves_another_subpackage():
    """A module's ``__all__`` beyond ``pam``, ``pam.core`` and ``pam.rig`` is its interface to
    the rest of the package: some module of another subpackage imports it; else it must be
    private."""
    exported = set(pam.__all__) | set(pam.core.__all__) | set(pam.rig.__all__)
    imported = set()
    for path in _modules():
        here = _name(path).split(".")[1] if _name(path).count(".") >= 1 else None
        for node, target in _imports(path):
            if isinstance(node, ast.ImportFrom) and target.startswith("pt_active_mount."):
                if target.split(".")[1] != here:
                    imported |= {(target, alias.name) for alias in node.names}
    unused = [f"{module}.{name}" for module, mod in _public_modules() for name in mod.__all__
              if name not in exported and (module, name) not in imported
              and f"{module}.{name}" not in ENTRY_POINTS]
    assert unused == [], f"public but neither exported nor used across subpackages: {unused}"


def test_every_result_prints_its_table_and_plots_itself():
    results = [name for name in pam.__all__ if isinstance(getattr(pam, name), type)
               and issubclass(getattr(pam, name), pam.Result) and name != "Result"]
    assert {"HarmonicResponse", "ActuatorDesign", "PhaseMap", "StiffnessFit", "ModeSet",
            "DecouplingReport", "StaticResult", "TimeResponse", "RunDesign",
            "LayoutOptimisation", "ToleranceStudy", "SweepResult"} <= set(results)
    for name in results:
        cls = getattr(pam, name)
        assert cls.table is not pam.Result.table, name
        assert callable(getattr(cls, "plot", None)), name


def test_every_result_of_the_test_rig_prints_and_plots_itself():
    """Its results print and draw; what it reads (a file's content, measured modes, channels)
    prints as tables."""
    containers = {"UffData", "MeasuredModes", "ChannelData"}
    results = [name for name in pam.rig.__all__ if isinstance(getattr(pam.rig, name), type)
               and issubclass(getattr(pam.rig, name), pam.Result)]
    assert containers <= set(results)
    for name in results:
        cls = getattr(pam.rig, name)
        assert cls.table is not pam.Result.table, name
        assert name in containers or callable(getattr(cls, "plot", None)), name
