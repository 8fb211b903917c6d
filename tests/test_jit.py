"""numba's cache of hopsim's own functions notices edits in the modules they
import (hopsim.jit), and the source closure behind it and behind the kernel
keys (hopsim.sources) finds every module a function can read from."""

from __future__ import annotations

import pkgutil
import re
import subprocess
import sys
from pathlib import Path

import pytest

import hopsim
from hopsim import jit, sources

# A tolerance in one module, read by a cached function in another: the case
# that went stale (START_TOLERANCE in hopsim.hybrid.system, read by the SLIP's
# guards, kept its old value in their numba cache after it changed).
CONSTS = "TOL = {tol!r}\n"
USER = """
from consts import TOL
from hopsim.jit import njit


@njit(cache=True)
def tolerance():
    return TOL
"""
CHILD = """
import sys
from pathlib import Path
import hopsim.jit
hopsim.jit.ROOTS.append(Path(sys.argv[1]).resolve())
sys.path.insert(0, sys.argv[1])
import user
value = user.tolerance()
print(value, sum(user.tolerance.stats.cache_hits.values()))
"""


def _run(folder: Path) -> tuple[float, int]:
    out = subprocess.run(
        [sys.executable, "-c", CHILD, str(folder)],
        capture_output=True,
        text=True,
        check=True,
        timeout=300,
    ).stdout.split()
    return float(out[0]), int(out[1])


def test_an_edit_in_an_imported_module_recompiles_a_cached_function(tmp_path):
    """numba alone stamps a cached function with its own file only; under
    hopsim.jit's locator the stamp covers ``consts.py`` too."""
    (tmp_path / "consts.py").write_text(CONSTS.format(tol=1e-12))
    (tmp_path / "user.py").write_text(USER)
    assert _run(tmp_path) == (1e-12, 0)  # compiled and stored
    assert _run(tmp_path) == (1e-12, 1)  # loaded from the cache
    (tmp_path / "consts.py").write_text(CONSTS.format(tol=1e-9))
    assert _run(tmp_path) == (1e-9, 0)  # the stamp changed: compiled again
    assert _run(tmp_path) == (1e-9, 1)


def test_hopsims_cached_functions_use_the_locator():
    """Every cache-enabled dispatcher of hopsim's modules is stamped with its
    import closure, e.g. the SLIP's guard with hopsim.hybrid.system."""
    from hopsim.models.slip import equations

    locator = equations.guard._cache._impl.locator
    assert isinstance(locator, jit.InTreeLocator | jit.UserProvidedLocator | jit.UserWideLocator)
    assert "hopsim.hybrid.system" in sources.source_files(
        {equations.__name__}, follow_globals=False
    )


def _hopsim_sources() -> list[tuple[str, Path]]:
    root = Path(hopsim.__file__).parent
    found = []
    for info in pkgutil.walk_packages([str(root)], prefix="hopsim."):
        path = sources.module_file(info.name)
        if path is not None and path.suffix == ".py":
            found.append((info.name, path))
    return found


def test_a_module_with_numbas_own_njit_imports_no_followed_module():
    """A module may decorate with numba's ``njit`` directly (the generated
    equations do) only if it reads nothing from another followed module:
    numba's own stamp of its file then covers all it compiles. Every other
    module takes ``njit`` from hopsim.jit, so the locator is in place first."""
    offenders = []
    for name, path in _hopsim_sources():
        text = path.read_text()
        if "from numba import njit" in text and re.search(r"@njit\([^)]*cache=True", text):
            if name == "hopsim.mechanics.generate":  # writes that line into generated files
                continue
            if sources.imported_modules(name, path):
                offenders.append(name)
    assert offenders == []


@pytest.fixture
def package(tmp_path, monkeypatch):
    """A package ``pkg`` on sys.path: two submodules, a name its
    ``__init__`` defines, and a module importing them every way there is."""
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("from .a import A\nSHARED = 1\n")
    (pkg / "a.py").write_text("A = 1\n")
    (pkg / "b.py").write_text("B = 2\n")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "sub" / "c.py").write_text("C = 3\n")
    (pkg / "sub" / "d.py").write_text(
        "import math\n"
        "from .. import b\n"  # a submodule: pkg itself is not needed
        "from ..a import (\n    A,\n)\n"  # a name from a module, over two lines
        "from . import c as see\n"
        "\n\ndef f():\n    import pkg.b as bee  # inside a function\n    return bee\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    return pkg


def test_imports_are_resolved_without_importing(package):
    d = package / "sub" / "d.py"
    assert sources.imported_modules("pkg.sub.d", d) == {"pkg.b", "pkg.a", "pkg.sub.c"}
    assert "pkg" not in sys.modules  # found, not imported
    (package / "sub" / "e.py").write_text("from .. import SHARED\n")  # a name of pkg/__init__
    assert sources.imported_modules("pkg.sub.e", package / "sub" / "e.py") == {"pkg"}
    files = sources.source_files({"pkg.sub.e"})
    assert set(files) == {"pkg.sub.e", "pkg", "pkg.a"}  # and what pkg/__init__ imports


def test_installed_packages_and_the_standard_library_are_not_followed(package):
    assert not sources.followed("math", sources.module_file("math"))
    assert not sources.followed("numpy", sources.module_file("numpy"))
    assert sources.followed("pkg.a", sources.module_file("pkg.a"))
    assert sources.followed("hopsim.params", sources.module_file("hopsim.params"))
