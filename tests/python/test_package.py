"""The installed package ships its type information and exposes what the stubs promise."""
import ast
from importlib import resources

import quadcopter as qc


def test_py_typed_and_stub_are_installed():
    root = resources.files("quadcopter")
    assert (root / "py.typed").is_file()
    assert (root / "_core.pyi").is_file()


def test_stub_lists_every_public_name_of_the_module():
    tree = ast.parse((resources.files("quadcopter") / "_core.pyi").read_text())
    declared = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    declared |= {t.id for n in tree.body if isinstance(n, ast.AnnAssign) for t in [n.target]}
    public = {n for n in dir(qc._core) if not n.startswith("_")}
    assert public <= declared, f"missing from _core.pyi (run `make stubs`): {sorted(public - declared)}"


def test_public_api():
    for name in qc.__all__:
        assert hasattr(qc, name), name
    assert qc.__version__ == "0.1.0"
