"""Controllers and closed loops."""

from .base import Controller
from .closed_loop import ClosedLoop, close_loop
from .energy import EnergyRegulator
from .momentum import EnergyMomentumController

CONTROLLERS: dict[str, type[Controller]] = {
    c.name: c for c in (EnergyMomentumController, EnergyRegulator)
}

__all__ = [
    "CONTROLLERS",
    "ClosedLoop",
    "Controller",
    "EnergyMomentumController",
    "EnergyRegulator",
    "close_loop",
]
