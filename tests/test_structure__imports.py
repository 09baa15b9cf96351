"""The import structure of ``sim/`` and ``learners/`` (issue #13): no import cycle, and DESIGN's rules.

Every module under ``sim/`` and ``learners/`` is read with :mod:`ast` (nothing is imported), and
every ``import`` / ``from … import`` statement in it counts: at top level, inside functions and
methods, inside ``try``/``except``, and under ``if TYPE_CHECKING:``. TYPE_CHECKING imports count
because they are dependencies all the same (a type of that module in this module's signatures;
a typing-only import is also how a cycle gets hidden rather than removed). To exempt them, set
``COUNT_TYPE_CHECKING = False``: each import keeps whether it sits under TYPE_CHECKING.

Resolution: ``import a.b.c`` and ``from a.b import c`` name the deepest project module they
spell (``a.b.c`` when ``c`` is a submodule, else ``a.b``); implied parent packages are not
edges (``import sim.caravan.env`` runs ``sim/caravan/__init__.py`` too, but that is not a
dependency the importing module chose). Relative imports are resolved against the module's
package. A module importing itself is not an edge. Not seen: imports by computed name
(``importlib.import_module(name)``: the command discovery in ``sim/commands/__init__.py`` and
``SPEC_MODULES`` in ``sim/scenario/kinds.py``, whose spec modules the spec rule checks itself).

Each failing assertion lists every offender with ``file:line``.
"""

from __future__ import annotations

import ast
import functools
from collections import deque
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("sim", "learners")
COUNT_TYPE_CHECKING = True

# Outside libraries by the top-level names they import as.
PYMUNK = frozenset({"pymunk"})
PYGAME = frozenset({"pygame"})
IMAGEIO = frozenset({"imageio", "imageio_ffmpeg"})
MATPLOTLIB = frozenset({"matplotlib", "mpl_toolkits"})
HEAVY = PYMUNK | PYGAME | IMAGEIO | MATPLOTLIB
SIM_TOP_LEVEL_MAX = 6


@dataclass(frozen=True)
class Import:
    """One imported name: ``target`` is a project module, or the dotted name outside the project."""

    module: str
    target: str
    line: int
    type_checking: bool
    in_project: bool

    @property
    def top(self) -> str:
        return self.target.split(".")[0]


@dataclass(frozen=True)
class Tree:
    """The modules of some packages under ``root`` and what each imports."""

    root: Path
    files: dict[str, Path]
    imports: dict[str, tuple[Import, ...]]

    def counted(self, module: str) -> list[Import]:
        return [i for i in self.imports[module] if COUNT_TYPE_CHECKING or not i.type_checking]

    def graph(self) -> dict[str, set[str]]:
        """Module → the project modules it imports."""
        return {m: {i.target for i in self.counted(m) if i.in_project and i.target != m} for m in self.files}

    def path(self, module: str) -> str:
        return self.files[module].relative_to(self.root).as_posix()

    def where(self, imp: Import) -> str:
        return f"{self.path(imp.module)}:{imp.line}"


def module_name(root: Path, path: Path) -> str:
    parts = path.relative_to(root).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


class _Reader(ast.NodeVisitor):
    """Every import statement of one module, resolved against the project's ``known`` modules."""

    def __init__(self, module: str, is_package: bool, known: set[str]) -> None:
        self.module, self.known, self.found = module, known, []
        self.package = module if is_package else module.rpartition(".")[0]
        self.type_checking = False

    def _deepest(self, name: str) -> str | None:
        parts = name.split(".")
        for n in range(len(parts), 0, -1):
            if ".".join(parts[:n]) in self.known:
                return ".".join(parts[:n])
        return None

    def _add(self, node: ast.stmt, name: str, in_project: str | None) -> None:
        self.found.append(Import(self.module, in_project or name, node.lineno, self.type_checking,
                                 in_project is not None))

    def visit_If(self, node: ast.If) -> None:
        test = node.test
        if (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
                isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"):
            before, self.type_checking = self.type_checking, True
            for stmt in node.body:
                self.visit(stmt)
            self.type_checking = before
            for stmt in node.orelse:
                self.visit(stmt)
        else:
            self.generic_visit(node)

    def visit_Import(self, node: ast.Import) -> None:
        for alias in node.names:
            self._add(node, alias.name, self._deepest(alias.name))

    def visit_ImportFrom(self, node: ast.ImportFrom) -> None:
        if node.level:
            up = self.package.split(".")
            base = ".".join(up[:len(up) - (node.level - 1)] + ([node.module] if node.module else []))
        else:
            base = node.module or ""
        for alias in node.names:
            sub = f"{base}.{alias.name}"
            self._add(node, base, sub if sub in self.known else self._deepest(base))


def read_tree(root: Path, packages: tuple[str, ...]) -> Tree:
    files = {module_name(root, p): p for pkg in packages for p in sorted((root / pkg).rglob("*.py"))}
    imports = {}
    for module, path in files.items():
        reader = _Reader(module, path.name == "__init__.py", set(files))
        reader.visit(ast.parse(path.read_text(encoding="utf-8"), filename=str(path)))
        imports[module] = tuple(reader.found)
    return Tree(root, files, imports)


def _components(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components (Tarjan), each sorted; only those of two modules or more."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(out)


def _shortest_cycle(graph: dict[str, set[str]], start: str, within: set[str]) -> list[str]:
    parent = {start: start}
    queue = deque([start])
    while queue:
        v = queue.popleft()
        for w in sorted(graph.get(v, ())):
            if w == start:
                path = [v]
                while path[-1] != start:
                    path.append(parent[path[-1]])
                return [*reversed(path), start]
            if w in within and w not in parent:
                parent[w] = v
                queue.append(w)
    raise AssertionError(f"{start} is on no cycle")


def find_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Import cycles as module lists ``[a, b, …, a]``: the shortest cycle through each module that
    is on one, each listed once and begun at its first module by name; by strongly connected
    component, then by name."""
    cycles: list[list[str]] = []
    for comp in _components(graph):
        rings: set[tuple[str, ...]] = set()
        for module in comp:
            ring = _shortest_cycle(graph, module, set(comp))[:-1]
            first = ring.index(min(ring))
            rings.add(tuple(ring[first:] + ring[:first]))
        cycles += [[*ring, ring[0]] for ring in sorted(rings)]
    return cycles


def _chain(graph: dict[str, set[str]], start: str) -> dict[str, list[str]]:
    """Every project module ``start`` reaches (itself included), with a shortest import chain."""
    chains = {start: [start]}
    queue = deque([start])
    while queue:
        v = queue.popleft()
        for w in sorted(graph.get(v, ())):
            if w not in chains:
                chains[w] = [*chains[v], w]
                queue.append(w)
    return chains


@functools.cache
def project() -> Tree:
    return read_tree(ROOT, PACKAGES)


def _under(tree: Tree, module: str, folder: str) -> bool:
    return tree.path(module).startswith(folder.rstrip("/") + "/")


def _listing(lines: list[str]) -> str:
    return "\n  " + "\n  ".join(lines) if lines else " none"


# -- the checks ---------------------------------------------------------------------------------------


def test_structure__reads_every_module_of_both_packages():
    tree = project()
    expected = {"sim", "learners", "sim.commands.main", "sim.caravan.physics", "learners.sarsa"}
    assert expected <= tree.files.keys()
    assert len(tree.files) == sum(1 for pkg in PACKAGES for _ in (ROOT / pkg).rglob("*.py"))
    assert any(i.target == "learners.errors" for i in tree.imports["sim.commands.main"])


def _edge(tree: Tree, a: str, b: str) -> str:
    """Where ``a`` first imports ``b``."""
    return tree.where(next(i for i in tree.counted(a) if i.in_project and i.target == b))


def test_structure__no_import_cycle():
    tree = project()
    cycles = find_cycles(tree.graph())
    shown = [" → ".join(c) + f"  ({', '.join(_edge(tree, a, b) for a, b in zip(c, c[1:], strict=False))})"
             for c in cycles]
    assert not cycles, f"{len(cycles)} import cycles among sim/ and learners/:" + _listing(shown)


def test_structure__learners_never_import_sim_pymunk_pygame_or_imageio():
    tree = project()
    banned = {"sim"} | PYMUNK | PYGAME | IMAGEIO
    offenders = [f"{tree.where(i)}: {i.module} imports {i.target}" for m in tree.files
                 if m.split(".")[0] == "learners" for i in tree.counted(m) if i.top in banned]
    assert not offenders, "learners/ must not import sim, pymunk, pygame or imageio:" + _listing(offenders)


def _pymunk_allowed(tree: Tree, module: str) -> bool:
    path = tree.path(module)
    physics = {"sim/caravan/physics.py", "sim/race/physics.py", "sim/caravan/tyre_physics.py",
               "sim/race/tyre_physics.py", "sim/race/game_physics.py", "sim/caravan/park/physics.py"}
    name = path.rpartition("/")[2]
    dynamics_private = path.startswith("sim/dynamics/") and name.startswith("_") and name != "__init__.py"
    return path in physics or dynamics_private


LIBRARY_RULES = {
    "pymunk": (PYMUNK, _pymunk_allowed,
               "sim/{caravan,race}/physics.py, sim/{caravan,race}/tyre_physics.py, "
               "sim/race/game_physics.py, sim/caravan/park/physics.py and sim/dynamics/_*.py"),
    "pygame": (PYGAME, lambda tree, m: tree.path(m) == "sim/render/_pygame.py", "sim/render/_pygame.py"),
    "imageio": (IMAGEIO, lambda tree, m: tree.path(m) == "sim/render/writer.py", "sim/render/writer.py"),
    "matplotlib": (MATPLOTLIB, lambda tree, m: _under(tree, m, "sim/figures"), "modules under sim/figures/"),
}


@pytest.mark.parametrize("library", sorted(LIBRARY_RULES))
def test_structure__library_is_imported_only_where_design_allows(library):
    names, allowed, where = LIBRARY_RULES[library]
    tree = project()
    offenders = [f"{tree.where(i)}: {i.module} imports {i.target}" for m in tree.files if not allowed(tree, m)
                 for i in tree.counted(m) if not i.in_project and i.top in names]
    assert not offenders, f"{library} may be imported only by {where}:" + _listing(offenders)


def test_structure__only_sim_commands_imports_sim_commands():
    tree = project()

    def in_commands(name: str) -> bool:
        return name == "sim.commands" or name.startswith("sim.commands.")
    offenders = [f"{tree.where(i)}: {i.module} imports {i.target}" for m in tree.files if not in_commands(m)
                 for i in tree.counted(m) if i.in_project and in_commands(i.target)]
    assert not offenders, "nothing outside sim/commands/ may import sim.commands:" + _listing(offenders)


def test_structure__specs_and_the_scenario_package_stay_light():
    """No ``spec.py`` and no module under ``sim/scenario/`` imports pymunk, pygame, imageio or
    matplotlib, directly or through the project modules it imports (functions included)."""
    tree = project()
    graph = tree.graph()
    subjects = [m for m in tree.files if tree.files[m].name == "spec.py" or _under(tree, m, "sim/scenario")]
    offenders = []
    for subject in subjects:
        for module, chain in _chain(graph, subject).items():
            for i in tree.counted(module):
                if not i.in_project and i.top in HEAVY:
                    offenders.append(f"{subject}: {' → '.join(chain)} ({tree.where(i)} imports {i.target})")
    assert subjects and not offenders, (
        "spec.py modules and sim/scenario/ must not reach pymunk, pygame, imageio or matplotlib:"
        + _listing(offenders))


def test_structure__sim_top_level_holds_at_most_six_modules():
    modules = sorted(p.name for p in (ROOT / "sim").glob("*.py") if p.name != "__init__.py")
    assert len(modules) <= SIM_TOP_LEVEL_MAX, (
        f"sim/ holds {len(modules)} modules besides __init__.py (at most {SIM_TOP_LEVEL_MAX}):"
        + _listing(modules))


# -- the checker checked on synthetic packages ----------------------------------------------------------


def _write(root: Path, files: dict[str, str]) -> None:
    for rel, text in files.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text(text)


def test_structure__cycle_finder_detects_a_synthetic_cycle(tmp_path):
    """pkg.a imports pkg.b inside a function, pkg.b does ``from pkg import c``, pkg.c imports pkg.a:
    one cycle, found however it is entered; the acyclic pkg.d and the outside numpy are not in it."""
    _write(tmp_path, {
        "pkg/__init__.py": "",
        "pkg/a.py": "def f():\n    import pkg.b\n",
        "pkg/b.py": "from pkg import c\n",
        "pkg/c.py": "from . import a\nimport numpy\n",
        "pkg/d.py": "import pkg.a\n",
    })
    graph = read_tree(tmp_path, ("pkg",)).graph()
    assert graph["pkg.a"] == {"pkg.b"} and graph["pkg.b"] == {"pkg.c"} and graph["pkg.c"] == {"pkg.a"}
    assert find_cycles(graph) == [["pkg.a", "pkg.b", "pkg.c", "pkg.a"]]
    graph["pkg.c"] = set()
    assert find_cycles(graph) == []
    assert find_cycles({"x": {"y"}, "y": {"x", "z"}, "z": {"y"}}) == [["x", "y", "x"], ["y", "z", "y"]]


def test_structure__reader_sees_type_checking_relative_and_outside_imports(tmp_path):
    _write(tmp_path, {
        "pkg/__init__.py": "from .sub import thing\n",
        "pkg/sub/__init__.py": "thing = 1\n",
        "pkg/sub/m.py": ("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from ..other import X\n"
                         "else:\n    import matplotlib.pyplot\nfrom .. import sub\n"),
        "pkg/other.py": "class X: ...\n",
    })
    tree = read_tree(tmp_path, ("pkg",))
    got = {(i.target, i.line, i.type_checking, i.in_project) for i in tree.imports["pkg.sub.m"]}
    assert got == {("typing", 1, False, False), ("pkg.other", 3, True, True),
                   ("matplotlib.pyplot", 5, False, False), ("pkg.sub", 6, False, True)}
    assert tree.graph()["pkg"] == {"pkg.sub"} and tree.where(tree.imports["pkg.sub.m"][1]) == "pkg/sub/m.py:3"
