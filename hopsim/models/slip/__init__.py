"""The SLIP family of Stivala (2023) §4: SLIP, pitching-SLIP and body-SLIP.

:mod:`.equations` holds the shared state, dynamics, guards and resets,
:mod:`.derivatives` their exact first derivatives, :mod:`.model` the three
models.
"""

from .equations import (
    AL,
    DAL,
    DR,
    DXC,
    DZC,
    STATE_NAMES,
    XC,
    ZC,
    R,
    energy,
    foot_momentum,
)
from .model import SLIP, BodySLIP, PitchingSLIP, touchdown_loss

__all__ = [
    "AL",
    "DAL",
    "DR",
    "DXC",
    "DZC",
    "SLIP",
    "STATE_NAMES",
    "XC",
    "ZC",
    "BodySLIP",
    "PitchingSLIP",
    "R",
    "energy",
    "foot_momentum",
    "touchdown_loss",
]
