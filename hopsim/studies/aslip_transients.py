"""Transients of the ASLIP under SLIP embedding and under the rigid target
model from the same perturbed start, Poulakakis (2009) §4.6.3: Figs. 4.6–4.7,
Table 4.2, and the enlarged basin of (4.75)–(4.76) against (4.67)–(4.68).

Both controllers run on their nominal orbits designed by (4.77)–(4.78)
(:mod:`.nominal_orbits`; the two share their flight: lift-off speed 2.4 m/s,
apex 1.2025 m), the RTM with its event-based LQR (4.74) (Q = I, R = 1).

**The perturbation** is added to the lift-off point of the orbit on the
controller's lift-off section (ẋ_cm, y_cm, ẏ_cm, θ, θ̇), before the
controller's lift-off update reads it (the touchdown rule of SLIP embedding,
the LQR of the RTM): "the perturbation occurs at the liftoff of the second
stride" (Fig. 4.6); on a periodic orbit every lift-off is the same point, so
the run starts there (t = 0 is the perturbation).

**Strides to within 5 %** (P: "convergence within 5 % of the steady-state
value"; which quantity P does not say, P_NOTES F3). Read at each lift-off k =
1, 2, … after the perturbation, the first k from which on the error stays
within the tolerance:

* ``perturbed`` (ours, the primary reading): the perturbed coordinate's
  error |x_k − x̄| ≤ 5 % of the perturbation (θ for δθ, ẋ_cm for δẋ);
* ``norm``: the Euclidean norm of the whole section error (SI units)
  ≤ 5 % of the perturbation's norm.

**Work** of the actuators (P's (W1, W2)^total; net or absolute P does not
say): W1 = ∫ u1ᵃ l̇ dt (the leg actuator beside the spring, (4.79)),
W2 = ∫ u2 φ̇ dt (the hip torque on the leg angle relative to the torso),
net and ∫ |·| dt, over the strides until the ``perturbed`` reading converges
("the work required to reject" the perturbation; the nominal orbit's own
hip work, about 5 J per stride absolute, is in it; NaN for a run that does
not converge). Peaks (u1ᵃ, u2)^max:
max |·| over the whole run. ``min_F_N``: the smallest normal ground force
in stance. The contact guard ends a run where F^N crosses 0 in stance and
where a stance starts with F^N < 0 (the controller's first forces pull the
leg off the ground); the unsaturated RTM (``rtm-unsaturated``) runs with it
off, the ground allowed to pull, as the what-if beside the saturated one
(its ``min_F_N`` says how hard it pulls).

**Rejected**: the run completes its strides and the ``perturbed`` reading
converges within them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..analysis.orbit_optimisation import lift_at_event
from ..control import close_loop
from ..control.rtm import liftoff_section as rtm_liftoff
from ..control.slip_embedding import liftoff_section as slip_liftoff
from ..hybrid.simulate import simulate
from ..hybrid.trajectory import Trajectory
from ..params import ParameterError
from . import nominal_orbits as no

TOL = 0.05  # P's 5 %
CONTROLLERS = {
    "slip-embedding": "SLIP embedding, touchdown rule (4.75)–(4.76)",
    "slip-embedding-touchdown": "SLIP embedding, touchdown rule (4.67)–(4.68)",
    "rtm": "rigid target model + LQR, u1 raised to keep F^N ≥ 1 N (our saturation)",
    "rtm-unsaturated": "rigid target model + LQR, no saturation, the ground allowed to pull",
}
# guards a controller's runs do not watch: the unsaturated RTM pulls on the
# ground from its touchdowns on (P §4.6.3), which the contact guard would end
DISABLE = {"rtm-unsaturated": ("contact_lost",)}
WORKS = ("W1_net", "W2_net", "W1_abs", "W2_abs")  # (W1, W2), net and ∫ |·| dt


@dataclass(frozen=True)
class Nominal:
    """A controller on its nominal orbit: the closed loop, its lift-off
    section and the orbit's point on it."""

    name: str
    loop: Any
    section: Any
    x_bar: np.ndarray
    disable: tuple[str, ...] = ()


def nominal(name: str) -> Nominal:
    """The closed loop ``name`` (one of :data:`CONTROLLERS`) on its stored
    nominal orbit (:mod:`.nominal_orbits`)."""
    if name not in CONTROLLERS:
        raise ParameterError(f"unknown controller {name!r}; known: {', '.join(CONTROLLERS)}")
    if name.startswith("slip-embedding"):
        v = no.load("slip-embedding")["values"]
        loop = no.slip_embedding_model(v, enlarged=name == "slip-embedding")
        sec = slip_liftoff(loop.plant)
    else:
        v = no.load("rtm")["values"]
        _, _, loop = no.rtm_lqr(v)
        if name == "rtm":
            ctrl = type(loop.controller)(**{**loop.controller.params, "saturate": 1.0})
            loop = close_loop(loop.plant, ctrl)
        sec = rtm_liftoff(loop.plant)
    return Nominal(name, loop, sec, np.array([v[c] for c in sec.coords]), DISABLE.get(name, ()))


@dataclass
class Recovery:
    """A run of ``nominal`` from its orbit's lift-off point plus ``delta``
    (by section coordinate), with the lift-off points ``x`` (row 0 the
    perturbed start, row k the k-th lift-off after it)."""

    nominal: Nominal
    delta: dict[str, float]
    traj: Trajectory
    x: np.ndarray
    metrics: dict[str, float] = field(default_factory=dict)


def recover(nom: Nominal, delta: dict[str, float], strides: int, dt_sample: float = 5e-4,
            tol: float = TOL) -> Recovery:  # fmt: skip
    """Run ``strides`` strides of ``nom`` from its lift-off point plus
    ``delta`` and measure them (module docstring)."""
    sec, loop = nom.section, nom.loop
    unknown = sorted(set(delta) - set(sec.coords))
    if unknown or not delta:
        raise ParameterError(f"perturb one or more of {sec.coords}, got {sorted(delta)}")
    x0 = nom.x_bar.copy()
    for c, d in delta.items():
        x0[sec.index(c)] += float(d)
    y0, z0 = lift_at_event(loop, sec, x0)
    traj = simulate(loop, y0, z0=z0, phase="flight", stop_at=sec.guard, stop_count=strides,
                    dt_sample=dt_sample, check_start=False, disable=nom.disable)  # fmt: skip
    names = loop.state_names
    points = [x0]
    for e in traj.events_of(sec.guard):
        points.append(
            sec.reduce(names, e.y_after if sec.after else e.y_before, reference=nom.x_bar)
        )
    rec = Recovery(nom, dict(delta), traj, np.array(points))
    rec.metrics = measure(rec, strides, tol)
    return rec


def strides_to(errors: np.ndarray, bound: float) -> float:
    """The first lift-off k ≥ 1 from which on ``errors[k:]`` ≤ ``bound``
    (``errors[0]`` is the start); NaN if the run never gets there."""
    for k in range(1, len(errors)):
        if np.all(errors[k:] <= bound):
            return float(k)
    return math.nan


def measure(rec: Recovery, strides: int, tol: float = TOL) -> dict[str, float]:
    """Strides to within ``tol`` (both readings), peaks, work, the smallest
    normal ground force, rejected (module docstring)."""
    nom, traj = rec.nominal, rec.traj
    sec = nom.section
    dx = rec.x - nom.x_bar
    if "theta" in sec.angles:
        j = sec.index("theta")
        dx[:, j] -= 2.0 * math.pi * np.round(dx[:, j] / (2.0 * math.pi))
    d0 = np.array([rec.delta.get(c, 0.0) for c in sec.coords])
    lead = int(np.argmax(np.abs(d0)))  # the perturbed coordinate
    n_perturbed = strides_to(np.abs(dx[:, lead]), tol * abs(d0[lead]))
    n_norm = strides_to(np.linalg.norm(dx, axis=1), tol * float(np.linalg.norm(d0)))
    completed = traj.outcome.ok and len(rec.x) == strides + 1
    obs, t = traj.observables, traj.t
    works = dict.fromkeys(WORKS, math.nan)  # the work to reject: none without rejecting
    if t.size:
        if math.isfinite(n_perturbed):
            t_conv = traj.events_of(sec.guard)[int(n_perturbed) - 1].t
            stop = int(np.searchsorted(t, t_conv, side="right"))
            p1 = obs["u1a"] * traj.x("ld")
            p2 = obs["u2"] * traj.x("phid")

            def work(p, absolute):
                q = np.abs(p[:stop]) if absolute else p[:stop]
                return float(np.sum(0.5 * (q[1:] + q[:-1]) * np.diff(t[:stop])))

            works = dict(zip(WORKS, (work(p1, False), work(p2, False),
                                     work(p1, True), work(p2, True)), strict=True))  # fmt: skip
        stance = traj.mode == traj.model.system.phase_index("stance")
        peaks = {"peak_abs_u1a": float(np.max(np.abs(obs["u1a"]))),
                 "peak_u1": float(np.max(obs["u1"])),
                 "peak_abs_u2": float(np.max(np.abs(obs["u2"]))),
                 "min_F_N": float(np.min(obs["F_N"][stance])) if stance.any() else math.nan,
                 }  # fmt: skip
    else:
        peaks = dict.fromkeys(("peak_abs_u1a", "peak_u1", "peak_abs_u2", "min_F_N"), math.nan)
    return {
        "strides": n_perturbed,
        "strides_norm": n_norm,
        "rejected": float(completed and math.isfinite(n_perturbed)),
        "completed_strides": float(len(rec.x) - 1),
        "max_abs_dxd_cm": float(np.max(np.abs(dx[1:, sec.index("xd_cm")]), initial=0.0)),
        "max_abs_dtheta": float(np.max(np.abs(dx[1:, sec.index("theta")]), initial=0.0)),
        **peaks,
        **works,
    }


def largest_rejected(nom: Nominal, grid_deg: list[float], strides: int,
                     tol: float = TOL) -> tuple[float, list[dict[str, float]]]:  # fmt: skip
    """The largest |δθ| of ``grid_deg`` (degrees, one sign, increasing) such
    that it and every smaller one of the grid are rejected, and the rows
    (δθ, rejected, strides) of the scan; the scan stops at the first
    failure."""
    best, rows = 0.0, []
    for d in grid_deg:
        rec = recover(nom, {"theta": math.radians(d)}, strides, dt_sample=0.0, tol=tol)
        ok = rec.metrics["rejected"] == 1.0
        rows.append({"d_theta_deg": float(d), "rejected": float(ok),
                     "strides": rec.metrics["strides"],
                     "outcome": rec.traj.outcome.reason})  # fmt: skip
        if not ok:
            break
        best = float(d)
    return best, rows
