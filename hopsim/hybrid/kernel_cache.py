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
module the template and the bound functions reach through their globals
(hopsim's and the user's, not those of the standard library or of installed
packages), and the Python, numba, NumPy and hopsim versions. An edit anywhere
in that set gives a new module.

The folder is ``$HOPSIM_CACHE_DIR``, by default ``$XDG_CACHE_HOME/hopsim/kernels``
(``~/.cache/hopsim/kernels``). Files are written to a temporary name and moved
into place with :func:`os.replace`, with a fixed modification time (numba's
index checks the source's time and size; a content-addressed file never
changes), so processes filling the same entry at once all succeed. A folder
that cannot be created or written gives one warning and modules compiled in
memory, never an error.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.util
import itertools
import os
import sys
import sysconfig
import tempfile
import types
import warnings
from collections.abc import Callable, Mapping
from pathlib import Path

import numba
import numpy as np

ENV_VAR = "HOPSIM_CACHE_DIR"
MODULE_PREFIX = "hopsim_kernel_"
BEGIN, END = "# --- bindings", "# --- end of bindings"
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


_INSTALLED = tuple(
    str(Path(sysconfig.get_paths()[k]).resolve()) for k in ("stdlib", "purelib", "platlib")
)


def _followed(name: str | None) -> bool:
    """Whether the key follows module ``name``: hopsim's modules and the
    user's (not the standard library's nor installed packages', whose
    versions stand for them), never packages (an ``__init__`` would pull in
    everything)."""
    module = sys.modules.get(name) if name else None
    path = getattr(module, "__file__", None)
    if path is None or hasattr(module, "__path__") or name.startswith(MODULE_PREFIX):
        return False
    if name.startswith("hopsim."):
        return True
    return not str(Path(path).resolve()).startswith(_INSTALLED)


def _referenced_modules(module: types.ModuleType) -> set[str]:
    """Names of the followed modules ``module``'s globals come from: modules,
    and the modules that define its functions, dispatchers and classes (a
    number imported alone carries no module; hopsim's modules import
    functions along with their constants)."""
    found = set()
    for value in vars(module).values():
        if isinstance(value, types.ModuleType):
            name = value.__name__
        else:
            name = getattr(getattr(value, "py_func", value), "__module__", None)
        if isinstance(name, str) and _followed(name):
            found.add(name)
    return found


def source_files(module_names: set[str]) -> dict[str, Path]:
    """Module name → source file of ``module_names`` and of every hopsim or
    user module they reach through their globals (the set a kernel's key
    must cover)."""
    files: dict[str, Path] = {}
    todo = sorted(module_names)
    while todo:
        name = todo.pop()
        module = sys.modules.get(name)
        if name in files or module is None:
            continue
        path = getattr(module, "__file__", None)
        if path is None:
            raise ValueError(f"module {name!r} has no source file to key a cached kernel on")
        files[name] = Path(path)
        todo.extend(sorted(_referenced_modules(module) - set(files)))
    return files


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
        return ("array", value.dtype.name, tuple(value.tolist()))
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
    header = f"# hopsim kernel {key}\n"
    path = folder / f"{name}.py"
    _write_once(path, header + text)
    return _import_file(name, path)
