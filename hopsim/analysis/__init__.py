"""Poincaré sections, return maps, fixed points and their stability."""

from ..hybrid.sections import Section
from .fixed_points import FixedPoint, find_fixed_point
from .return_map import MapBatch, MapResult, ReturnMap
from .stability import Stability, input_jacobians, jacobian, multipliers, stability
from .variational import exact_input_jacobian, exact_jacobian, stride_sensitivity

__all__ = [
    "FixedPoint",
    "MapBatch",
    "MapResult",
    "ReturnMap",
    "Section",
    "Stability",
    "exact_input_jacobian",
    "exact_jacobian",
    "find_fixed_point",
    "input_jacobians",
    "jacobian",
    "multipliers",
    "stability",
    "stride_sensitivity",
]
