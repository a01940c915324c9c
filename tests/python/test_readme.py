"""Every Python block of the README and of docs/*.md runs as written, on its own: a newcomer copies one
block into a file and runs it, so each block is a script run in a fresh interpreter (imports included,
nothing from an earlier block; a ``__main__`` guard where it starts processes)."""
import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
BLOCKS = [(page, i, block) for page in PAGES
          for i, block in enumerate(re.findall(r"```python\n(.*?)```", page.read_text(), flags=re.S))]
#: What a block needs beyond the package's own dependencies, by the module it imports.
OPTIONAL = {"gymnasium": "gymnasium", "sweep": "distributed", "pandas": "pandas", "import control": "control",
            "casadi": "casadi", "jax": "jax", "sympy": "sympy", "fmpy": "fmpy"}


def test_the_docs_have_python_examples():
    assert sum(page.name == "README.md" for page, _, _ in BLOCKS) >= 10
    assert len(BLOCKS) > 12


@pytest.mark.parametrize("page, index, block", BLOCKS, ids=[f"{p.name}-{i}" for p, i, _ in BLOCKS])
def test_block_runs_alone(page, index, block, tmp_path):
    for word, module in OPTIONAL.items():
        if re.search(rf"\b{word}\b", block) and importlib.util.find_spec(module) is None:
            pytest.skip(f"{page.name} block {index} needs {module}, which is not installed")
    script = tmp_path / f"{page.stem}_{index}.py"
    script.write_text(block)
    env = {**os.environ, "MPLBACKEND": "Agg"}  # the examples draw figures, on no display
    r = subprocess.run([sys.executable, script.name], cwd=tmp_path, capture_output=True, text=True, timeout=600,
                       env=env)
    assert r.returncode == 0, f"{page.name} python block {index} failed:\n{block}\n{r.stderr[-3000:]}"
