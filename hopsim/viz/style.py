"""The style sheet of hopsim's figures: sizes, colours, event markers and the
labels of states and observables (with units), shared by every figure module."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..hybrid.trajectory import Trajectory

DPI = 120
STANCE_SHADE = "0.87"
GROUND_COLOR = "0.80"
PHASE_COLORS = {"flight": "tab:blue", "stance": "tab:red"}
EXTRA_COLORS = ("tab:green", "tab:purple", "tab:brown", "tab:olive", "tab:cyan")
ORBIT_COLOR = "red"  # the last stride in the phase planes (S Fig. 68)
RUN_BEHIND_COLOR = "0.62"  # the run behind it

# event kind -> (legend label, marker, colour, use the state after the event)
EVENT_STYLE: dict[str, tuple[str, str, str, bool]] = {
    "touchdown": (r"TD$^+$", "v", "tab:green", True),
    "liftoff": (r"LO$^-$", "^", "tab:orange", False),
    "apex": ("AP", "o", "tab:purple", False),
    "bottom": ("BOT", "s", "tab:brown", False),
    "fall": ("fall", "X", "black", False),
    "contact_lost": ("contact lost", "X", "tab:pink", False),
}

_GREEK = {"alpha", "beta", "gamma", "delta", "theta", "phi", "psi", "varphi", "omega", "eta", "tau"}
ANGLE_NAMES = {"alpha", "beta", "gamma", "theta", "phi", "psi", "varphi", "eta"}
OBS_LABELS = {
    "x_foot": r"$x_f$ [m]",
    "z_foot": r"$z_f$ [m]",
    "E_kin_trans": r"$E_\mathrm{kin,trans}$",
    "E_kin_rot": r"$E_\mathrm{kin,rot}$",
    "E_grav": r"$E_\mathrm{grav}$",
    "E_spring": r"$E_\mathrm{spring}$",
    "E_total": r"$E_\mathrm{total}$",
    "F_x": r"$F_x$ [N]",
    "F_z": r"$F_z$ [N]",
    "l_f": r"$l_f$ [kg m$^2$/s]",
    "f": r"$f$ [N]",
    "tau": r"$\tau$ [N m]",
}
ENERGY_PARTS = ("E_kin_trans", "E_kin_rot", "E_grav", "E_spring")
ENERGY_COLORS = {
    "E_kin_trans": "tab:blue",
    "E_kin_rot": "tab:cyan",
    "E_grav": "tab:green",
    "E_spring": "tab:orange",
}
PHASE_PLANES = (("z_c", "zd_c"), ("alpha", "alphad"), ("r", "rd"), ("z_c", "xd_c"))


# --------------------------------------------------------------------------- labels


def split_state_name(name: str, names: tuple[str, ...]) -> tuple[str, str, int]:
    """``(base, subscript, derivative order)``: ``xd_c`` -> ("x", "c", 1) when
    ``x_c`` is a state too, ``alphad`` -> ("alpha", "", 1)."""
    base, _, sub = name.partition("_")
    order = 0
    while base.endswith("d") and order < 2:
        candidate = base[:-1] + (f"_{sub}" if sub else "")
        if candidate in names or base[:-1] in _GREEK:
            base, order = base[:-1], order + 1
        else:
            break
    return base, sub, order


def state_label(name: str, names: tuple[str, ...] = (), units: dict | None = None) -> str:
    """LaTeX-ish axis label with unit for a state coordinate, e.g.
    ``xd_c`` -> ``$\\dot{x}_c$ [m/s]``, ``alpha`` -> ``$\\alpha$ [rad]``."""
    base, sub, order = split_state_name(name, names)
    if not base:
        return name
    sym = f"\\{base}" if base in _GREEK else base
    sym = {0: sym, 1: f"\\dot{{{sym}}}", 2: f"\\ddot{{{sym}}}"}[order]
    if sub:
        sym = f"{sym}_{{{sub}}}"
    if units and name in units:
        unit = units[name]
    else:
        unit = "rad" if base in ANGLE_NAMES else "m"
        unit += {0: "", 1: "/s", 2: "/s$^2$"}[order]
    return f"${sym}$ [{unit}]"


def labels_of(traj: Trajectory) -> dict[str, str]:
    names = tuple(traj.state_names)
    units = getattr(traj.model, "state_units", None)
    return {n: state_label(n, names, units) for n in names}
