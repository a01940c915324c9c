"""The package's layout (issue 28): no module imports another's private names."""
import ast
from pathlib import Path

import quadcopter as qc

PACKAGE = Path(qc.__file__).parent


def _private_imports(path: Path):
    """(line, module, name) of each underscore name imported from another of the package's Python
    modules. Allowed: a private module itself (``from . import _core``), a leading-underscore alias of
    a public name, and the extension ``_core``'s bindings (how Python reaches C++)."""
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if not isinstance(node, ast.ImportFrom) or not (node.level or (node.module or "").startswith("quadcopter")):
            continue
        base = path.parent if node.level else PACKAGE.parent
        for _ in range(node.level - 1):
            base = base.parent
        target = base.joinpath(*node.module.split(".")) if node.module else base
        if target == PACKAGE / "_core":
            continue  # the extension: its underscore functions are the bindings
        for alias in node.names:
            private = alias.name.startswith("_") and not alias.name.startswith("__")
            module = target / alias.name
            if private and module != PACKAGE / "_core" and not module.is_dir() and not module.with_suffix(".py").is_file():
                yield node.lineno, node.module, alias.name


def test_no_module_imports_another_modules_private_names():
    found = [f"{p.relative_to(PACKAGE)}:{line}: from {m} import {n}"
             for p in sorted(PACKAGE.rglob("*.py")) for line, m, n in _private_imports(p)]
    assert found == []
