"""The standard figures of a run by name (:data:`FIGURES`) and :func:`save_all`,
which writes those that apply: the time series and planes of :mod:`.plots`
and the per-step figures of :mod:`.steps`."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from . import plots, steps
from .style import DPI

if TYPE_CHECKING:
    from ..hybrid.trajectory import Trajectory


FIGURES = {
    "states": plots.plot_states,
    "phase_planes": plots.plot_phase_planes,
    "ground_forces": plots.plot_ground_forces,
    "energy": plots.plot_energy,
    "step_durations": plots.plot_step_durations,
    "path": plots.plot_path,
    "step_angles": steps.plot_step_angles,  # models with a leg angle alpha only
}


def save_all(traj: Trajectory, folder: str | Path, dpi: int = DPI) -> list[Path]:
    """Write every figure of :data:`FIGURES` that applies to ``traj`` as
    ``<name>.png`` into ``folder`` (created if needed), plus the controller's
    figures and the per-step ones of :func:`hopsim.viz.steps.step_figures`;
    returns the written paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    figures = {k: v for k, v in FIGURES.items() if k != "step_angles"}
    controller = getattr(traj.model, "controller", None)
    if controller is not None:
        figures["inputs"] = plots.plot_inputs
        if getattr(controller, "target_of", None):
            figures["targets"] = plots.plot_targets
    figures.update(steps.step_figures(traj))
    for name, make in figures.items():
        fig = make(traj)
        path = folder / f"{name}.png"
        fig.savefig(path, dpi=dpi)
        out.append(path)
    return out
