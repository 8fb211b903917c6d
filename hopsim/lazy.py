"""Names of a package imported on first use (PEP 562).

A package ``__init__`` that re-exports names from heavy submodules (numba,
scipy) makes every importer pay for all of them: a sweep worker importing
:mod:`hopsim.analysis.sweep` would load scipy.optimize and scipy.integrate
through :mod:`hopsim.analysis`. :func:`exports` gives the package a module
``__getattr__`` that imports a name's submodule when the name is first asked
for, and a ``__dir__`` that lists them.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterable, Mapping
from importlib import import_module
from typing import Any


def exports(
    package: str, lazy: Mapping[str, Iterable[str]]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``(__getattr__, __dir__)`` for ``package`` exporting, from each
    submodule of ``lazy`` (relative name, e.g. ``".fixed_points"``), its
    names. A name of a submodule itself must not be listed: once imported,
    the submodule would shadow it as the package's attribute."""
    where = {name: module for module, names in lazy.items() for name in names}

    def __getattr__(name: str) -> Any:
        if name not in where:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(import_module(where[name], package), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted({*vars(sys.modules[package]), *where})

    return __getattr__, __dir__
