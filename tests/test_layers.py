"""The package's imports run one way: no circles, nothing imports a higher floor.

The imports are read statically (``ast``) from every module of ``hopsim``:
module-level imports and imports inside functions alike (a function-level
import is a dependency too, only a hidden one). ``TYPE_CHECKING`` imports are
left out: they never run. Importing ``a.b.c`` also runs the packages ``a`` and
``a.b`` (their ``__init__``), so those count as imported as well, unless the
importer lives inside them (then they are already running).

The floors, bottom to top, are written down in ``docs/LAYERS.md``; a module may
import its own floor (without a circle) and the floors below, never above.
A function-level import is allowed only where :data:`LAZY` gives the reason
(the command line loads numba, scipy and matplotlib on first use, so that
``hopsim list`` and ``--help`` stay fast); every other import sits at the top
of its file, where a reader sees it.
"""

from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

import hopsim

ROOT = Path(hopsim.__file__).parent

# bottom to top; a module belongs to the floor of the longest prefix that names it
FLOORS: tuple[tuple[str, ...], ...] = (
    ("hopsim", "hopsim.params", "hopsim.lazy", "hopsim.processes", "hopsim.sources", "hopsim.jit"),
    ("hopsim.hybrid", "hopsim.mechanics"),
    ("hopsim.models",),
    ("hopsim.control", "hopsim.analysis", "hopsim.metrics", "hopsim.claims"),
    ("hopsim.studies",),
    ("hopsim.viz", "hopsim.store", "hopsim.html_report", "hopsim.report_folder"),
    ("hopsim.runs",),
    ("hopsim.scenarios",),
    ("hopsim.report", "hopsim.scenario_sweep", "hopsim.reproduce"),
    (
        "hopsim.cli",
        "hopsim.cli_args",
        "hopsim.cli_gaits",
        "hopsim.cli_sweep",
        "hopsim.cli_reproduce",
        "hopsim.cli_cache",
    ),
)

COMMAND_LINE = "import cost: the command line loads numba, scipy and matplotlib on first use"
SCENARIO_FILES = "import cost: reading the scenario files (`hopsim list`) loads no model or kind"
FIGURES = "import cost: matplotlib loads only when figures are drawn"
VERSION = "the package's version from its root (already imported: it is the root)"
# importer -> {imported module: why the import sits inside a function}
LAZY: dict[str, dict[str, str]] = {
    "hopsim.cli": dict.fromkeys(
        ("hopsim.hybrid.simulate", "hopsim.report", "hopsim.runs"), COMMAND_LINE
    ),
    "hopsim.cli_gaits": dict.fromkeys(
        (
            "hopsim.models",
            "hopsim.store",
            "hopsim.store.atlas",
            "hopsim.analysis",
            "hopsim.analysis.stability",
            "hopsim.analysis.continuation",
            "hopsim.viz.gaits",
        ),
        COMMAND_LINE,
    ),
    "hopsim.cli_reproduce": {"hopsim.reproduce": COMMAND_LINE},
    "hopsim.cli_cache": dict.fromkeys(
        ("hopsim.hybrid", "hopsim.hybrid.kernel_cache"), COMMAND_LINE
    ),
    "hopsim.cli_sweep": dict.fromkeys(
        (
            "hopsim.analysis.sweep",
            "hopsim.processes",
            "hopsim.studies.slip_basin",
            "hopsim.scenario_sweep",
            "hopsim.viz.basin",
        ),
        COMMAND_LINE,
    ),
    "hopsim.scenarios": dict.fromkeys(
        ("hopsim.models", "hopsim.control", "hopsim.runs", "hopsim.studies.starts"), SCENARIO_FILES
    ),
    "hopsim.runs.summary": dict.fromkeys(("hopsim.viz.figures", "hopsim.viz.animate"), FIGURES),
    "hopsim.runs.basin": {"hopsim.viz.basin": FIGURES},
    "hopsim.runs.comparison": {"hopsim.viz.compare": FIGURES},
    "hopsim.runs.aslip_transients": {"hopsim.viz.transients": FIGURES},
    "hopsim.runs.thumper_hzd": {"hopsim.viz": FIGURES, "hopsim.viz.thumper": FIGURES},
    "hopsim.runs.family": {"hopsim.viz.gaits": FIGURES},
    "hopsim.runs.passive_gaits": {"hopsim.viz.passive_gaits": FIGURES},
    "hopsim.hybrid.kernel_cache": {"hopsim": VERSION},
    "hopsim.hybrid.simulate": {
        "hopsim.hybrid.reference": "import cost: scipy.integrate, for the reference backend only"
    },
    "hopsim.store.atlas": {"hopsim": VERSION},
    "hopsim.studies.slip_basin": {
        "hopsim.analysis.sweep": "import cost: pyarrow, for the process that runs the sweep "
        "(its workers import only the task, hopsim.analysis.sweep_task)"
    },
    "hopsim.analysis.stability": {
        "hopsim.analysis.variational": "import cost: scipy.integrate, for exact Jacobians "
        "only (every sweep worker imports hopsim.analysis)"
    },
}


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(ROOT.rglob("*.py"))}


def floor_of(module: str) -> int:
    best, floor = -1, -1
    for k, names in enumerate(FLOORS):
        for name in names:
            if (module == name or module.startswith(name + ".")) and len(name) > best:
                best, floor = len(name), k
    return floor


def _known(name: str) -> str:
    """The module ``name`` is in: ``a.b.f`` (a function of ``a.b``) is ``a.b``."""
    while name not in MODULES:
        name = name.rpartition(".")[0]
    return name


def _parents(name: str, importer: str) -> list[str]:
    """The packages whose ``__init__`` an import of ``name`` runs first."""
    parts = name.split(".")
    out = []
    for k in range(1, len(parts)):
        pkg = ".".join(parts[:k])
        if not (importer == pkg or importer.startswith(pkg + ".")):
            out.append(pkg)
    return out


def _targets(module: str, path: Path, node: ast.Import | ast.ImportFrom) -> list[str]:
    if isinstance(node, ast.Import):
        names = [a.name for a in node.names]
    else:
        if node.level:
            package = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
            base = ".".join(
                [*package[: len(package) - node.level + 1], *filter(None, [node.module])]
            )
        else:
            base = node.module or ""
        names = [f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base for a in node.names]
    return [_known(n) for n in names if n == "hopsim" or n.startswith("hopsim.")]


def _type_checking_nodes(tree: ast.Module) -> set[int]:
    out: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            out.update(id(n) for stmt in node.body for n in ast.walk(stmt))
    return out


def _function_nodes(tree: ast.Module) -> set[int]:
    out: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            out.update(id(n) for n in ast.walk(node) if n is not node)
    return out


def _edges() -> list[tuple[str, str, int, bool]]:
    """(importer, imported, line, inside a function) for every import that runs
    (the packages an import runs first count as imported at the same line)."""
    out = []
    for module, path in MODULES.items():
        tree = ast.parse(path.read_text(), str(path))
        skip, inner = _type_checking_nodes(tree), _function_nodes(tree)
        for node in ast.walk(tree):
            if not isinstance(node, (ast.Import, ast.ImportFrom)) or id(node) in skip:
                continue
            for target in _targets(module, path, node):
                for t in [*_parents(target, module), target]:
                    if t != module:
                        out.append((module, t, node.lineno, id(node) in inner))
    return out


EDGES = _edges()


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_every_module_has_a_floor():
    assert [m for m in MODULES if floor_of(m) < 0] == []


def test_no_import_circles():
    graph: dict[str, set[str]] = defaultdict(set)
    for a, b, _, _ in EDGES:
        graph[a].add(b)
        graph[b]
    where = {(a, b): line for a, b, line, _ in EDGES}
    cycles = _cycles(graph)
    detail = [
        [f"{a}:{where[a, b]} -> {b}" for a in c for b in c if (a, b) in where] for c in cycles
    ]
    assert cycles == [], detail


def test_no_upward_imports():
    up = sorted(f"{a}:{line} -> {b}" for a, b, line, _ in EDGES if floor_of(b) > floor_of(a))
    assert up == []


def _declared(importer: str, imported: str) -> bool:
    """A declared lazy import of ``imported`` or of a module inside it."""
    return any(m == imported or m.startswith(imported + ".") for m in LAZY.get(importer, {}))


def test_function_level_imports_are_declared_lazy():
    hidden = sorted(
        f"{a}:{line} -> {b}" for a, b, line, inner in EDGES if inner and not _declared(a, b)
    )
    assert hidden == [], "move these imports to the top of their file (or declare why in LAZY)"


def test_lazy_declarations_are_used():
    used = {(a, b) for a, b, _, inner in EDGES if inner}
    stale = sorted(f"{a} -> {b}" for a, names in LAZY.items() for b in names if (a, b) not in used)
    assert stale == []


def test_analysis_names_no_concrete_model():
    """Analysis knows only a system and a section (DESIGN): it may name the
    model interface ``models.base``, never a concrete model or the registry;
    model-specific studies live in :mod:`hopsim.studies`."""
    concrete = sorted(
        f"{a}:{line} -> {b}"
        for a, b, line, _ in EDGES
        if a.startswith("hopsim.analysis")
        and b.startswith("hopsim.models")
        and b != "hopsim.models.base"
    )
    assert concrete == []
