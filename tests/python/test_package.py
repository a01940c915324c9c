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


ARRAY_ARGUMENTS = {"x", "x0", "A", "B", "Q", "R", "K", "M", "tau_B", "eta", "eta_d", "position", "start", "times",
                   "speeds", "checkpoints"}


def test_stub_types_array_arguments_and_results():
    """Array arguments are typed in the stubs (numpy.typing.ArrayLike, or numpy.ndarray), never
    typing.Any, and array results are NDArray[float64] (issue 10)."""
    tree = ast.parse((resources.files("quadcopter") / "_core.pyi").read_text())
    seen = arrays = 0
    for node in ast.walk(tree):
        if not isinstance(node, ast.FunctionDef):
            continue
        for a in node.args.args + node.args.kwonlyargs:
            if a.arg in ARRAY_ARGUMENTS and a.annotation is not None:
                seen += 1
                ann = ast.unparse(a.annotation)
                assert "typing.Any" not in ann, (node.name, a.arg, ann)
                arrays += "ArrayLike" in ann or "ndarray" in ann
    assert seen > 30 and arrays > 30
    ne = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "NewtonEuler")
    deriv = next(n for n in ne.body if isinstance(n, ast.FunctionDef) and n.name == "derivative")
    assert [ast.unparse(a.annotation) for a in deriv.args.args[1:]] == ["numpy.typing.ArrayLike"] * 2
    assert "NDArray[numpy.float64]" in ast.unparse(deriv.returns)
