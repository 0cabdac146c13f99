"""The `examples` extra installs what examples/paper.ipynb imports (issue 32)."""

from __future__ import annotations

import ast
import json
import re
import sys
from pathlib import Path
from typing import Set

import pytest

ROOT = Path(__file__).resolve().parents[3]


def requirement_names(requirements: list[str]) -> Set[str]:
    return {re.split(r"[<>=!~\[; ]", r, maxsplit=1)[0].lower() for r in requirements}


@pytest.mark.skipif(sys.version_info < (3, 11), reason="tomllib is Python >= 3.11")
def test_the_examples_extra_covers_the_notebook_imports() -> None:
    import tomllib

    project = tomllib.loads((ROOT / "crates/rotorbear-py/pyproject.toml").read_text())["project"]
    base = requirement_names(project["dependencies"])
    examples = requirement_names(project["optional-dependencies"]["examples"])
    assert {"matplotlib", "tqdm"} <= examples
    notebook = json.loads((ROOT / "examples/paper.ipynb").read_text())
    imported: Set[str] = set()
    for cell in notebook["cells"]:
        if cell["cell_type"] != "code":
            continue
        for node in ast.walk(ast.parse("".join(cell["source"]))):
            if isinstance(node, ast.Import):
                imported |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                imported.add(node.module.split(".")[0])
    third_party = {m for m in imported if m not in sys.stdlib_module_names and m != "rotorbear"}
    assert third_party, "the notebook imports nothing?"
    missing = third_party - base - examples
    assert not missing, f"the notebook imports {sorted(missing)}, which neither the dependencies nor the examples extra install"
    # the notebook and the README tell the reader to install it
    install = 'pip install "./crates/rotorbear-py[examples]"'
    assert install in "".join("".join(c["source"]) for c in notebook["cells"])
    assert install in (ROOT / "README.md").read_text()
