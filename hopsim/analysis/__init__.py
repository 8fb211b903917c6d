"""Poincaré sections, return maps, fixed points and their stability.

The fixed-point search (scipy.optimize) and the variational equations
(scipy.integrate) are imported when first asked for (:mod:`hopsim.lazy`), so
that importing a submodule, e.g. :mod:`.sweep` in every sweep worker, does
not load scipy.
"""

from typing import TYPE_CHECKING

from ..hybrid.sections import Section
from ..lazy import exports
from .return_map import MapBatch, MapResult, ReturnMap
from .stability import Stability, input_jacobians, jacobian, multipliers, stability

if TYPE_CHECKING:
    from .fixed_points import FixedPoint, find_fixed_point
    from .variational import exact_input_jacobian, exact_jacobian, stride_sensitivity

__getattr__, __dir__ = exports(
    __name__,
    {
        ".fixed_points": ("FixedPoint", "find_fixed_point"),
        ".variational": ("exact_input_jacobian", "exact_jacobian", "stride_sensitivity"),
    },
)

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
