"""hopsim: simulation, analysis and control of running models."""

from .hybrid import Outcome, Status, Trajectory, simulate
from .models import MODELS, SLIP, BodySLIP, PitchingSLIP, get_model
from .params import ParameterError

__version__ = "0.1.0"
__all__ = [
    "MODELS",
    "SLIP",
    "BodySLIP",
    "Outcome",
    "ParameterError",
    "PitchingSLIP",
    "Status",
    "Trajectory",
    "get_model",
    "simulate",
]
