"""The source files a compiled function depends on.

numba bakes the globals a function reads (constants, callees) into its
compiled code, and its on-disk cache checks only the function's own file. A
cache that outlives an edit must therefore key on every source file the code
can reach: the module, the modules it imports (a number imported alone, such
as a tolerance, is found only this way) and the modules its globals come from
(a function handed over at run time), recursively. Followed are hopsim's
modules and the user's; the standard library and installed packages are
covered by their versions instead. Only the standard library is imported here,
so that :mod:`hopsim.jit` can use it before numba compiles anything.
"""

from __future__ import annotations

import functools
import importlib.machinery
import re
import sys
import sysconfig
import types
from pathlib import Path

GENERATED_PREFIX = "hopsim_kernel_"  # modules rendered by :mod:`.hybrid.kernel_cache`

_INSTALLED = tuple(
    str(Path(sysconfig.get_paths()[k]).resolve()) for k in ("stdlib", "purelib", "platlib")
)

# ``from X import a, b`` (also parenthesised over lines) and ``import a.b as c, d``,
# at any indentation (imports inside functions and TYPE_CHECKING blocks count too)
_IMPORT = re.compile(
    r"^[ \t]*(?:from[ \t]+([.\w]+)[ \t]+import[ \t]+(\([^)]*\)|[^\n#;]*)|import[ \t]+([^\n#;]*))",
    re.MULTILINE,
)


def module_file(name: str) -> Path | None:
    """The file module ``name`` is (or would be) imported from, found without
    importing anything; None for a name that is no module with a file."""
    module = sys.modules.get(name)
    if module is not None:
        path = getattr(module, "__file__", None)
        return Path(path) if path else None
    parent, _, last = name.rpartition(".")
    if parent:
        parent_file = module_file(parent)
        if parent_file is None or parent_file.name != "__init__.py":
            return None  # ``from module import name``: a name, not a submodule
        return _find(last, str(parent_file.parent))
    return _find.__wrapped__(last, None)  # sys.path changes: not memoised


@functools.cache
def _find(name: str, folder: str | None) -> Path | None:
    """The file of module ``name`` in the package folder ``folder`` (None:
    a top-level module on ``sys.path``), without importing it."""
    try:
        spec = importlib.machinery.PathFinder.find_spec(name, None if folder is None else [folder])
    except (ImportError, ValueError):
        return None
    if spec is None or not spec.has_location or not spec.origin:
        return None
    return Path(spec.origin)


def followed(name: str, path: Path | None) -> bool:
    """Whether a key follows module ``name`` at ``path``: a Python source file
    of hopsim or of the user (not the standard library's, nor an installed
    package's, whose versions stand for them), and not a generated kernel
    module (whose name carries its own key)."""
    if path is None or path.suffix != ".py" or name.startswith(GENERATED_PREFIX):
        return False
    if name == "hopsim" or name.startswith("hopsim."):
        return True
    return not str(path.resolve()).startswith(_INSTALLED)


@functools.cache
def _imports_in(
    path: Path, package: str, stamp: tuple[int, int]
) -> tuple[tuple[str, tuple[str, ...]], ...]:
    """The imports in the source at ``path`` (``stamp``: its mtime and size, so
    an edited file is read again) as (module, names): ``from X import a, b``
    gives (X, (a, b)), ``import a.b`` gives (a.b, ())."""
    text = path.read_text(encoding="utf-8", errors="replace")
    found = []
    for base, names, plain in _IMPORT.findall(text):
        if plain:
            found += [(n.split()[0], ()) for n in plain.split(",") if n.split()]
            continue
        level = len(base) - len(base.lstrip("."))
        if level:
            anchor = package.rsplit(".", level - 1)[0] if level > 1 else package
            base = f"{anchor}.{base[level:]}" if base[level:] else anchor
        words = (n.split() for n in names.strip("()").replace("\n", " ").split(","))
        found.append((base, tuple(w[0] for w in words if w and w[0] != "*")))
    return tuple(found)


def imported_modules(name: str, path: Path) -> set[str]:
    """The followed modules the source of module ``name`` (at ``path``)
    imports. ``from X import a, b`` reaches X.a and X.b where they are
    submodules, and X itself only for a name that is not (a package's
    ``__init__`` is followed only when a name comes from it)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    stat = path.stat()
    found = set()
    for base, names in _imports_in(path, package, (stat.st_mtime_ns, stat.st_size)):
        submodules = {f"{base}.{n}" for n in names if module_file(f"{base}.{n}") is not None}
        found |= submodules
        if len(submodules) < len(names) or not names:
            found.add(base)
    return {m for m in found if m != name and followed(m, module_file(m))}


def referenced_modules(module: types.ModuleType) -> set[str]:
    """Names of the followed modules ``module``'s globals come from: modules,
    and the modules that define its functions, dispatchers and classes."""
    found = set()
    for value in vars(module).values():
        if isinstance(value, types.ModuleType):
            name = value.__name__
        else:
            name = getattr(getattr(value, "py_func", value), "__module__", None)
        if isinstance(name, str) and followed(name, module_file(name)):
            found.add(name)
    return found


def source_files(module_names: set[str], follow_globals: bool = True) -> dict[str, Path]:
    """Module name → source file of ``module_names`` and of every followed
    module they reach through their imports and (``follow_globals``) their
    globals: the set a cached kernel's key must cover. Without the globals
    the set depends on the files alone, not on what is imported so far."""
    files: dict[str, Path] = {}
    todo = sorted(module_names)
    while todo:
        name = todo.pop()
        if name in files:
            continue
        path = module_file(name)
        if path is None:
            raise ValueError(f"module {name!r} has no source file to key a cached kernel on")
        files[name] = path
        reached = imported_modules(name, path)
        module = sys.modules.get(name) if follow_globals else None
        if module is not None:
            reached |= referenced_modules(module)
        todo.extend(sorted(reached - set(files)))
    return files
