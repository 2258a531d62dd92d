"""The type stubs cti/_cti.pyi name exactly what the compiled module has: every class, its
properties and methods, every function and constant, none more; and the documented functions
have signatures inspect can read."""
from __future__ import annotations

import ast
import inspect
from pathlib import Path

import cti
import cti._cti as compiled

STUB = Path(compiled.__file__).with_name("_cti.pyi")
# What pybind11 gives every class, and what a stub does not list.
IGNORED = {"__init__", "__repr__", "__doc__", "__module__", "__dict__", "__weakref__", "__getstate__", "__setstate__"}


def stub_tree() -> ast.Module:
    assert STUB.is_file(), f"no stubs beside the module: {STUB}"
    assert STUB.with_name("py.typed").is_file(), "no py.typed marker beside the module"
    return ast.parse(STUB.read_text(encoding="utf-8"), feature_version=(3, 9))


def stub_members(cls: ast.ClassDef) -> set[str]:
    names = set()
    for node in cls.body:
        if isinstance(node, ast.FunctionDef):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
    return names - IGNORED


def module_members(cls: type) -> set[str]:
    names = set()
    for name, value in vars(cls).items():
        if name in IGNORED or (name.startswith("__") and name != "__call__"):
            continue
        names.add(name)
    return names


def test_every_class_and_member_has_a_stub_and_no_stub_is_left_over():
    tree = stub_tree()
    stub_classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    module_classes = {name for name, v in vars(compiled).items() if inspect.isclass(v)}
    assert set(stub_classes) == module_classes
    for name in sorted(module_classes):
        cls = getattr(compiled, name)
        if issubclass(cls, BaseException):
            continue  # attributes set on each instance; the stub lists what the translator sets
        assert stub_members(stub_classes[name]) == module_members(cls), name


def test_every_function_and_constant_has_a_stub():
    tree = stub_tree()
    functions = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    constants = {n.target.id for n in tree.body if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name)}
    constants.discard("FloatArray")
    module_functions = {n for n, v in vars(compiled).items() if callable(v) and not inspect.isclass(v)}
    module_constants = {n for n, v in vars(compiled).items()
                        if not callable(v) and not n.startswith("__") or n == "__version__"}
    assert functions == module_functions
    assert constants == module_constants


def test_the_documented_functions_have_signatures():
    for f in (cti.plan, cti.simulate, cti.run_experiment, cti.load_scenario, cti.scenario_from_dict):
        sig = inspect.signature(f)
        assert list(sig.parameters), f.__name__
    assert "progress" in inspect.signature(cti.run_experiment).parameters
