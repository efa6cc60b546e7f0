"""The mpc modules import each other without cycles (function-level imports included)."""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import networkx as nx

ROOT = Path(__file__).resolve().parent.parent


def module_name(path: Path, root: Path) -> str:
    """`mpc/sim/robot/robot.py` -> `mpc.sim.robot.robot`; a package's `__init__` is the package."""
    parts = list(path.relative_to(root).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(node: ast.AST) -> Iterator[ast.Import | ast.ImportFrom]:
    """Every import statement under `node`, at any depth, except under `if TYPE_CHECKING:`."""
    for child in ast.iter_child_nodes(node):
        if isinstance(child, ast.If) and _type_checking(child):
            for other in child.orelse:
                yield from _imports_of(other)
            continue
        yield from _imports_of(child)


def _imports_of(node: ast.AST) -> Iterator[ast.Import | ast.ImportFrom]:
    if isinstance(node, ast.Import | ast.ImportFrom):
        yield node
    yield from _imports(node)


def _resolve(node: ast.ImportFrom, module: str, is_package: bool) -> str:
    if not node.level:
        return node.module or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join([*base, *([node.module] if node.module else [])])


def targets(path: Path, root: Path, modules: set[str]) -> set[str]:
    """The modules of `modules` that the file imports (a `from pkg import name` of a submodule
    counts as importing the submodule)."""
    module, is_package = module_name(path, root), path.name == "__init__.py"
    found: set[str] = set()
    for node in _imports(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        else:
            source = _resolve(node, module, is_package)
            names = [f"{source}.{a.name}" if f"{source}.{a.name}" in modules else source
                     for a in node.names]
        found.update(_known(name, modules) for name in names)
    found.discard("")
    found.discard(module)
    return found


def _known(name: str, modules: set[str]) -> str:
    """The longest prefix of `name` that is an mpc module ('' outside mpc)."""
    parts = name.split(".")
    for end in range(len(parts), 0, -1):
        candidate = ".".join(parts[:end])
        if candidate in modules:
            return candidate
    return ""


def import_graph(root: Path = ROOT, package: str = "mpc") -> nx.DiGraph:
    """Module -> imported module, over every module of `package` (a folder under `root`)."""
    files = sorted((root / package).rglob("*.py"))
    modules = {module_name(f, root) for f in files}
    graph = nx.DiGraph()
    graph.add_nodes_from(modules)
    for f in files:
        graph.add_edges_from((module_name(f, root), t) for t in targets(f, root, modules))
    return graph


def test_the_graph_sees_function_level_and_relative_imports(tmp_path: Path) -> None:
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("from pkg.sub import b\n")
    (pkg / "a.py").write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                              "    from pkg import c\nelse:\n    import pkg.d\n")
    (pkg / "c.py").write_text("import os\n")
    (pkg / "d.py").write_text("")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "sub" / "b.py").write_text("def f():\n    from .. import a\n    from . import e\n")
    (pkg / "sub" / "e.py").write_text("from ..a import x\n")
    graph = import_graph(tmp_path, "pkg")
    assert set(graph.edges) == {("pkg", "pkg.sub.b"), ("pkg.sub.b", "pkg.a"),
                                ("pkg.sub.b", "pkg.sub.e"), ("pkg.sub.e", "pkg.a"),
                                ("pkg.a", "pkg.d")}
    (pkg / "d.py").write_text("class D:\n    def m(self):\n        import pkg\n")
    assert ["pkg", "pkg.sub.b", "pkg.a", "pkg.d", "pkg"] in [
        _rotated(c) for c in nx.simple_cycles(import_graph(tmp_path, "pkg"))]


def test_hands_and_sensors_do_not_depend_on_the_robot() -> None:
    graph = import_graph()
    for module in ("mpc.sim.robot.hands", "mpc.sim.robot.hands.base", "mpc.sim.robot.sensors"):
        assert "mpc.sim.robot.robot" not in nx.descendants(graph, module), module
    subclasses = {"mpc.sim.robot.hands.parallel", "mpc.sim.robot.hands.three_finger"}
    assert not subclasses & nx.descendants(graph, "mpc.sim.robot.hands.base")


def test_no_import_cycles() -> None:
    cycles = sorted(_rotated(c) for c in nx.simple_cycles(import_graph()))
    assert not cycles, "import cycles:\n" + "\n".join(" -> ".join(c) for c in cycles)


def _rotated(cycle: list[str]) -> list[str]:
    """The cycle starting at its smallest module, closed (a -> b -> a)."""
    k = cycle.index(min(cycle))
    turned = cycle[k:] + cycle[:k]
    return [*turned, turned[0]]


def test_the_path_check_shares_the_object_frames_without_importing_the_lowering() -> None:
    """mpc/check/paths.py kept its own copy of geometry.object_axes (`_rotation`, the same
    Rz Ry Rx) so that `mpc validate` need not import mpc.lower; the one copy now lives in
    mpc/frames.py, which both import, and nothing the path check imports is in mpc.lower."""
    from mpc import frames
    from mpc.check import paths
    from mpc.lower import geometry

    graph = import_graph()
    assert not {m for m in nx.descendants(graph, "mpc.check.paths") if m.startswith("mpc.lower")}
    assert "mpc.frames" in nx.descendants(graph, "mpc.check.paths")
    assert geometry.object_axes is frames.object_axes and not hasattr(paths, "_rotation")
