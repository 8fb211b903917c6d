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


def get_model(name: str) -> type[Model]:
    try:
        return MODELS[name]
    except KeyError:
        raise ParameterError(f"unknown model {name!r}; known: {', '.join(MODELS)}") from None


__all__ = ["ASLIP", "MODELS", "SLIP", "BodySLIP", "Model", "PitchingSLIP", "get_model"]
