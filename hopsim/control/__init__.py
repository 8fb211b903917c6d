"""Controllers and closed loops."""

from .base import Controller
from .closed_loop import ClosedLoop, close_loop
from .energy import EnergyRegulator
from .hyon_emura import HyonEmuraController
from .momentum import EnergyMomentumController
from .raibert import RaibertController

CONTROLLERS: dict[str, type[Controller]] = {
    c.name: c
    for c in (EnergyMomentumController, EnergyRegulator, HyonEmuraController, RaibertController)
}

__all__ = [
    "CONTROLLERS",
    "ClosedLoop",
    "Controller",
    "EnergyMomentumController",
    "EnergyRegulator",
    "HyonEmuraController",
    "RaibertController",
    "close_loop",
]
