"""The package's layout by concern: imports point down, and there is no cycle.

Layers, bottom to top: ``errors`` and ``_core``; ``scenario`` (schema,
loading, the core objects); ``results``; ``sim`` (simulate); ``plots``;
``study``; then the entry points (``cli``, the compatibility modules
``plotting``, ``comparison``, ``result``, and the package itself). A module
imports at module level only from its own subpackage or a lower layer; an
import inside a function may reach up (``Result.plot`` draws with
``auvpath.plots``) but the whole graph of imports stays acyclic.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import auvpath
import pytest

ROOT = Path(auvpath.__file__).parent
LAYERS = {
    "errors": 0,
    "_core": 0,
    "scenario": 1,
    "results": 2,
    "sim": 3,
    "plots": 4,
    "study": 5,
    "sweep": 6,
    "cli": 6,
    "plotting": 6,
    "comparison": 6,
    "result": 6,
    "__main__": 7,
    "": 7,  # auvpath/__init__.py
}


def _modules() -> dict[str, Path]:
    out = {}
    for path in ROOT.rglob("*.py"):
        parts = path.relative_to(ROOT).with_suffix("").parts
        name = ".".join(("auvpath", *parts))
        out[name.removesuffix(".__init__")] = path
    return out


MODULES = _modules()


def _top(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def _package(module: str) -> str:
    """The module's package (``auvpath.scenario`` for ``auvpath.scenario.build``)."""
    path = MODULES.get(module)
    if path is not None and path.name == "__init__.py":
        return module
    return module.rsplit(".", 1)[0]


def _resolve(name: str, imported: str | None) -> str:
    """The auvpath module an import names (a submodule, else the module itself)."""
    if imported is not None and (f"{name}.{imported}" in MODULES or f"{name}.{imported}" == "auvpath._core"):
        return f"{name}.{imported}"
    return name


def _imports(module: str) -> list[tuple[str, bool]]:
    """(imported auvpath module, at module level) for each import of ``module``,
    those under ``if TYPE_CHECKING:`` excluded."""
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    found: list[tuple[str, bool]] = []

    def visit(node: ast.AST, top: bool) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and "TYPE_CHECKING" in ast.unparse(child.test):
                continue
            inner = top and not isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
            if isinstance(child, ast.ImportFrom) and child.module and child.module.split(".")[0] == "auvpath":
                found.extend((_resolve(child.module, a.name), top) for a in child.names)
            elif isinstance(child, ast.Import):
                found.extend((a.name, top) for a in child.names if a.name.split(".")[0] == "auvpath")
            visit(child, inner)

    visit(tree, True)
    return [(m, top) for m, top in found if m in MODULES or m == "auvpath._core"]


def test_the_layers_cover_every_module():
    assert {_top(m) for m in MODULES} <= set(LAYERS)


@pytest.mark.parametrize("module", sorted(MODULES))
def test_module_level_imports_point_down(module):
    layer = LAYERS[_top(module)]
    for target, top in _imports(module):
        if not top or _top(target) == _top(module) and _top(module):
            continue
        assert LAYERS[_top(target)] < layer, f"{module} imports {target} (layer {LAYERS[_top(target)]} >= {layer})"


def test_no_import_cycle():
    """Every import, lazy ones included; importing a module of another
    subpackage also runs that subpackage's ``__init__``."""
    graph: dict[str, set[str]] = {m: set() for m in MODULES}
    for module in MODULES:
        if module != "auvpath" and _package(module) == module:  # a subpackage may load any of its modules
            graph[module] |= {m for m in MODULES if m.startswith(f"{module}.")}
        for target, _top_level in _imports(module):
            if target == "auvpath._core" or target == module:
                continue
            graph[module].add(target)
            package = _package(target)
            # (the root package is the entry point, already running when any of it is imported)
            if package not in (_package(module), "auvpath", target) and package in MODULES:
                graph[module].add(package)
    state: dict[str, int] = {}
    stack: list[str] = []

    def dfs(node: str) -> None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                cycle = stack[stack.index(nxt) :] + [nxt]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if nxt not in state:
                dfs(nxt)
        stack.pop()
        state[node] = 2

    for module in sorted(graph):
        if module not in state:
            dfs(module)


def _fresh(code: str) -> str:
    return subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout.strip()


def test_matplotlib_only_when_a_figure_is_made():
    code = (
        "import sys, auvpath, auvpath.plots, auvpath.study, auvpath.cli\n"
        "r = auvpath.simulate('ls07_fig3_6', **{'simulation.duration': 1.0})\n"
        "auvpath.compare(['ls07_fig3_6'], **{'simulation.duration': 1.0}).table()\n"
        "print('matplotlib' in sys.modules)\n"
        "import matplotlib; matplotlib.use('Agg'); r.plot('trajectory')\n"
        "print('matplotlib.pyplot' in sys.modules)\n"
    )
    assert _fresh(code).split() == ["False", "True"]


def test_public_names_stay_importable():
    from auvpath import comparison, plotting, result
    from auvpath.comparison import COLUMNS, QUANTITIES, Comparison, compare
    from auvpath.plotting import FIGURES_3D, plot_trajectory, save_figures
    from auvpath.result import DEFAULT_THRESHOLD, Result

    assert comparison.compare is compare is auvpath.compare and Comparison is auvpath.Comparison
    assert result.Result is Result is auvpath.Result and DEFAULT_THRESHOLD == {2: 0.1, 3: 0.5}
    assert plotting.plot_trajectory is plot_trajectory and callable(save_figures) and "adaptive" in FIGURES_3D
    assert "y1" in QUANTITIES and "run" in COLUMNS


def test_every_core_class_lives_in_auvpath_core():
    """The bindings declare every class with ``module = "auvpath._core"`` (pickling, reprs, stubs)."""
    from auvpath import _core

    classes = [obj for obj in vars(_core).values() if isinstance(obj, type)]
    assert len(classes) >= 17
    assert {c.__name__: c.__module__ for c in classes} == {c.__name__: "auvpath._core" for c in classes}
