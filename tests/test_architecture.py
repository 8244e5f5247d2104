"""The package's architecture, checked on its sources: layers import only below them, no import cycle
(lazy imports inside functions included), no function over ~80 lines."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "humanoid_srf"

#: Layers, bottom first (``docs/architecture.md``, Layers): a module may import its own layer's
#: modules (without a cycle) and those of the layers below.  Leaf modules with no intra-package import
#: sit at the bottom.
LAYERS: list[tuple[str, ...]] = [
    (
        "humanoid_srf.errors",
        "humanoid_srf.version",
        "humanoid_srf.records",
        "humanoid_srf.executor",
        "humanoid_srf.atomic_io",
        "humanoid_srf.input_io",
        "humanoid_srf.disturbance",
        "humanoid_srf.dense_qp",
        "humanoid_srf.progress",
        "humanoid_srf.constraint_groups",
        "humanoid_srf.tolerances",
    ),
    ("humanoid_srf.params",),
    ("humanoid_srf.lipm", "humanoid_srf.schedule", "humanoid_srf.yaw"),
    ("humanoid_srf.tightening",),
    ("humanoid_srf.constraints",),
    ("humanoid_srf.mpc", "humanoid_srf.feasibility", "humanoid_srf.envelope"),
    ("humanoid_srf.gait", "humanoid_srf.simulation"),
    ("humanoid_srf.robot",),
    ("humanoid_srf.walking",),
    ("humanoid_srf.campaigns",),
    ("humanoid_srf.recording",),
    ("humanoid_srf.cli",),
]
#: ``humanoid_srf/__init__.py`` re-exports names of every layer (lazily for the heavy ones).
TOP = "humanoid_srf"
#: Functions may be this long at most (signature and docstring included).
MAX_FUNCTION_LINES = 80


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def _imports(path: Path) -> set[str]:
    """Package modules imported anywhere in ``path`` (module level and inside functions)."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            submodules = {f"{node.module}.{alias.name}" for alias in node.names} & MODULES.keys()
            found.update(submodules)
            if len(submodules) < len(node.names):  # names defined in node.module itself
                found.add(node.module)
    return {name for name in found if name in MODULES}


def _layer(module: str) -> int:
    for index, prefixes in enumerate(LAYERS):
        if any(module == p or module.startswith(p + ".") for p in prefixes):
            return index
    raise AssertionError(f"{module} is in no layer of LAYERS: add it")


GRAPH = {module: _imports(path) - {module} for module, path in MODULES.items()}


@pytest.mark.parametrize("module", sorted(set(MODULES) - {TOP}))
def test_modules_import_only_their_layer_and_below(module: str) -> None:
    upward = [d for d in GRAPH[module] if d == TOP or _layer(d) > _layer(module)]
    assert not upward, f"{module} (layer {_layer(module)}) imports {upward}"


def test_no_import_cycle() -> None:
    state: dict[str, int] = {}  # 1 on the stack, 2 done

    def visit(module: str, stack: list[str]) -> None:
        state[module] = 1
        for dependency in sorted(GRAPH[module]):
            if state.get(dependency) == 1:
                cycle = [*stack[stack.index(dependency) :], dependency]
                raise AssertionError("import cycle: " + " -> ".join(cycle))
            if dependency not in state:
                visit(dependency, [*stack, dependency])
        state[module] = 2

    for module in sorted(GRAPH):
        if module not in state:
            visit(module, [module])


def test_the_checks_see_a_cycle_and_an_upward_import() -> None:
    """The two checks above are not vacuous: the graph has the edges they police."""
    assert "humanoid_srf.params" in GRAPH["humanoid_srf.mpc"]
    assert _layer("humanoid_srf.walking.controller") > _layer("humanoid_srf.mpc")
    assert "humanoid_srf.walking.loop" in GRAPH["humanoid_srf.walking.gate"]


def test_no_function_is_longer_than_the_limit() -> None:
    long = []
    for module, path in MODULES.items():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                length = node.end_lineno - node.lineno + 1
                if length > MAX_FUNCTION_LINES:
                    long.append(f"{module}.{node.name}: {length} lines")
    assert not long, long
