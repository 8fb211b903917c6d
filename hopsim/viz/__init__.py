"""The plotting room: figures and animations of simulated runs.

The only part of hopsim that imports matplotlib. Figures are built on
``matplotlib.figure.Figure`` with the Agg canvas (no pyplot, no global state).
"""

from .animate import animate
from .figures import FIGURES, save_all
from .plots import (
    plot_energy,
    plot_ground_forces,
    plot_path,
    plot_phase_planes,
    plot_states,
    plot_step_durations,
)
from .style import state_label

__all__ = [
    "FIGURES",
    "animate",
    "plot_energy",
    "plot_ground_forces",
    "plot_path",
    "plot_phase_planes",
    "plot_states",
    "plot_step_durations",
    "save_all",
    "state_label",
]
