"""The package's architecture: layers with one direction of import and no import cycle.

Every module of ``arena`` belongs to one layer (:data:`LAYERS`, lowest first). A module may
import modules of its own layer and of lower layers only, and the modules import each other
without a cycle. Imports are read from the source (the AST), wherever they stand: at module
level, under ``if TYPE_CHECKING:``, or inside a function; the only imports allowed inside a
function are of the optional extras in :data:`LAZY_EXTRAS` (heavy, and absent from a minimal
install). docs/architecture.md draws the same layers.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
PACKAGE = REPO / "arena"

#: Layers, lowest first: (name, the files and folders it holds, relative to the repository).
LAYERS: list[tuple[str, tuple[str, ...]]] = [
    ("base", ("arena/_version.py", "arena/errors.py", "arena/geometry.py", "arena/kinematics.py",
              "arena/grid.py", "arena/expr.py", "arena/observations.py", "arena/controller.py")),
    ("config", ("arena/config/",)),
    ("plugins", ("arena/shapes/", "arena/drives/", "arena/sensors/", "arena/behaviors/")),
    ("core", ("arena/world.py", "arena/robot.py", "arena/sim/", "arena/recording/", "arena/guard.py")),
    # services, each above the ones it builds on
    ("game", ("arena/game/",)),
    ("batch", ("arena/batch/",)),
    ("draw", ("arena/draw/",)),
    ("report", ("arena/report/",)),
    ("view", ("arena/view/",)),
    ("video", ("arena/video.py",)),
    ("apps", ("arena/rewards.py", "arena/episodes.py", "arena/spaces.py", "arena/gym.py", "arena/pettingzoo.py",
              "arena/bench.py", "arena/gallery.py")),
    ("cli", ("arena/cli/",)),
    # the package's face: hands on the public API and imports what registers itself
    ("face", ("arena/__init__.py",)),
]

#: Top-level modules that may be imported inside a function: optional extras, heavy to import.
LAZY_EXTRAS = frozenset({"pygame", "matplotlib", "dask", "distributed", "gymnasium", "numba", "rich",
                         "imageio_ffmpeg"})

#: Imports under ``if TYPE_CHECKING:`` that name a higher layer's class in annotations only,
#: with the reason each is still there. Nothing else may reach up, not even for types.
TYPE_ONLY_UP: dict[tuple[str, str], str] = {
    ("arena/sensors/raycast/caster.py", "arena/world.py"): "the ray caster is built from a World's geometry",
    ("arena/sensors/frame.py", "arena/world.py"): "the sensing frame holds the world it shows",
}


#: Longest module, in lines: a longer one mixes concerns and is split by what its parts hold.
MAX_LINES = 400

#: Cohesive kernels allowed past :data:`MAX_LINES`, with the reason (their docstrings say it too).
KERNELS: dict[str, str] = {
    "arena/kinematics.py": "the book's closed forms, checked against the general wheel model they specialise",
    "arena/sensors/raycast/kernels.py": "compiled kernels that call each other as compiled globals of one module",
}


@dataclass(frozen=True)
class Import:
    importer: str       # a file, relative to the repository
    imported: str       # a file of the package, relative to the repository
    line: int
    kind: str           # "module", "type" (under TYPE_CHECKING) or "function"


def _modules() -> list[Path]:
    return sorted(p for p in PACKAGE.rglob("*.py") if "__pycache__" not in p.parts)


def _rel(path: Path) -> str:
    return path.relative_to(REPO).as_posix()


def _module_file(dotted: str) -> Path | None:
    """The file of ``arena.x.y`` (a module or a package's __init__), if it is in the package."""
    parts = dotted.split(".")
    if parts[0] != "arena":
        return None
    base = REPO.joinpath(*parts)
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _package_of(path: Path) -> list[str]:
    parts = list(path.relative_to(REPO).with_suffix("").parts)
    return parts[:-1] if parts[-1] == "__init__" else parts[:-1]


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _walk(node: ast.AST, kind: str):
    """(import node, kind) of every import below ``node``; ``kind`` changes inside functions
    and TYPE_CHECKING blocks."""
    for child in ast.iter_child_nodes(node):
        if isinstance(child, (ast.Import, ast.ImportFrom)):
            yield child, kind
        elif isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
            yield from _walk(child, "function")
        elif isinstance(child, ast.If) and _is_type_checking(child.test) and kind == "module":
            for stmt in child.body:
                yield from _walk(ast.Module(body=[stmt], type_ignores=[]), "type")
            for stmt in child.orelse:
                yield from _walk(ast.Module(body=[stmt], type_ignores=[]), kind)
        else:
            yield from _walk(child, kind)


def _targets(node: ast.Import | ast.ImportFrom, path: Path) -> list[str]:
    """Dotted names of the modules an import statement reads from (``from . import x`` reads
    the submodule ``x`` when there is one, the package only for names it defines)."""
    if isinstance(node, ast.Import):
        return [alias.name for alias in node.names]
    if node.level:
        package = _package_of(path)
        base = package[: len(package) - node.level + 1]
        module = ".".join(base + ([node.module] if node.module else []))
    else:
        module = node.module or ""
    subs = [f"{module}.{alias.name}" for alias in node.names]
    found = [sub for sub in subs if _module_file(sub) is not None]
    return found if len(found) == len(subs) else [module, *found]


def _imports(path: Path) -> tuple[list[Import], list[tuple[int, str]]]:
    """The package-internal imports of a module, and its function-level imports of anything
    that is not an optional extra."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    inner, lazy = [], []
    for node, kind in _walk(tree, "module"):
        for dotted in _targets(node, path):
            target = _module_file(dotted)
            if kind == "function" and dotted.split(".")[0] not in LAZY_EXTRAS:
                lazy.append((node.lineno, dotted))
            if target is not None and target != path:
                inner.append(Import(_rel(path), _rel(target), node.lineno, kind))
    return inner, lazy


def _layer_of(rel: str) -> int | None:
    best, best_len = None, -1
    for i, (_, members) in enumerate(LAYERS):
        for member in members:
            if (rel == member or (member.endswith("/") and rel.startswith(member))) and len(member) > best_len:
                best, best_len = i, len(member)
    return best


ALL = {_rel(p): _imports(p) for p in _modules()}


def test_every_module_has_a_layer():
    missing = [rel for rel in ALL if _layer_of(rel) is None]
    assert not missing, f"put these modules in a layer of LAYERS: {missing}"


def test_no_module_imports_a_higher_layer():
    bad = []
    for rel, (imports, _) in ALL.items():
        for imp in imports:
            src, dst = _layer_of(imp.importer), _layer_of(imp.imported)
            if src is None or dst is None or dst <= src:
                continue
            if imp.kind == "type" and (imp.importer, imp.imported) in TYPE_ONLY_UP:
                continue
            bad.append(f"{imp.importer}:{imp.line} ({LAYERS[src][0]}) imports {imp.imported} "
                       f"({LAYERS[dst][0]}){' for types' if imp.kind == 'type' else ''}")
    assert not bad, "imports against the direction of the layers:\n" + "\n".join(bad)


def test_functions_import_only_optional_extras():
    bad = [f"{rel}:{line} imports {name} inside a function" for rel, (_, lazy) in ALL.items()
           for line, name in lazy]
    assert not bad, ("import at module level (only optional extras " + ", ".join(sorted(LAZY_EXTRAS))
                     + " may be imported where they are needed):\n" + "\n".join(bad))


def _cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges.get(v, ())):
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

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def test_no_import_cycle():
    edges: dict[str, set[str]] = {}
    for rel, (imports, _) in ALL.items():
        edges.setdefault(rel, set()).update(
            i.imported for i in imports
            if i.imported != "arena/__init__.py" and (i.importer, i.imported) not in TYPE_ONLY_UP)
    cycles = _cycles(edges)
    assert not cycles, "modules that import each other in a circle:\n" + "\n".join(" <-> ".join(c) for c in cycles)


def test_the_face_is_imported_by_no_module():
    # arena/__init__.py composes the package; a module that imports it depends on everything
    bad = [f"{imp.importer}:{imp.line}" for rel, (imports, _) in ALL.items() for imp in imports
           if imp.imported == "arena/__init__.py"]
    assert not bad, f"import the module you need, not the package: {bad}"


def _line_count(path: Path) -> int:
    with path.open("rb") as fh:
        return sum(1 for _ in fh)


def test_no_module_is_over_the_size_limit():
    # the shipped controllers install as arena.controllers: the same limit holds for them
    shipped = [_rel(p) for p in sorted((REPO / "controllers").glob("*.py"))]
    long = {rel: n for rel in [*ALL, *shipped] if (n := _line_count(REPO / rel)) > MAX_LINES}
    bad = [f"{rel}: {n} lines" for rel, n in sorted(long.items()) if rel not in KERNELS]
    assert not bad, (f"modules over {MAX_LINES} lines: split each by what its parts hold (or, for a cohesive "
                     "kernel, add it to KERNELS with the reason and say why in its docstring):\n" + "\n".join(bad))


def test_the_kernels_say_why_they_are_long():
    for rel in KERNELS:
        doc = ast.get_docstring(ast.parse((REPO / rel).read_text(encoding="utf-8"))) or ""
        assert "one module on purpose" in doc.lower(), f"{rel}: its docstring must say why it is one module"


# the checks themselves --------------------------------------------------------------------------

def test_the_walker_sees_function_and_type_imports(tmp_path):
    src = PACKAGE / "config" / "_probe_for_test.py"
    src.write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from ..sim import Simulation\n"
                   "def f():\n    import shapely\n    from ..world import World\n    import pygame\n")
    try:
        imports, lazy = _imports(src)
    finally:
        src.unlink()
    kinds = {(i.imported, i.kind) for i in imports}
    assert kinds == {("arena/sim/__init__.py", "type"), ("arena/world.py", "function")}
    assert [name for _, name in lazy] == ["shapely", "arena.world"]


def test_the_cycle_finder_finds_a_circle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []


@pytest.mark.parametrize("rel, layer", [("arena/drives/fws.py", "plugins"), ("arena/config/registry.py", "config"),
                                        ("arena/sim/simulation.py", "core"), ("arena/cli/main.py", "cli")])
def test_layer_lookup(rel, layer):
    assert LAYERS[_layer_of(rel)][0] == layer
