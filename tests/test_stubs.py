"""The typed stubs of bixels._core name exactly what the module has, so they cannot go
stale (regenerate with `pybind11-stubgen bixels._core -o python`)."""

import ast
import inspect
from pathlib import Path

import bixels
from bixels import _core


def stub_names() -> dict[str, set[str]]:
    tree = ast.parse((Path(bixels.__file__).parent / "_core.pyi").read_text())
    names: dict[str, set[str]] = {"": set()}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names[""].add(node.name)
        if isinstance(node, ast.ClassDef):
            names[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names[""].add(node.target.id)
    return names


def public(names) -> set[str]:
    return {n for n in names if not n.startswith("_")}


def test_stubs_name_every_public_function_and_class():
    stubs = stub_names()
    module = public(dir(_core)) - {"annotations"}
    assert module - {"__version__"} <= stubs[""] | {"__version__"}, module - stubs[""]
    assert public(stubs[""]) - {"__all__"} <= module
    for name, obj in inspect.getmembers(_core, inspect.isclass):
        if issubclass(obj, BaseException):
            continue
        members = public(vars(obj))
        assert members == public(stubs[name]), f"{name}: {members ^ public(stubs[name])}"
