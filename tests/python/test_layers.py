"""The package's shape, held by its sources: imports only at module level (no import inside a
function, no TYPE_CHECKING block: both hide a cycle between layers), the C++ core used by the
engine face alone, and small files and functions (docs/architecture.md gives the limits).

The import direction between layers is import-linter's contract in pyproject.toml (run by
``make lint``); this file checks what import-linter cannot see.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "python" / "gbmpp"
SOURCES = sorted(PACKAGE.rglob("*.py"))
ENGINE = PACKAGE / "engine"
MAX_MODULE_LINES = 400
MAX_CPP_FUNCTION_LINES = 80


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


def _cpp_functions(text: str) -> list[tuple[str, int]]:
    """(signature line, body lines) of every function body at namespace or class level: a `{`
    that ends a line closing a `)` (optionally `const`, `noexcept`, `override`, a trailing
    return type). A lambda inside a body counts towards its function."""
    lines = text.splitlines()
    out = []
    k = 0
    while k < len(lines):
        line = lines[k]
        opens = re.search(
            r"\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[\w:<>]+)?\s*\{$", line
        )
        if (
            opens
            and not re.match(r"\s*(if|for|while|switch|else|do)\b", line.strip())
            and "[" not in line.split("(")[0]
        ):
            depth, j = 0, k
            while j < len(lines):
                depth += lines[j].count("{") - lines[j].count("}")
                if depth == 0:
                    break
                j += 1
            out.append((line.strip(), j - k - 1))
            k = j + 1
            continue
        k += 1
    return out


CPP_SOURCES = sorted((ROOT / "cpp").rglob("*.[ch]pp"))


def test_the_cpp_function_finder_sees_the_step():
    found = dict(_cpp_functions((ROOT / "cpp/gbm/simulation_run.cpp").read_text()))
    lines = found["void Simulation::step_once(bool servos, Real dt) {"]
    assert 10 < lines <= MAX_CPP_FUNCTION_LINES


@pytest.mark.parametrize("path", CPP_SOURCES, ids=_name)
def test_cpp_functions_are_short(path):
    long = [
        (sig, n)
        for sig, n in _cpp_functions(path.read_text(encoding="utf-8"))
        if n > MAX_CPP_FUNCTION_LINES
    ]
    assert not long, f"{_name(path)}: functions over {MAX_CPP_FUNCTION_LINES} lines: {long}"
