"""Thumper, Poulakakis (2009) ch. 5 and App. B: a torso, a two-link leg
(thigh and shin) and a cable-differential transmission with a unilateral
spring in series with the leg-shape motor (:mod:`.dynamics`, :mod:`.model`);
parameters as the named set ``standin`` (:mod:`.params`)."""

from .model import Thumper
from .params import PARAMETER_SETS, ThumperParams

__all__ = ["PARAMETER_SETS", "Thumper", "ThumperParams"]
