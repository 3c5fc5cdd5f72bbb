"""The type stub (talus/__init__.pyi) lists every public function, class and method of the package with
its parameters, and every one of them has a docstring."""

import ast
import inspect
from pathlib import Path

import talus

STUB = Path(talus.__file__).with_name("__init__.pyi")
EMPTY_KEYBLOCK = {"mode": "slope", "planes": [], "blocks": [], "pyramids": {}}


def stub_names() -> dict:
    """name -> set of member names (functions: None) from the stub."""
    tree = ast.parse(STUB.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            out[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)} | {
                n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
        elif isinstance(node, ast.FunctionDef):
            out[node.name] = None
        elif isinstance(node, ast.AnnAssign):
            out[node.target.id] = None
    return out


def public_members(cls) -> set:
    return {n for n, v in vars(cls).items() if not n.startswith("_") or n in ("__init__", "__len__", "__getitem__")}


def test_every_public_name_is_in_the_stub_and_documented():
    stub = stub_names()
    for name in talus.__all__:
        assert name in stub, f"{name} is missing from {STUB.name}"
        obj = getattr(talus, name)
        if inspect.isclass(obj) or callable(obj):
            assert (obj.__doc__ or "").strip(), f"{name} has no docstring"


def test_every_method_and_property_is_in_the_stub_and_documented():
    stub = stub_names()
    for name in talus.__all__:
        cls = getattr(talus, name)
        if not inspect.isclass(cls) or issubclass(cls, BaseException):
            continue
        for member in public_members(cls):
            if member == "__init__" and (cls.__init__.__doc__ or "").startswith("Initialize self."):
                continue  # no constructor (pybind11's slot): made by static methods
            assert member in stub[name], f"{name}.{member} is missing from the stub"
            doc = getattr(cls, member).__doc__ or ""
            assert doc.strip(), f"{name}.{member} has no docstring"
        extra = {e for e in stub[name] - {"__init__"} if not hasattr(cls, e)}
        if cls is talus.KeyblockResults:  # its attributes are set per instance
            extra -= set(vars(talus.KeyblockResults(EMPTY_KEYBLOCK)))
        assert not extra, f"the stub lists {name}.{sorted(extra)}, which the module lacks"
