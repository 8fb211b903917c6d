"""Starting states computed by a study, by model and ``[start]`` method name.

A model's own named starts (closed forms such as the monopod's approximate
passive gait, S eq. (69)–(78)) are its methods, listed in ``Model.starts``; a
start that searches (a fixed point of a return map) belongs to a study, above
the analysis it uses, and is listed here as (function of the model and the
table's arguments, the phase it starts in).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .monopod_passive_gaits import passive_gait

STARTS: dict[tuple[str, str], tuple[Callable[..., np.ndarray], str]] = {
    ("monopod", "passive_gait"): (passive_gait, "stance"),
}
