"""hopsim: simulation, analysis and control of running models.

The names below are imported on first use, so that the command line starts
(``hopsim list``, ``--help``) without loading numba, scipy and the models.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .lazy import exports
from .params import ParameterError

if TYPE_CHECKING:
    from .hybrid import Outcome, Status, Trajectory, simulate
    from .models import MODELS, SLIP, BodySLIP, PitchingSLIP, get_model

__version__ = "0.1.0"
__getattr__, __dir__ = exports(
    __name__,
    {
        ".hybrid": ("Outcome", "Status", "Trajectory", "simulate"),
        ".models": ("MODELS", "SLIP", "BodySLIP", "PitchingSLIP", "get_model"),
    },
)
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
