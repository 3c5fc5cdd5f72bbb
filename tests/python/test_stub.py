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


def split_top_level(text: str) -> list:
    """`text` split at the commas outside brackets."""
    parts, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        depth += ch in "([{"
        depth -= ch in ")]}"
        if ch == "," and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    parts.append(text[start:])
    return [p.strip() for p in parts if p.strip()]


def runtime_parameters(obj) -> list:
    """Parameter names of a function or method as the module has them (pybind11: its signature line;
    `self` dropped; None for an overloaded function, whose lines the stub does not mirror)."""
    try:
        return [("*" if p.kind == p.VAR_POSITIONAL else "**" if p.kind == p.VAR_KEYWORD else "") + p.name
                for p in inspect.signature(obj).parameters.values() if p.name != "self"]
    except (TypeError, ValueError):
        pass
    doc = (obj.__doc__ or "").lstrip()
    if doc.startswith(obj.__name__ + "(*args, **kwargs)") and "Overloaded function" in doc:
        return None
    head = doc.split("\n", 1)[0]
    inner = head[head.index("(") + 1:head.rindex(")")]
    names = [p.split("=")[0].split(":")[0].strip() for p in split_top_level(inner)]
    return [n for n in names if n != "self"]


def stub_parameters(fn: ast.FunctionDef) -> list:
    a = fn.args
    names = [x.arg for x in a.posonlyargs + a.args]
    names += ["*" + a.vararg.arg] if a.vararg else []
    names += [x.arg for x in a.kwonlyargs]
    names += ["**" + a.kwarg.arg] if a.kwarg else []
    return [n for n in names if n != "self"]


def test_every_signature_in_the_stub_has_the_modules_parameters():
    """The stub's parameter names, in order, are those of the function the module has (a keyword added
    to a binding must be added to the stub too)."""
    tree = ast.parse(STUB.read_text())
    checked = 0
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            pairs = [(getattr(talus, node.name), node, node.name)]
        elif isinstance(node, ast.ClassDef) and not issubclass(getattr(talus, node.name), BaseException):
            cls = getattr(talus, node.name)
            pairs = [(vars(cls).get(n.name, getattr(cls, n.name, None)), n, f"{node.name}.{n.name}")
                     for n in node.body if isinstance(n, ast.FunctionDef)]
        else:
            continue
        for obj, fn, where in pairs:
            if isinstance(obj, property) or obj is None:
                continue
            if isinstance(obj, staticmethod):
                obj = obj.__func__
            if fn.name == "__init__" and (obj.__doc__ or "").startswith("Initialize self."):
                continue
            want = runtime_parameters(obj)
            if want is None:
                continue
            assert stub_parameters(fn) == want, f"{where}: the stub has {stub_parameters(fn)}, the module {want}"
            checked += 1
    assert checked >= 40, checked  # the stub's functions and methods, properties aside
