"""Running models by name.

The models other than the SLIP family are imported on first use
(:mod:`hopsim.lazy`): a process that runs one model, e.g. a basin-sweep worker
on the SLIP, does not load the others' modules (Thumper's generated equations,
the ASLIP's, ...). :data:`MODELS` imports them all when first asked for.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ..lazy import exports
from ..params import ParameterError
from .base import Model
from .slip import SLIP, BodySLIP, PitchingSLIP

if TYPE_CHECKING:
    from .aslip import ASLIP
    from .es_slip import ESSLIP
    from .hopper1d import Hopper1D
    from .monopod import Monopod
    from .thumper import Thumper

    MODELS: dict[str, type[Model]]

_LAZY = {
    ".hopper1d": ("Hopper1D",),
    ".monopod": ("Monopod",),
    ".aslip": ("ASLIP",),
    ".es_slip": ("ESSLIP",),
    ".thumper": ("Thumper",),
}
_lazy_getattr, __dir__ = exports(__name__, _LAZY)
_ORDER = ("SLIP", "PitchingSLIP", "BodySLIP", "Hopper1D", "Monopod", "ASLIP", "ESSLIP", "Thumper")


def _models() -> dict[str, type[Model]]:
    """Every model by its name, in the order of :data:`_ORDER` (imported now)."""
    if "MODELS" not in globals():
        found = (globals().get(c) or _lazy_getattr(c) for c in _ORDER)
        globals()["MODELS"] = {m.name: m for m in found}
    return globals()["MODELS"]


def __getattr__(name: str) -> Any:
    return _models() if name == "MODELS" else _lazy_getattr(name)


def register(cls: type[Model]) -> type[Model]:
    """Add a model class defined outside hopsim (e.g. one generated from its
    Lagrangian, docs/USER_MODELS.md) to :data:`MODELS`, so that scenarios and
    the report find it by name; usable as a class decorator. A name taken by
    another class raises (the same class imported again replaces itself)."""
    models = _models()
    known = models.get(cls.name)
    same = known is not None and (known.__module__, known.__qualname__) == (
        cls.__module__,
        cls.__qualname__,
    )
    if known is not None and not same:
        raise ParameterError(
            f"model name {cls.name!r} is taken by {known.__module__}.{known.__qualname__}; "
            "give the new model another name"
        )
    models[cls.name] = cls
    return cls


def get_model(name: str) -> type[Model]:
    models = _models()
    try:
        return models[name]
    except KeyError:
        raise ParameterError(f"unknown model {name!r}; known: {', '.join(models)}") from None


__all__ = [
    "ASLIP",
    "ESSLIP",
    "MODELS",
    "SLIP",
    "BodySLIP",
    "Hopper1D",
    "Model",
    "Monopod",
    "PitchingSLIP",
    "Thumper",
    "get_model",
    "register",
]
