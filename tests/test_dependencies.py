"""Every library the package imports is one it declares (pyproject.toml), so a fresh
``pip install '.[fast]'`` has it. The test environment holds more (dask brings PyYAML, for one),
which once hid an undeclared ``import yaml`` from every other test."""

from __future__ import annotations

import ast
import sys
import tomllib
from importlib.metadata import packages_distributions
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: Imported through a declared dependency that requires it (dependency → what it brings).
VIA = {
    "fonttools": "weasyprint",
    "markupsafe": "jinja2",
    "llvmlite": "numba",
    "distributed": "dask",
}


def _name(requirement: str) -> str:
    for sep in "<>=!~[; ":
        requirement = requirement.split(sep)[0]
    return requirement.strip().lower().replace("_", "-")


def test_every_imported_library_is_declared():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    declared = {_name(r) for r in project["dependencies"]}
    for extra in ("fast", "cluster"):
        declared |= {_name(r) for r in project["optional-dependencies"][extra]}
    dists = packages_distributions()
    missing = []
    for path in sorted((ROOT / "eurocheck").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                top = name.split(".")[0]
                if top == "eurocheck" or top in sys.stdlib_module_names:
                    continue
                owners = {_name(d) for d in dists.get(top, [top])}
                ok = owners & declared or any(VIA.get(o) in declared for o in owners)
                if not ok:
                    missing.append(f"{path.relative_to(ROOT)}:{node.lineno}: {name} ({owners})")
    assert not missing, "undeclared imports:\n" + "\n".join(missing)
