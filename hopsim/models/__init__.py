"""Running models by name."""

from __future__ import annotations

from ..params import ParameterError
from .aslip import ASLIP
from .base import Model
from .es_slip import ESSLIP
from .hopper1d import Hopper1D
from .monopod import Monopod
from .slip import SLIP, BodySLIP, PitchingSLIP
from .thumper import Thumper

MODELS: dict[str, type[Model]] = {
    m.name: m for m in (SLIP, PitchingSLIP, BodySLIP, Hopper1D, Monopod, ASLIP, ESSLIP, Thumper)
}


def register(cls: type[Model]) -> type[Model]:
    """Add a model class defined outside hopsim (e.g. one generated from its
    Lagrangian, docs/USER_MODELS.md) to :data:`MODELS`, so that scenarios and
    the report find it by name; usable as a class decorator. A name taken by
    another class raises (the same class imported again replaces itself)."""
    known = MODELS.get(cls.name)
    same = known is not None and (known.__module__, known.__qualname__) == (
        cls.__module__,
        cls.__qualname__,
    )
    if known is not None and not same:
        raise ParameterError(
            f"model name {cls.name!r} is taken by {known.__module__}.{known.__qualname__}; "
            "give the new model another name"
        )
    MODELS[cls.name] = cls
    return cls


def get_model(name: str) -> type[Model]:
    try:
        return MODELS[name]
    except KeyError:
        raise ParameterError(f"unknown model {name!r}; known: {', '.join(MODELS)}") from None


__all__ = [
    "ASLIP",
    "MODELS",
    "SLIP",
    "BodySLIP",
    "Model",
    "PitchingSLIP",
    "get_model",
    "register",
]
