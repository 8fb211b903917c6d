"""Generated kernel modules, content-addressed, compiled once per machine.

numba cannot cache a closure across processes (the dispatchers in its cells
pickle with a new uuid in every process), so compiled loops are not closures:
a *template* (a module of ``@njit`` functions whose callees are free global
names, e.g. :mod:`.kernel_template`) is rendered with an import block that binds
those names to module-level functions and constants, written to the cache
folder and imported. numba resolves globals at compile time and keeps them out
of its cache key, so ``cache=True`` on the rendered functions hits in every
later process.

numba does not notice edits in callees from other files, so the module's name
carries its own key: a sha256 over the rendered text, the source of every
module the template and the bound functions reach through their imports and
globals (hopsim's and the user's, not those of the standard library or of
installed packages; :func:`hopsim.sources.source_files`), and the Python,
numba, NumPy and hopsim versions. An edit anywhere in that set gives a new
module. (hopsim's own ``cache=True`` functions, which a kernel calls, are keyed
on the same set: :mod:`hopsim.jit`.)

The folder is ``$HOPSIM_CACHE_DIR``, by default ``$XDG_CACHE_HOME/hopsim/kernels``
(``~/.cache/hopsim/kernels``). Files are written to a temporary name and moved
into place with :func:`os.replace`, with a fixed modification time (numba's
index checks the source's time and size; a content-addressed file never
changes), so processes filling the same entry at once all succeed. A folder
that cannot be created or written gives one warning and modules compiled in
memory, never an error.

Each generated module's header records what its key covers (the versions and
every source file's sha256, by module name), so :func:`entries` tells which
kernels this installation no longer produces (an edited or removed source,
other versions) and :func:`prune` removes them with numba's files beside them
(``hopsim cache info``, ``hopsim cache prune``).
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib.util
import itertools
import os
import sys
import tempfile
import time
import types
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np

from ..sources import GENERATED_PREFIX, source_files

ENV_VAR = "HOPSIM_CACHE_DIR"
MODULE_PREFIX = GENERATED_PREFIX
BEGIN, END = "# --- bindings", "# --- end of bindings"
VERSIONS, SOURCE = "# built by: ", "# source: "  # header lines of a generated module
_MTIME = 1_000_000_000  # the fixed modification time of every generated file


class KernelCacheWarning(UserWarning):
    """The kernel cache folder is unusable: kernels compile in memory."""


def default_folder() -> Path:
    """``$HOPSIM_CACHE_DIR``, else the per-user cache folder."""
    if os.environ.get(ENV_VAR):
        return Path(os.environ[ENV_VAR]).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "hopsim" / "kernels"


@functools.cache
def _usable(folder: Path) -> bool:
    """Whether ``folder`` exists (or can be made) and takes files; warns once
    per folder when not."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=folder, prefix=".probe-")
        os.close(fd)
        os.unlink(probe)
        return True
    except OSError as err:
        warnings.warn(
            f"kernel cache folder {folder} is not usable ({err.strerror or err}); compiling "
            f"kernels in memory (set {ENV_VAR} to a writable folder to keep them)",
            KernelCacheWarning,
            stacklevel=4,
        )
        return False


def cache_folder() -> Path | None:
    """The folder generated modules go to, or None (compile in memory)."""
    folder = default_folder()
    return folder if _usable(folder) else None


# --------------------------------------------------------------------------- the key


def read_source(path: Path) -> bytes:
    """The bytes of a bound source file (what the key hashes)."""
    return path.read_bytes()


def versions() -> str:
    """The interpreter and library versions a key covers."""
    from .. import __version__

    py = ".".join(map(str, sys.version_info[:3]))
    return f"python {py}, numba {numba.__version__}, numpy {np.__version__}, hopsim {__version__}"


def key_of(text: str, modules: set[str]) -> str:
    """sha256 (hex) of a rendered module ``text`` and the sources it binds."""
    h = hashlib.sha256()
    h.update(versions().encode())
    h.update(text.encode())
    for name, path in sorted(source_files(modules).items()):
        h.update(f"\0{name}\0".encode())
        h.update(read_source(path))
    return h.hexdigest()


def _record(modules: set[str]) -> str:
    """Header lines of a generated module naming what its key covers: the
    versions and the sha256 of every source file, by module name (not path:
    the same key must give the same file wherever the sources live), so that
    :func:`entries` can tell later whether this installation still produces
    the kernel."""
    lines = [f"{VERSIONS}{versions()}"]
    for name, path in sorted(source_files(modules).items()):
        lines.append(f"{SOURCE}{hashlib.sha256(read_source(path)).hexdigest()} {name}")
    return "".join(f"{line}\n" for line in lines)


# --------------------------------------------------------------------------- rendering


def _literal(value) -> str:
    """Python source for a bound constant (numbers, bools, tuples, 1-D arrays;
    ``inf`` and ``nan`` are names the rendered module defines)."""
    if isinstance(value, np.ndarray):
        return f"np.array({value.tolist()!r}, dtype={value.dtype.name!r})"
    return repr(value)


def _import_line(name: str, fn: Callable) -> str:
    py = getattr(fn, "py_func", fn)
    module, attr = py.__module__, py.__qualname__
    if getattr(sys.modules.get(module), attr, None) is not fn:
        raise ValueError(
            f"{name}: {module}.{attr} is not importable; functions bound into a compiled "
            "kernel must be module-level @njit functions"
        )
    return f"from {module} import {attr} as {name}"


def render(template: types.ModuleType, bindings: Mapping[str, object], cache: bool) -> str:
    """``template``'s source with its binding block replaced by ``bindings``
    (callables become imports, everything else a literal) and ``CACHE``."""
    source = Path(template.__file__).read_text()
    head, rest = source.split(BEGIN, 1)
    _, body = rest.split(END, 1)
    lines = [f"{BEGIN} (generated from {template.__name__}; do not edit)"]
    lines += [_import_line(k, v) for k, v in bindings.items() if callable(v)]
    lines.append("inf, nan = float('inf'), float('nan')")
    lines += [f"{k} = {_literal(v)}" for k, v in bindings.items() if not callable(v)]
    lines.append(f"CACHE = {cache!r}")
    return head + "\n".join(lines) + "\n" + END + body


def _bound_modules(template: types.ModuleType, bindings: Mapping[str, object]) -> set[str]:
    names = {template.__name__}
    for v in bindings.values():
        if callable(v):
            module = getattr(v, "py_func", v).__module__
            if not module.startswith(MODULE_PREFIX):  # generated: its key is in its name
                names.add(module)
    return names


# --------------------------------------------------------------------------- loading


def _write_once(path: Path, text: str) -> None:
    """Write ``path`` atomically unless it already holds ``text``."""
    try:
        if path.read_text() == text:
            return
    except OSError:
        pass
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}-", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.utime(tmp, (_MTIME, _MTIME))
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def _import_file(name: str, path: Path) -> types.ModuleType:
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def _exec_in_memory(name: str, text: str) -> types.ModuleType:
    module = types.ModuleType(name)
    sys.modules[name] = module
    exec(compile(text, f"<{name}>", "exec"), module.__dict__)
    return module


def _hashable(value) -> object:
    if isinstance(value, np.ndarray):
        return ("array", value.dtype.str, tuple(value.tolist()))
    return value


_LOADED: dict[tuple, types.ModuleType] = {}  # this process's modules by binding
_IN_MEMORY = itertools.count()  # names of the modules compiled in memory


def load(template: types.ModuleType, bindings: Mapping[str, object]) -> types.ModuleType:
    """The module of ``template`` bound to ``bindings`` (name → module-level
    function or constant), from the cache folder when it is usable; one
    module per binding and process."""
    frozen = (template.__name__, *((k, _hashable(v)) for k, v in bindings.items()))
    if frozen not in _LOADED:
        _LOADED[frozen] = _generate(template, bindings)
    return _LOADED[frozen]


def _on_disk(bindings: Mapping[str, object]) -> bool:
    """Whether every bound function comes from a source file (not from a
    notebook, nor from a module generated in memory)."""
    return all(
        getattr(sys.modules[getattr(v, "py_func", v).__module__], "__file__", None) is not None
        for v in bindings.values()
        if callable(v)
    )


def _generate(template: types.ModuleType, bindings: Mapping[str, object]) -> types.ModuleType:
    folder = cache_folder() if _on_disk(bindings) else None
    text = render(template, bindings, cache=folder is not None)
    if folder is None:  # nothing to key on across processes
        return _exec_in_memory(f"{MODULE_PREFIX}in_memory_{next(_IN_MEMORY)}", text)
    modules = _bound_modules(template, bindings)
    key = key_of(text, modules)
    name = f"{MODULE_PREFIX}{key[:32]}"
    if name in sys.modules:
        return sys.modules[name]
    header = f"# hopsim kernel {key}\n{_record(modules)}"
    path = folder / f"{name}.py"
    _write_once(path, header + text)
    return _import_file(name, path)


# --------------------------------------------------------------------------- pruning

CURRENT, STALE, UNKNOWN = "current", "stale", "unknown"
_TMP_AGE = 3600.0  # s: a temporary file this old belongs to no write in progress


@dataclass(frozen=True)
class Entry:
    """A generated module in the cache folder: its files (the module, its
    bytecode, numba's index and compiled code), their size, and whether this
    installation still produces it: ``CURRENT``; ``STALE`` (a source file it
    was built from changed or is gone, other versions or an older hopsim that
    recorded no sources built it); ``UNKNOWN`` (a user module it binds is not
    importable here, so it cannot tell)."""

    name: str
    files: tuple[Path, ...]
    bytes: int
    state: str
    reason: str


def _source_now(module: str) -> Path | None:
    """The file ``module`` would be imported from now, or None."""
    try:
        spec = importlib.util.find_spec(module)
    except (ImportError, ValueError):
        return None
    origin = getattr(spec, "origin", None)
    return Path(origin) if origin and os.path.isfile(origin) else None


def _state(path: Path) -> tuple[str, str]:
    """(state, reason) of the generated module at ``path``, from its header."""
    header = []
    with path.open(encoding="utf-8", errors="replace") as f:
        for line in f:
            if not line.startswith("#"):
                break
            header.append(line.rstrip("\n"))
    built = [h.removeprefix(VERSIONS) for h in header if h.startswith(VERSIONS)]
    if not built:
        return STALE, "written by an older hopsim (no record of its sources)"
    if built[0] != versions():
        return STALE, f"built by {built[0]}"
    for line in header:
        if not line.startswith(SOURCE):
            continue
        digest, module = line.removeprefix(SOURCE).split(" ", 1)
        source = _source_now(module)
        if source is None:
            if module.startswith("hopsim."):
                return STALE, f"{module} is gone"
            return UNKNOWN, f"{module} is not importable here"
        if hashlib.sha256(read_source(source)).hexdigest() != digest:
            return STALE, f"{module} changed"
    return CURRENT, "every source file as built"


def _size(files: tuple[Path, ...]) -> int:
    total = 0
    for f in files:
        with contextlib.suppress(OSError):
            total += f.stat().st_size
    return total


def entries(folder: Path | None = None) -> list[Entry]:
    """The generated modules in ``folder`` (default :func:`default_folder`),
    by name, with files numba left for modules that are gone (``STALE``) and
    temporary files of writes that never finished."""
    folder = default_folder() if folder is None else Path(folder)
    if not folder.is_dir():
        return []
    cached: dict[str, list[Path]] = {}
    for f in (folder / "__pycache__").glob(f"{MODULE_PREFIX}*"):
        cached.setdefault(f.name.split(".", 1)[0], []).append(f)
    out = []
    for path in sorted(folder.glob(f"{MODULE_PREFIX}*.py")):
        files = (path, *sorted(cached.pop(path.stem, [])))
        out.append(Entry(path.stem, files, _size(files), *_state(path)))
    for name, files in sorted(cached.items()):
        out.append(Entry(name, tuple(sorted(files)), _size(tuple(files)), STALE, "module gone"))
    old = time.time() - _TMP_AGE
    for tmp in sorted(folder.glob(f".{MODULE_PREFIX}*.tmp")):
        with contextlib.suppress(OSError):
            if tmp.stat().st_mtime < old:
                out.append(Entry(tmp.name, (tmp,), _size((tmp,)), STALE, "unfinished write"))
    return out


def prune(folder: Path | None = None, everything: bool = False) -> list[Entry]:
    """Remove the ``STALE`` entries of ``folder`` (all of them with
    ``everything``) and return them. A process that still uses a removed
    module compiles it again."""
    removed = [e for e in entries(folder) if everything or e.state == STALE]
    for entry in removed:
        for f in sorted(entry.files, key=lambda f: f.suffix == ".py"):  # the module last
            with contextlib.suppress(FileNotFoundError):
                f.unlink()
    return removed
