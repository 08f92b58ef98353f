"""The package's import structure, read from the sources with ``ast`` (nothing is imported).

Two rules (DESIGN.md, "keep the dependency arrows one way"; issue 15, "Must show"):

* a physics module imports none of ``coaxrotor.reproduce``, ``coaxrotor.plotting``, ``coaxrotor.io``
  and ``coaxrotor.cli``, at module level or inside a function;
* the module import graph has no cycle (two modules importing each other, or any longer loop),
  function-level imports included.

Which modules count as physics: the packages and modules that compute (airfoils, bemt, design, fvm,
propeller, geometry, operating, momentum, trim, metrics, results, controls, analysis, sweeps and the
shared ``_validation``). Not physics: the four layers above (they sit on top of the results);
``cases`` (named rotors built from the physics, whose data files are read through ``io``); ``data``
(files only); ``sweep`` (the sweep-file runner: it parses sweep files with ``io.case``, writes zarr
stores and figures, an application layer beside ``cli``); and the top-level ``coaxrotor`` (re-exports).
No physics module is exempt (the propeller measurement readers live in ``io.propeller_data``).

An edge is every ``import coaxrotor...`` / ``from ... import ...`` that names a module of the
package (``from pkg import name`` counts as an import of ``pkg.name`` where that is a module, else of
``pkg``). Importing ``a.b`` also runs ``a/__init__.py``, but that implicit edge is not counted: a
package whose ``__init__`` re-exports its submodules would otherwise always be a "cycle". Imports
under ``if TYPE_CHECKING:`` are not counted either (they never run).
"""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[2] / "src"
PACKAGE = "coaxrotor"

PHYSICS = ("airfoils", "bemt", "design", "fvm", "propeller", "geometry", "operating", "momentum", "trim", "metrics",
           "results", "controls", "analysis", "sweeps", "_validation")
FORBIDDEN = ("reproduce", "plotting", "io", "cli")
def module_name(path: Path, src: Path) -> str:
    parts = list(path.relative_to(src).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or \
        (isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(tree: ast.AST):
    """Every Import / ImportFrom node of ``tree`` (any depth), except those under ``if TYPE_CHECKING:``."""
    stack = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
        children = list(ast.iter_child_nodes(node))
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            children = node.orelse
        stack.extend(children)


def imported_modules(module: str, is_package: bool, tree: ast.AST, known: set[str]) -> set[str]:
    """The modules of ``known`` that ``module`` imports (see the module docstring for what counts)."""
    out = set()
    for node in _imports(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        else:
            if node.level:
                base = module.split(".") if is_package else module.split(".")[:-1]
                base = base[:len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            names = [f"{target}.{a.name}" if f"{target}.{a.name}" in known else target for a in node.names]
        for name in names:
            while name and name not in known:  # `import a.b.c` of a non-module attribute path
                name = name.rpartition(".")[0]
            if name and name != module:
                out.add(name)
    return out


def import_graph(src: Path = SRC, package: str = PACKAGE) -> dict[str, set[str]]:
    """{module: the package's modules it imports} over every ``.py`` file of ``src/package``."""
    paths = {module_name(p, src): p for p in sorted((src / package).rglob("*.py"))}
    known = set(paths)
    return {m: imported_modules(m, p.name == "__init__.py", ast.parse(p.read_text(encoding="utf-8")), known)
            for m, p in paths.items()}


def _in(module: str, roots) -> bool:
    return any(module == r or module.startswith(r + ".") for r in roots)


def layer_violations(graph: dict[str, set[str]], package: str = PACKAGE, physics=PHYSICS,
                     forbidden=FORBIDDEN) -> list[tuple[str, str]]:
    """(physics module, forbidden module it imports) pairs, sorted."""
    phys = [f"{package}.{p}" for p in physics]
    bad = [f"{package}.{f}" for f in forbidden]
    return sorted((m, d) for m, deps in graph.items() if _in(m, phys)
                  for d in deps if _in(d, bad))


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The import cycles: every strongly connected component of more than one module (Tarjan's
    algorithm, iterative), each sorted, the list sorted; a module importing itself is not a cycle."""
    index, low, on_stack, stack, found = {}, {}, set(), [], []
    counter = 0
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph.get(root, ()))))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            v, it = work[-1]
            w = next(it, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(graph.get(w, ())))))
                elif w in on_stack:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1:
                    found.append(sorted(comp))
    return sorted(found)


# ---- the package ---------------------------------------------------------------------------------
def test_the_graph_covers_the_package():
    graph = import_graph()
    assert len(graph) > 50
    for m in ("coaxrotor.reproduce", "coaxrotor.reproduce.bemt", "coaxrotor.cases.harrington", "coaxrotor.cli.main",
              "coaxrotor.io.design_case"):
        assert m in graph, m
    # edges the checks rely on are seen, function-level ones included
    assert "coaxrotor.reproduce.design" in graph["coaxrotor.reproduce"]
    assert "coaxrotor.plotting.design" in graph["coaxrotor.reproduce.design"]  # inside functions only
    assert "coaxrotor.cli.common" in graph["coaxrotor.cli.propeller_command"]


def test_physics_imports_no_reproduce_plotting_io_or_cli():
    assert layer_violations(import_graph()) == []


def test_no_import_cycles():
    assert cycles(import_graph()) == []


# ---- the checks can fail -------------------------------------------------------------------------
def _write(root: Path, files: dict[str, str]) -> Path:
    for rel, text in files.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    return root


# a small package with one fault of each kind: a physics module importing plotting inside a function,
# a two-module cycle through a function-level import, a three-module cycle; and what does not count
BAD_PACKAGE = {
    "pkg/__init__.py": "from .geometry import Blade\n",
    "pkg/geometry.py": "class Blade: ...\n",
    "pkg/bemt/__init__.py": "from .solver import solve\n",
    "pkg/bemt/solver.py": "from ..geometry import Blade\n\ndef solve():\n    from ..plotting import plot\n",
    "pkg/plotting/__init__.py": "def plot(): ...\n",
    "pkg/trim.py": "from . import metrics\n",
    "pkg/metrics.py": "def f():\n    from .trim import g\n",
    "pkg/a.py": "import pkg.b\n",
    "pkg/b.py": "from pkg import c\n",
    "pkg/c.py": "from .a import x\n",
    "pkg/io/__init__.py": "",
    "pkg/io/case.py": "from ..bemt.solver import solve\n",  # io may import physics
    "pkg/results.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .io.case import X\n",
}
FIXED = {"pkg/bemt/solver.py": "from ..geometry import *\nfrom . import kernels\n", "pkg/bemt/kernels.py": "import math\n",
         "pkg/metrics.py": "import numpy\n", "pkg/c.py": "x = 1\n"}


def test_a_bad_package_is_caught(tmp_path):
    graph = import_graph(_write(tmp_path, BAD_PACKAGE), "pkg")
    assert graph["pkg.bemt.solver"] == {"pkg.geometry", "pkg.plotting"}
    assert graph["pkg.results"] == set()  # TYPE_CHECKING imports never run
    assert layer_violations(graph, "pkg") == [("pkg.bemt.solver", "pkg.plotting")]
    assert cycles(graph) == [["pkg.a", "pkg.b", "pkg.c"], ["pkg.metrics", "pkg.trim"]]


def test_the_same_package_fixed_passes(tmp_path):
    graph = import_graph(_write(tmp_path, BAD_PACKAGE | FIXED), "pkg")
    assert graph["pkg.bemt.solver"] == {"pkg.geometry", "pkg.bemt.kernels"}
    assert layer_violations(graph, "pkg") == [] and cycles(graph) == []
