"""Controllers and closed loops."""

from .base import Controller
from .closed_loop import ClosedLoop, close_loop
from .energy import EnergyRegulator
from .event_lqr import EventLQRController
from .hyon_emura import HyonEmuraController
from .momentum import EnergyMomentumController
from .raibert import RaibertController
from .rtm import RigidTargetModel
from .slip_embedding import SLIPEmbedding

CONTROLLERS: dict[str, type[Controller]] = {
    c.name: c
    for c in (
        EnergyMomentumController,
        EnergyRegulator,
        EventLQRController,
        HyonEmuraController,
        RaibertController,
        RigidTargetModel,
        SLIPEmbedding,
    )
}

__all__ = [
    "CONTROLLERS",
    "ClosedLoop",
    "Controller",
    "EnergyMomentumController",
    "EnergyRegulator",
    "EventLQRController",
    "HyonEmuraController",
    "RaibertController",
    "SLIPEmbedding",
    "close_loop",
]
