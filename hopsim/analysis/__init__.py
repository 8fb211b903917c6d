"""Poincaré sections, return maps, fixed points and their stability."""

from ..hybrid.sections import Section
from .fixed_points import FixedPoint, find_fixed_point
from .return_map import MapResult, ReturnMap
from .stability import Stability, jacobian, stability

__all__ = ["FixedPoint", "MapResult", "ReturnMap", "Section", "Stability", "find_fixed_point",
           "jacobian", "stability"]  # fmt: skip
