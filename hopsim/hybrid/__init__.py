"""The hybrid engine: declare phases, guards and resets; simulate them."""

from .outcomes import Outcome, Status
from .simulate import BACKENDS, simulate
from .system import Guard, HybridSystem, Phase
from .trajectory import Event, Trajectory

__all__ = [
    "BACKENDS",
    "Event",
    "Guard",
    "HybridSystem",
    "Outcome",
    "Phase",
    "Status",
    "Trajectory",
    "simulate",
]
