"""The package's shape, held by its sources: imports only at module level (no import inside a
function, no TYPE_CHECKING block: both hide a cycle between layers), the C++ core used by the
engine face alone, and small files and functions (docs/architecture.md gives the limits).

The import direction between layers is import-linter's contract in pyproject.toml (run by
``make lint``); this file checks what import-linter cannot see.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "python" / "gbmpp"
SOURCES = sorted(PACKAGE.rglob("*.py"))
ENGINE = PACKAGE / "engine"
MAX_MODULE_LINES = 400


def _tree(path: Path) -> ast.Module:
    return ast.parse(path.read_text(encoding="utf-8"), str(path))


def _name(path: Path) -> str:
    return str(path.relative_to(ROOT))


def test_the_sources_are_found():
    assert len(SOURCES) > 40 and (ENGINE / "simulation.py") in SOURCES


@pytest.mark.parametrize("path", SOURCES, ids=_name)
def test_imports_only_at_module_level(path):
    inner = []
    for node in ast.walk(_tree(path)):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            inner += [
                f"line {sub.lineno}: {ast.unparse(sub)}"
                for sub in ast.walk(node)
                if isinstance(sub, ast.Import | ast.ImportFrom)
            ]
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            inner.append(f"line {node.lineno}: a TYPE_CHECKING block")
    assert not inner, f"{_name(path)} imports inside a function: {inner}"


@pytest.mark.parametrize("path", SOURCES, ids=_name)
def test_only_the_engine_touches_the_core(path):
    if ENGINE in path.parents:
        return
    uses = []
    for node in ast.walk(_tree(path)):
        if isinstance(node, ast.ImportFrom) and (
            (node.module or "").endswith("_core") or any(a.name == "_core" for a in node.names)
        ):
            uses.append(f"line {node.lineno}: {ast.unparse(node)}")
        elif isinstance(node, ast.Import) and any(a.name.endswith("._core") for a in node.names):
            uses.append(f"line {node.lineno}: {ast.unparse(node)}")
        elif isinstance(node, ast.Attribute) and node.attr == "_core":
            uses.append(f"line {node.lineno}: {ast.unparse(node)}")
    assert not uses, f"{_name(path)} reaches into gbmpp._core: {uses}"


@pytest.mark.parametrize("path", SOURCES, ids=_name)
def test_modules_are_small(path):
    lines = len(path.read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_MODULE_LINES, f"{_name(path)} has {lines} lines"
