"""hopsim: simulation, analysis and control of running models.

The names below are imported on first use, so that the command line starts
(``hopsim list``, ``--help``) without loading numba, scipy and the models.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

from .params import ParameterError

if TYPE_CHECKING:
    from .hybrid import Outcome, Status, Trajectory, simulate
    from .models import MODELS, SLIP, BodySLIP, PitchingSLIP, get_model

__version__ = "0.1.0"
_LAZY = {
    **dict.fromkeys(("Outcome", "Status", "Trajectory", "simulate"), ".hybrid"),
    **dict.fromkeys(("MODELS", "SLIP", "BodySLIP", "PitchingSLIP", "get_model"), ".models"),
}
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


def __getattr__(name: str) -> Any:
    """``hopsim.simulate`` and the others of :data:`_LAZY`, imported when first asked for."""
    if name not in _LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(import_module(_LAZY[name], __name__), name)
    globals()[name] = value
    return value
