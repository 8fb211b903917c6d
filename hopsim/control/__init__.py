"""Controllers and closed loops."""

from .base import Controller
from .closed_loop import ClosedLoop, close_loop
from .momentum import EnergyMomentumController

CONTROLLERS: dict[str, type[Controller]] = {EnergyMomentumController.name: EnergyMomentumController}

__all__ = ["CONTROLLERS", "ClosedLoop", "Controller", "EnergyMomentumController", "close_loop"]
