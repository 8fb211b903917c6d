"""numba's ``njit`` for hopsim's own modules, with a cache that notices edits
in the modules a function imports.

numba's on-disk cache of a ``cache=True`` function is valid while the
function's own file is unchanged (its "source stamp" is that file's hash).
The constants and callees the function reads from other modules are compiled
into it, so an edit there is not noticed: a tolerance changed in
:mod:`hopsim.hybrid.system` kept its old value in the cached guards of every
model that imports it, until their own files changed. Importing this module
puts a locator in front of numba's own ones that claims the files under
:data:`ROOTS` (hopsim's package folder) and stamps each with the hash of every
source file its module imports, directly or not (:func:`hopsim.sources.source_files`). The
cache files stay where numba puts them (``__pycache__`` beside the module, or
numba's user-wide folder, or ``$NUMBA_CACHE_DIR``); an edit in any module of
the set makes numba compile again and overwrite them.

hopsim's modules import ``njit`` from here (so the locator is in place before
their functions are decorated); it is numba's own decorator.
"""

from __future__ import annotations

import functools
import hashlib
from pathlib import Path

from numba import njit
from numba.core import caching

from .sources import source_files

__all__ = ["ROOTS", "njit", "source_stamp"]

ROOTS: list[Path] = [Path(__file__).resolve().parent]  # folders whose files are claimed


def _claimed(py_file: str) -> bool:
    path = Path(py_file).resolve()
    return any(path.is_relative_to(root) for root in ROOTS)


@functools.cache
def source_stamp(module_name: str) -> str:
    """sha256 (hex) over the source of ``module_name`` and of every module it
    imports, by module name (once per module and process: numba reads a
    function's stamp when it is decorated, while its module is still being
    imported, so the set is found from the files alone)."""
    h = hashlib.sha256()
    for name, path in sorted(source_files({module_name}, follow_globals=False).items()):
        h.update(f"\0{name}\0".encode())
        h.update(path.read_bytes())
    return h.hexdigest()


class _ClosureStamp:
    """A numba locator whose source stamp covers the module's imports: mixed
    in front of one of numba's file-backed locators, for claimed files only."""

    def __init__(self, py_func, py_file):
        super().__init__(py_func, py_file)
        self._module_name = py_func.__module__

    def get_source_stamp(self):
        return (super().get_source_stamp(), source_stamp(self._module_name))

    @classmethod
    def from_function(cls, py_func, py_file):
        if not _claimed(py_file):
            return None
        return super().from_function(py_func, py_file)


class UserProvidedLocator(_ClosureStamp, caching.UserProvidedCacheLocator):
    """``$NUMBA_CACHE_DIR``, when set."""


class InTreeLocator(_ClosureStamp, caching.InTreeCacheLocator):
    """``__pycache__`` beside the module, when writable."""


class UserWideLocator(_ClosureStamp, caching.UserWideCacheLocator):
    """numba's user-wide cache folder (a read-only installation)."""


_LOCATORS = [UserProvidedLocator, InTreeLocator, UserWideLocator]  # numba's order
if not any(issubclass(c, _ClosureStamp) for c in caching.CacheImpl._locator_classes):
    caching.CacheImpl._locator_classes[:0] = _LOCATORS
