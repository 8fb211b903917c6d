"""A rimless wheel defined outside hopsim from its Lagrangian: docs/USER_MODELS.md."""

from pathlib import Path

import hopsim.jit

# the cached functions of model.py read equations.py and hopsim: stamp them with both
hopsim.jit.ROOTS.append(Path(__file__).resolve().parent)
