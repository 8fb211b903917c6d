"""The nominal orbit of Thumper under the compliant HZD controller,
Poulakakis (2009) §6.6, eq. (6.77)–(6.78), with the stand-in parameters
(THUMPER.md §5): designed by :mod:`hopsim.analysis.orbit_optimisation`.

P's problem, on the Poincaré section just after touchdown (the plant's
``touchdown`` section, TD⁺: (q_LA, q_LS, q_Tor) and the stance rates; P
takes x_f⁻ just before, the same orbit):

    minimise  (1/(x_cm^f− − x_cm^f+)) ∫_0^T (u_LA² + u_LS²) dt      (6.77)

(the integral over the whole stride, normalised by the flight distance,
P_NOTES E19) over the controller's free coefficients (:mod:`hopsim.control.compliant_hzd.slots`)
and the section point, subject to periodicity (6.78) and, at every sample
of the stride, F^N ≥ 0, |F^T| ≤ 0.7 F^N, |u_LA| ≤ 32.781 N m,
|u_LS| ≤ 62.130 N m (P §6.6); the toe at least 4 cm above the ground at
its highest in flight (P does not say where: our reading), the mean speed
≥ 1.25 m/s (P: > 1.2 m/s), the torso pitch range at most 0.175 rad (P:
"small"; its gait after a perturbation shows about 10 deg peak to peak,
Fig. 6.14), imposed sample by sample as |q_Tor − mean| ≤ 0.0875 rad (smooth
for SLSQP, and it implies the range), and lift-off in sd, after θ has
reached β_s,set (P's phase order sc → si → sd → f, (6.19): a stride that
lifts off during the injection si never ends it; the first exactly periodic
point found, T = 0.329 s, does so, 0.16 rad short of β_s,set; measured on
θ's largest stance sample, so within one sample). The friction cone is
required inside stance, not at its first and last samples (P's own
nominal orbit leaves the cone there, Fig. 6.15). The nominal values the
controller also reads are tied to the orbit by equalities:
ᾱ_s,(−1,2) = μ q_LS at touchdown (the motor held where the spring leaves
flight) and θ̄^min = θ at touchdown. θ̄_mLS^min (the scale of
the correction polynomial, (6.54)) and set_range are decision variables, not
tied to the orbit's maximum compression and 70 % of its θ range
(6.71): the record reports both (our simplification; any values keep the
inner loop exact).

Two methods (``--method``). ``slsqp``: :func:`optimise` on the whole
problem (it stalls: no acceptable orbit found). ``lsq`` (:func:`relaxed`,
then :func:`periodic_point`): a relaxed feasibility problem, Levenberg–
Marquardt on the residual

    r(w) = [ (P(x) − x)/s_x ;  W min(g(stride) − m, 0) ;  ρ w ]

over the controller's free coefficients and the section point (the ties
enforced by construction, :func:`tie`; θ̄_mLS^min through its offset from
θ̄^min so that (6.54)'s order holds), with a chosen set of the inequality
constraints g as hinge penalties with a margin m, so that the optimiser sees
a smooth least-squares problem without the equality-constrained QP of
SLSQP (an equality constraint, such as :func:`compression_tie`, enters as
W g); then the section point alone is solved for periodicity (6.78) with
the coefficients fixed (:func:`periodic_point`). The cost (6.77) is not
minimised by ``lsq``: it reports it.

``--impose`` adds constraints of :func:`_constraints` to the hinges.

A third method, ``continuation`` (:func:`continuation`), runs the relaxed
least squares in stages (``--stages SPEED:FRICTION:FLOOR[:PITCH] ...``),
each from the last one's orbit with the speed target, the friction
coefficient of the cone, the floor of the stop's torque (and a bound on the
pitch range) moved a step towards P's, and closes each stage's orbit with
:func:`periodic_point`, at rtol 1e-12; the last point is then closed at
the record's rtol 1e-10 by Newton's method (:func:`newton_point`). Two
things make it work where the single ``lsq`` run with the gait imposed
stalled: finite differences of the residual at rtol 1e-10 read the
integration's noise (≈ 1e-9 on P, up to 1e-6 on some strides:
Levenberg–Marquardt then stops on a point where the noise happens to
cancel P(x) − x, and iterating the map from it drifts away, by 1e-5 on one
such point), which rtol 1e-12 lowers to ≈ 1e-10; and Newton's steps of
1e-5 times the section scales see the smooth map. ``--out`` writes the
record elsewhere than the stored orbit's file. ``--tie compression``
(``--tie flight``: :func:`flight_tie`, ℓ^max at 0.9 of the flight distance) adds
:func:`compression_tie` (θ̄_mLS^min at the stride's maximum
compression, P's meaning in (6.54)): left free, the relaxed problem shrank
θ̄_mLS^min − θ̄^min to 0.011 rad (``data/thumper-seed3.json``, made from
``data/thumper-seed2.json`` by ``--stages 1.23:0.7:- --max-iter 1500``), so
that the touchdown correction (6.61)–(6.63) stops the motor within a few
milliseconds and a quarter of (6.81) already fails. ``--samples`` sets the
samples the constraints read (81); ``--headroom H`` keeps the fraction H
of each motor's limit free (:func:`torque_limits`). Its orbit,
``data/thumper-continuation.json`` (``--method continuation --start
hopsim/studies/data/thumper-seed4.json --stages 1.23:0.7:- --tie compression
flight --headroom 0.2 --max-iter 1500 --out
hopsim/studies/data/thumper-continuation.json``, 622 s; seed4's note gives
the runs that made it from seed3), runs at 1.29 m/s with the friction cone
met on the design's samples inside stance, F^N ≥ 8.8 N, |u_LA| ≤ 25.4 N m,
|u_LS| ≤ 27.1 N m, periodic to 1.2e-9, both ties met; its stop still pulls
in flight (−3.5 N m), its pitch range is 0.49 rad, and with β fixed it is
unstable (|λ| = 1.10, a complex pair; four multipliers exactly zero), so it
is not the stored orbit: the outer loop (6.73) stabilises it (|λ| 0.45,
0.45, 0.33, four zeros), scenario ``thumper-fast-orbit``. What the ties
and the headroom bought, on the same perturbation (6.81) with the outer
loop (largest fraction rejected, bisection, 60 strides): the compression
tie alone 0.28 (|λ| 0.83, 31 strides to 1 %), both ties 0.59 (|λ| 0.47,
but with the orbit at the torque limit only 0.03 within it), both with the
headroom 0.66, and 0.22 within both torque limits. Moving the stop's floor
from there (``--stages 1.23:0.7:-2.0``, 47 s) reaches a stop torque of
−1.97 N m and a pitch range of 0.44 rad, but the outer loop then rejects
only 0.03 of (6.81) (|λ| 0.60 with it, 1.33 without): not stored; the next
step, to −1.0 N m, lifts off before the end of injection. Between the design's
samples, in the first 3 ms after touchdown, the ground reaction leaves the
cone (ratio up to 2, every 1 ms); the compression-tied stages on 321
samples leave it only in the first 0.6 ms, but with an outer loop
converging more slowly (|λ| 0.87): not stored. Two more continuations from
the fast orbit, both ties and the headroom kept, trade its reach for what
they gain (largest fraction of (6.81) rejected with the outer loop, and
within both torque limits): the pitch range imposed (``--stages
1.23:0.7:-:0.42 1.23:0.7:-:0.35``, 974 s) ends at 0.34 rad (20° peak to
peak every 1 ms), but with |λ| 1.39 for β fixed and only 0.016 of (6.81)
rejected; ℓ^max at 0.85 of the flight (so that a shorter flight still lands
with the swing done; 475 s) rejects 0.53, 0.16 within the limits; the step
straight to 0.75 does not close (max |P(x) − x| 0.09). Neither is stored.

The stored orbit (``lsq`` from ``data/thumper-seed.json``, itself made by the
same residual in stages from START, as its note says) is a valid stride, not
P's optimum: periodic to 5e-10 where it was made (3.4e-9 on another CPU
with newer numpy, scipy and numba, whose last digits differ; there the lsq
command, which reads finite differences at that level, ends on another
point), lift-off in sd, F^N ≥ 35 N on its 81 samples in stance (6.7 N every 1 ms),
|u_LA| ≤ 31.8 N m (the 3 % margin), |u_LS| ≤ 14.3 N m, T = 0.364 s; its
speed (1.04 m/s), pitch range (0.40 rad), friction cone (inside stance) and
the hard stop's sign in flight are not met. Imposing the gait constraint too
(``--impose gait --weight 1`` from it) reaches 1.28 m/s, but Levenberg–
Marquardt on the section point stalls at max |P(x) − x| ≈ 1.8e-7 there and
iterating the map from that point jumps by up to 8e-5: not stored. The
pitch range is the hard part with the stand-in inertias: the leg's swing in
flight pitches the torso forward (on the stored orbit 0.37 rad for a 0.51 rad
swing of the leg angle: angular momentum
about the COM), which the stance phase must undo.

Run ``python -m hopsim.studies.thumper_orbit [--method lsq --start FILE]``
to design it again; it writes ``hopsim/studies/data/thumper-nominal.json``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import least_squares

from ..analysis.orbit_optimisation import Constraint, OrbitProblem, Stride, Variable, optimise
from ..analysis.return_map import ReturnMap
from ..analysis.stability import stability
from ..control import close_loop
from ..control.compliant_hzd import CompliantHZD
from ..control.compliant_hzd.slots import OUTER_GAIN, OUTER_X_BAR
from ..models.thumper import Thumper
from ..models.thumper import dynamics as dyn
from ..params import ParameterError
from .nominal_orbits import DATA, provenance

NAME = "thumper-nominal"
SPEED = 1.25  # m/s: P's "> 1.2 m/s" with a margin
CLEARANCE = 0.04  # m, P §6.6
PITCH_RANGE = 0.175  # rad: P's "small" (§6.6); its gait shows ~10 deg peak to peak (Fig. 6.14)
FRICTION = 0.7  # P §6.6
GAINS = {"K_P": 100.0, "K_V": 20.0, "eps": 1.0}  # THUMPER.md §5 (SI)
SECTION = ("q_LA", "q_LS", "q_Tor", "q_LAd", "q_LSd", "q_mLSd", "q_Tord")
SET_FRACTION = 0.7  # (6.71)
N_SAMPLES = 81  # samples of a stride the constraints read (--samples)
# guards the design checks as constraints (or, the stop's release, leaves
# open: the stored orbit's stop pulls in flight), not as ends of a stride
DISABLE = ("stop_releases", "unloaded", "friction_cone")


def controller_values(values: dict[str, float]) -> dict[str, float]:
    """The controller's parameters among the decision ``values`` (and the gains)."""
    names = CompliantHZD.param_names
    return {**GAINS, **{k: v for k, v in values.items() if k in names}}


def model(values: dict[str, float]):
    """Thumper (stand-in) under the compliant HZD controller of ``values``."""
    return close_loop(Thumper(), CompliantHZD(**controller_values(values)))


def theta(stride, i: int) -> float:
    """θ (6.3) at sample ``i`` of a stride."""
    s = stride.samples
    return -1.5 * math.pi + float(s["q_LA"][i] + s["q_Tor"][i])


def flight_distance(stride) -> float:
    """x_cm^f− − x_cm^f+ (the flight's length, P_NOTES E19)."""
    s = stride.samples
    return float(s["x_cm"][-1] - s["x_cm_f"][-1])


def cost(stride) -> float:
    """(6.77)."""
    s = stride.samples
    integral = np.trapezoid(s["u_LA"] ** 2 + s["u_LS"] ** 2, stride.t)
    return float(integral / flight_distance(stride))


def stop_torque(stride) -> np.ndarray:
    """The hard stop's torque on the motor shaft at the flight samples (the
    multiplier of the locked spring, (5.16); 0 in stance): it must push."""
    s = stride.samples
    p = Thumper().pack()
    out = np.zeros(len(stride.t))
    q = np.column_stack([s[n] for n in dyn.STATE_NAMES[: 2 * dyn.N_Q]])
    for i in np.flatnonzero(s["mode"] == dyn.FLIGHT):
        u = (float(s["u_LA"][i]), float(s["u_LS"][i]))
        _, lam = dyn.constrained(dyn.FLIGHT, q[i, : dyn.N_Q], q[i, dyn.N_Q :], p, u)
        out[i] = lam[0]
    return out


WEIGHT = 294.0  # N: mg, the scale of the force constraints


def friction_cone(coefficient: float = FRICTION) -> Constraint:
    """(coefficient F^N − |F^T|)/mg ≥ 0 at every sample (a fixed number of
    constraints), met outside stance's interior."""

    def fun(st) -> np.ndarray:
        s = st.samples
        inner = np.flatnonzero(s["mode"] == dyn.STANCE)[1:-1]
        out = np.ones(len(st.t))
        out[inner] = (coefficient * s["F_N"][inner] - np.abs(s["F_T"][inner])) / WEIGHT
        return out

    return Constraint("friction cone", "ineq", fun)


def stop_pushes(floor: float = 0.0) -> Constraint:
    """The hard stop's torque in flight ≥ ``floor`` N m (0: it pushes)."""
    return Constraint("stop pushes", "ineq", lambda st: stop_torque(st) - floor)


def gait(speed: float | None = None) -> Constraint:
    """The clearance (×10), the mean speed − ``speed`` (default SPEED) and
    lift-off in sd, ≥ 0."""

    def fun(st) -> np.ndarray:
        s = st.samples
        flight = s["mode"] == dyn.FLIGHT
        v = (s["x_cm"][-1] - s["x_cm"][0]) / st.T
        return np.array([
            10.0 * (np.max(s["z_foot"][flight]) - CLEARANCE),
            v - (SPEED if speed is None else speed), *lifts_off_in_sd(st),
        ])  # fmt: skip

    return Constraint("gait", "ineq", fun)


def pitch_range(bound: float = PITCH_RANGE) -> Constraint:
    """Every sample within ``bound``/2 of the stride's mean pitch (a smooth
    form of the range ≤ ``bound``; it implies it), ×10."""

    def fun(st) -> np.ndarray:
        q = st.samples["q_Tor"]
        return 10.0 * (0.5 * bound - np.abs(q - np.mean(q)))

    return Constraint("pitch range", "ineq", fun)


def compression_tie() -> Constraint:
    """θ̄_mLS^min = θ at the stride's maximum compression (P's meaning of the
    nominal value in (6.54)), ×10: without it the relaxed problem may shrink
    θ̄_mLS^min − θ̄^min, the span of the touchdown correction (6.61)–(6.63),
    until the correction stops the motor within a few milliseconds off the
    orbit (0.011 rad on data/thumper-seed3.json: −363 N m on u_LS at the
    touchdown after (6.81))."""

    def fun(st) -> np.ndarray:
        s = st.samples
        last = np.flatnonzero(s["mode"] == dyn.STANCE)[-1]
        return np.array([10.0 * (st.values[SPAN] - float(s["theta_mLS_min"][last]))])

    return Constraint("compression tie", "eq", fun)


FLIGHT_FRACTION = 0.9  # ℓ^max / the orbit's flight distance (flight_tie)


def flight_tie(fraction: float = FLIGHT_FRACTION) -> Constraint:
    """ℓ^max = ``fraction`` × the stride's flight distance x_cm^f− − x_cm^f+,
    ×10. P (Remarks 6.3, 6.11) takes ℓ^max at the nominal flight distance, so
    that s_f reaches 1 at the orbit's touchdown and the toe lands at β_f
    relative to the COM; we end the swing a tenth of the flight earlier (the
    outputs then hold their end values, :func:`~hopsim.control.compliant_hzd.
    outputs.flight_outputs`), because with ``fraction`` 1 the hold begins
    exactly at the orbit's touchdown and the return map has a kink there
    (central differences across it gave a multiplier of 0.02 where the
    deadbeat inner loop gives 0, and Newton stalled at 2e-8). Left free,
    ℓ^max exceeds the flight (0.288 m against 0.219 m on
    data/thumper-seed3.json): the leg is still swinging at touchdown and the
    outer loop's β_f weighs only b_6(s_f) = s_f⁶ ≈ 0.2 of the toe's place."""

    def fun(st) -> np.ndarray:
        return np.array([10.0 * (st.values["l_max"] - fraction * flight_distance(st))])

    return Constraint("flight tie", "eq", fun)


TIES = {"compression": compression_tie, "flight": flight_tie}  # continuation --tie


def torque_limits(headroom: float = 0.0) -> tuple[Constraint, Constraint]:
    """1 − |u|/((1 − ``headroom``) u_max) ≥ 0 for both motors (P §6.6: 32.781
    and 62.130 N m): with a headroom the orbit keeps that fraction of each
    motor for the recovery from a perturbation (an orbit at the limit has
    none: thumper-fast-orbit)."""
    if not 0.0 <= headroom < 1.0:
        raise ParameterError(f"the torque headroom is a fraction in [0, 1), got {headroom}")
    limits = Thumper().params
    return tuple(
        Constraint(f"{u} limit", "ineq",
                   lambda st, u=u, top=top: 1.0 - np.abs(st.samples[u]) / ((1.0 - headroom) * top))
        for u, top in (("u_LA", limits.u_LA_max), ("u_LS", limits.u_LS_max))
    )  # fmt: skip


def _constraints(mu: float) -> tuple[Constraint, ...]:
    """The ties and bounds of the module docstring, each scaled to order one
    (the weight of mg ≈ 294 N for forces, the motor limits for torques)."""

    def ties(st) -> np.ndarray:
        v = st.values
        return np.array([
            v["alpha_mLS_hold"] - mu * v["q_LS"],
            v["theta_min_bar"] - (-1.5 * math.pi + v["q_LA"] + v["q_Tor"]),
        ])  # fmt: skip

    return (
        Constraint("ties", "eq", ties),
        Constraint("F_N >= 0", "ineq", lambda st: st.samples["F_N"] / WEIGHT),
        friction_cone(),
        *torque_limits(),
        stop_pushes(),
        gait(),
        pitch_range(),
    )


# the start: a hand-set design and touchdown point (not periodic)
START = {
    "alpha_Tor2": 0.0, "alpha_Tor3": 0.0, "beta_Tor": 0.0,
    "alpha_mLS_hold": -14.2394, "alpha_mLS3": -12.2394, "beta_mLS": -12.2394,
    "theta_min_bar": -1.5 * math.pi - 0.3, "theta_mLS_min_bar": -1.5 * math.pi, "set_range": 0.25,
    "alpha_f21": -0.2, "alpha_f31": 0.0, "alpha_f41": 0.27, "alpha_f51": 0.27, "beta_f": 0.27,
    "alpha_f22": -0.388, "alpha_f32": -0.388, "alpha_f42": -0.388, "alpha_f52": -0.388,
    "alpha_f62": -0.451, "l_max": 0.3,
    "q_LA": -0.3, "q_LS": -0.451, "q_Tor": 0.0,
    "q_LAd": 1.5, "q_LSd": -1.0, "q_mLSd": 0.0, "q_Tord": 0.0,
}  # fmt: skip
SCALES = {"alpha_mLS_hold": 0.5, "alpha_mLS3": 0.5, "beta_mLS": 0.5, "l_max": 0.05}
MOTOR = ("alpha_mLS_hold", "alpha_mLS3", "beta_mLS")
BOUNDS = {  # a box that keeps the line searches among legs that can run
    "set_range": (0.1, 1.0), "l_max": (0.1, 1.0), "q_LA": (-0.8, 0.3), "q_LS": (-0.9, -0.2),
    "q_Tor": (-0.3, 0.3), "q_mLSd": (-40.0, 40.0),
}  # fmt: skip
COST_SCALE = 0.01  # the optimiser sees (6.77) in hundreds of N² m s


def _bounds(name: str, value: float) -> tuple[float, float]:
    if name in BOUNDS:
        return BOUNDS[name]
    if name in MOTOR:
        return value - 4.0, value + 4.0
    if name.startswith("alpha_f") and name.endswith("2"):
        return -0.9, -0.1
    if name.endswith("d"):
        return -10.0, 10.0
    return value - 0.6, value + 0.6


def problem(start: dict[str, float] | None = None, n_samples: int = N_SAMPLES) -> OrbitProblem:
    """(6.77)–(6.78) for the compliant HZD controller (module docstring)."""
    s = {**START, **(start or {})}
    # the outer loop's (zero: β fixed) and the saturation (off: P's law) are not designed
    outer = {*OUTER_GAIN, *OUTER_X_BAR, "saturate"}
    ctrl = [n for n in CompliantHZD.param_names if n not in GAINS and n not in outer]
    params = [Variable(n, s[n], SCALES.get(n, 0.05), *_bounds(n, START[n])) for n in ctrl]
    coords = [
        Variable(n, s[n], 0.05 if not n.endswith("d") else 0.2, *_bounds(n, START[n]))
        for n in SECTION
    ]
    return OrbitProblem(
        build=model,
        section=lambda loop: loop.sections()["touchdown"],
        params=params,
        coords=coords,
        cost=lambda stride: COST_SCALE * cost(stride),
        phase=None,
        constraints=_constraints(Thumper().mu),
        n_samples=n_samples,
        disable=DISABLE,
        t_max=3.0,
        rtol=1e-10,
        atol=1e-11,
    )


# ----------------------------------------------------------------- method lsq

TIED = ("alpha_mLS_hold", "theta_min_bar")  # the ties of _constraints, by construction
SPAN = "theta_mLS_min_bar"  # enters lsq as its offset from θ̄^min (6.54)
# the section point's scales in lsq: 0.05 rad on angles, 0.2 rad/s on rates, and the
# motor rate q_mLSd (≈ μ/μ1 q_LSd off the stop) 0.2 μ/μ1 rad/s
SECTION_SCALE = {"q_LAd": 0.2, "q_LSd": 0.2, "q_mLSd": 0.2 * 31.57 / 5.196, "q_Tord": 0.2}
SECTION_SCALES = np.array([SECTION_SCALE.get(c, 0.05) for c in SECTION])  # in SECTION's order


def tie(values: dict[str, float], span: float | None = None) -> dict[str, float]:
    """``values`` with the ties of :func:`_constraints` met exactly:
    ᾱ_s,(−1,2) = μ q_LS and θ̄^min = θ at the section point; with ``span``,
    θ̄_mLS^min = θ̄^min + span."""
    out = dict(values)
    out["alpha_mLS_hold"] = Thumper().mu * out["q_LS"]
    out["theta_min_bar"] = -1.5 * math.pi + out["q_LA"] + out["q_Tor"]
    if span is not None:
        out[SPAN] = out["theta_min_bar"] + span
    return out


def span_of(values: dict[str, float]) -> float:
    """θ̄_mLS^min − θ̄^min of ``values``, the offset :func:`tie` keeps."""
    return values[SPAN] - values["theta_min_bar"]


def at_point(values: dict[str, float], x: np.ndarray, span: float) -> dict[str, float]:
    """``values`` with the section point ``x`` (in :data:`SECTION`'s order),
    the ties re-met (:func:`tie`, θ̄_mLS^min ``span`` above θ̄^min)."""
    return tie({**values, **dict(zip(SECTION, x, strict=True))}, span)


def lifts_off_in_sd(st: Stride) -> np.ndarray:
    """10 (max θ in stance − β_s,set) ≥ 0: the last entry of the gait constraint."""
    s = st.samples
    stance = np.flatnonzero(s["mode"] == dyn.STANCE)
    return np.array([10.0 * (max(theta(st, i) for i in stance) - float(s["beta_set"][stance[-1]]))])


IMPOSABLE = ("gait", "friction cone", "stop pushes", "pitch range")  # lsq --impose


def goal_a(mu: float, headroom: float = 0.0) -> tuple[Constraint, ...]:
    """The constraints of a valid stride (goal A of the orbit search): F^N ≥ 0,
    the motor torque limits (:func:`torque_limits` with ``headroom``) and
    lift-off in sd; the others of :func:`_constraints` are reported, not
    imposed."""
    named = {c.name: c for c in _constraints(mu)}
    return (
        named["F_N >= 0"],
        *torque_limits(headroom),
        Constraint("lift-off in sd", "ineq", lifts_off_in_sd),
    )


@dataclass
class LsqResult:
    """An orbit of method lsq: its decision ``values`` (ties met), its stride,
    the periodicity max |P(x) − x| and how the least squares went."""

    values: dict[str, float]
    stride: Stride
    periodicity: float
    evaluations: int
    seconds: float
    message: str
    method: str = "lsq"

    @property
    def cost(self) -> float:
        """(6.77) on the stride (not minimised by lsq)."""
        return cost(self.stride)

    @property
    def violation(self) -> float:
        """The largest violation of the goal-A constraints (0 if met)."""
        g = np.concatenate([np.atleast_1d(c.fun(self.stride)) for c in goal_a(Thumper().mu)])
        return max(0.0, -float(np.min(g)))

    @property
    def iterations(self) -> int:
        """The strides simulated (what the provenance calls iterations for lsq)."""
        return self.evaluations


def _stride(pb: OrbitProblem, values: dict[str, float]) -> Stride | None:
    pb.strides += 1
    try:
        st = pb.stride(values)
    except ParameterError:  # e.g. θ̄_mLS^min ≤ θ̄^min (6.54)
        return None
    return st if st.ok else None


def relaxed(
    pb: OrbitProblem,
    start: dict[str, float],
    constraints: tuple[Constraint, ...],
    weight: float = 10.0,
    margin: float = 0.03,
    reg: float = 1e-4,
    max_nfev: int = 1500,
) -> dict[str, float]:
    """Levenberg–Marquardt on the relaxed residual of the module docstring
    from ``start`` (finite differences; a stride that does not return gets
    residuals of 100). Returns the values, ties met."""
    free = [v.name for v in pb.params if v.name not in (*TIED, SPAN)]
    scale = {v.name: v.scale for v in pb.params}
    p0 = np.array([start[n] for n in free])
    ps = np.array([scale[n] for n in free])
    xs = SECTION_SCALES
    span0 = start[SPAN] - tie(start)["theta_min_bar"]
    z0 = np.concatenate([np.zeros(len(free) + 1), np.array([start[c] for c in SECTION]) / xs])

    def values(z: np.ndarray) -> dict[str, float]:
        v = {**start, **dict(zip(free, p0 + ps * z[: len(free)], strict=True))}
        v.update(zip(SECTION, z[len(free) + 1 :] * xs, strict=True))
        return tie(v, span0 + 0.05 * z[len(free)])

    first = _stride(pb, values(z0))
    if first is None:
        raise ParameterError("lsq: the start's stride does not return to the section")
    n_g = sum(len(np.atleast_1d(c.fun(first))) for c in constraints)

    def residual(z: np.ndarray) -> np.ndarray:
        st = _stride(pb, values(z))
        if st is None:
            return np.full(len(SECTION) + n_g + len(z), 100.0)
        g = [np.atleast_1d(c.fun(st)) for c in constraints]
        hinge = [gi if c.kind == "eq" else np.minimum(gi - margin, 0.0)
                 for c, gi in zip(constraints, g, strict=True)]  # fmt: skip
        per = (st.x_next - st.x) / xs
        return np.concatenate([per, weight * np.concatenate(hinge), reg * (z - z0)])

    sol = least_squares(residual, z0, method="lm", diff_step=1e-7, xtol=1e-15, ftol=1e-15,
                        gtol=1e-15, max_nfev=max_nfev)  # fmt: skip
    return values(sol.x)


def periodic_point(
    pb: OrbitProblem, values: dict[str, float], tol: float = 1e-11
) -> tuple[dict[str, float], float]:
    """Periodicity (6.78) for the section point alone, the coefficients fixed
    (the ties re-met at every trial: they read the point): Levenberg–Marquardt
    on P(x) − x. Returns the values and max |P(x) − x|."""
    xs = SECTION_SCALES
    span = span_of(values)

    def at(z: np.ndarray) -> dict[str, float]:
        return at_point(values, z * xs, span)

    def residual(z: np.ndarray) -> np.ndarray:
        st = _stride(pb, at(z))
        return np.full(len(SECTION), 100.0) if st is None else (st.x_next - st.x) / xs

    z0 = np.array([values[c] for c in SECTION]) / xs
    sol = least_squares(residual, z0, method="lm", diff_step=1e-8, xtol=tol * 1e-3,
                        ftol=1e-15, gtol=1e-15, max_nfev=400)  # fmt: skip
    out = at(sol.x)
    st = _stride(pb, out)
    return out, math.inf if st is None else float(np.max(np.abs(st.x_next - st.x)))


def newton_point(
    pb: OrbitProblem, values: dict[str, float], step: float = 1e-5, max_iter: int = 8
) -> tuple[dict[str, float], float]:
    """Periodicity (6.78) for the section point alone, as :func:`periodic_point`
    (the coefficients fixed, the ties re-met at every trial), by Newton's method
    on P(x) − x with a central-difference Jacobian of steps ``step`` times the
    section scales: steps far above the integration's noise (≈ 1e-9 on
    P at rtol 1e-10), where Levenberg–Marquardt's steps of 1e-8 read the noise
    and can stop on a point where it happens to cancel the residual (such a
    point is not a fixed point of the smooth map, and iterating from it
    drifts away). Stops when a step no longer lowers max |P(x) − x|; returns
    the best values and that maximum."""
    xs = SECTION_SCALES
    span = span_of(values)

    def at(x: np.ndarray) -> dict[str, float]:
        return at_point(values, x, span)

    def residual(x: np.ndarray) -> np.ndarray | None:
        st = _stride(pb, at(x))
        return None if st is None else st.x_next - st.x

    x = np.array([values[c] for c in SECTION])
    r = residual(x)
    if r is None:
        return values, math.inf
    for _ in range(max_iter):
        J = np.empty((len(x), len(x)))
        for i, h in enumerate(step * xs):
            e = np.zeros(len(x))
            e[i] = h
            hi, lo = residual(x + e), residual(x - e)
            if hi is None or lo is None:
                return at(x), float(np.max(np.abs(r)))
            J[:, i] = (hi - lo) / (2.0 * h)
        x_new = x - np.linalg.solve(J, r)
        r_new = residual(x_new)
        if r_new is None or np.max(np.abs(r_new)) >= np.max(np.abs(r)):
            break
        x, r = x_new, r_new
    return at(x), float(np.max(np.abs(r)))


def drift(pb: OrbitProblem, values: dict[str, float], n: int = 5) -> float:
    """max |P^k(x) − x| over k = 1..n from the section point of ``values``
    (the ties re-met at every stride, as the stored orbit's test does): small
    on a fixed point of a regular map, not on a point where the integration's
    noise happens to cancel P(x) − x."""
    span = span_of(values)
    x0 = np.array([values[c] for c in SECTION])
    v, out = dict(values), 0.0
    for _ in range(n):
        st = _stride(pb, v)
        if st is None:
            return math.inf
        out = max(out, float(np.max(np.abs(st.x_next - x0))))
        v = at_point(v, st.x_next, span)
    return out


def multipliers(values: dict[str, float]) -> np.ndarray:
    """Eigenvalues of DP at the fixed point (central differences on the
    closed loop's ReturnMap from the touchdown section, the controller
    fixed, β fixed): P's claim (P_NOTES H7) is rank DP ≤ 3."""
    loop = model(values)
    sec = loop.sections()["touchdown"]
    x = np.array([values[c] for c in sec.coords])
    z0 = loop.discrete_state(sec.lift(loop.state_names, x))
    rmap = ReturnMap(loop, sec, rtol=1e-10, atol=1e-11, t_max=3.0, z0=z0, disable=DISABLE)
    return stability(rmap, x, conservative=False, method="fd").multipliers


def margins(st: Stride) -> dict[str, float]:
    """The smallest value of every constraint of :func:`_constraints` on the
    stride (≥ 0 met; equalities: max |residual|), plus lift-off in sd."""
    out = {}
    for c in (*_constraints(Thumper().mu), Constraint("lift-off in sd", "ineq", lifts_off_in_sd)):
        g = np.atleast_1d(c.fun(st))
        out[c.name] = float(np.max(np.abs(g)) if c.kind == "eq" else np.min(g))
    g = gait().fun(st)
    out["clearance (10 m)"], out["speed - 1.25 m/s"] = float(g[0]), float(g[1])
    return out


def record(result: Any, command: str, name: str = NAME) -> dict[str, Any]:
    """The JSON record ``name`` of an optimised orbit."""
    st = result.stride
    s = st.samples
    return {
        "name": name,
        "source": "Poulakakis (2009) §6.6, eq. (6.77)-(6.78)",
        "method": result.method,
        "values": result.values,
        "cost": result.cost,
        "T": st.T,
        "flight_distance": flight_distance(st),
        "speed": float((s["x_cm"][-1] - s["x_cm"][0]) / st.T),
        "max_abs_u_LA": float(np.max(np.abs(s["u_LA"]))),
        "max_abs_u_LS": float(np.max(np.abs(s["u_LS"]))),
        "min_F_N": float(np.min(s["F_N"][s["mode"] == 1.0])),
        "pitch_range": float(np.max(s["q_Tor"]) - np.min(s["q_Tor"])),
        "periodicity": float(np.max(np.abs(st.x_next - st.x))),
        "n_samples": len(st.t),
        "margins": margins(st),
        "multipliers": [[float(v.real), float(v.imag)] for v in multipliers(result.values)],
        **provenance(result, command),
    }


def lsq(
    start: dict[str, float],
    max_nfev: int = 1500,
    impose: tuple[str, ...] = (),
    weight: float = 10.0,
) -> LsqResult:
    """Method lsq (module docstring): :func:`relaxed` on the goal-A
    constraints and those of :func:`_constraints` named in ``impose``, with
    the hinge ``weight``, then :func:`periodic_point`."""
    pb = problem()
    t0 = time.perf_counter()
    n0 = pb.strides
    named = {c.name: c for c in pb.constraints}
    imposed = (*goal_a(Thumper().mu), *(named[n] for n in impose))
    values = relaxed(pb, start, imposed, weight=weight, max_nfev=max_nfev)
    values, per = periodic_point(pb, values)
    st = pb.stride(values)
    return LsqResult(values, st, per, pb.strides - n0, time.perf_counter() - t0,
                     "relaxed least squares, then periodicity on the section point")  # fmt: skip


def stage(text: str) -> tuple[float, float | None, float | None, float | None]:
    """A stage of :func:`continuation` from ``SPEED:FRICTION:FLOOR[:PITCH]``
    (``-`` or no PITCH: that constraint not imposed)."""
    parts = text.split(":")
    if len(parts) not in (3, 4) or parts[0] == "-":
        raise argparse.ArgumentTypeError(f"a stage is SPEED:FRICTION:FLOOR[:PITCH], got {text!r}")
    speed, friction, floor, pitch = (None if p == "-" else float(p) for p in (*parts, "-")[:4])
    return speed, friction, floor, pitch


# the stage of every step from data/thumper-seed2.json to data/thumper-continuation.json
# (seed2's note gives the stages that made it from the stored orbit; run in one go
# from there, all at rtol 1e-12 with 1000 evaluations a stage, they end 2e-2 from
# periodic; seed3's and seed4's notes give the steps after seed2)
STAGES = ("1.23:0.7:-",)


def continuation(
    start: dict[str, float],
    stages: tuple[tuple[float, float | None, float | None, float | None], ...],
    max_nfev: int = 600,
    weight: float = 10.0,
    rtol: float = 1e-12,
    ties: tuple[str, ...] = (),
    headroom: float = 0.0,
    n_samples: int = N_SAMPLES,
) -> LsqResult:
    """Continuation in the gait's targets: for each stage (speed, friction
    coefficient, stop floor), :func:`relaxed` on goal A, the gait constraint
    with that speed, the friction cone with that coefficient and the stop's
    torque ≥ that floor (None: not imposed), and the ``ties`` named (keys of
    :data:`TIES`: :func:`compression_tie`, :func:`flight_tie`), with ``headroom``
    of the torque limits kept free (:func:`torque_limits`), from the last stage's orbit,
    then :func:`periodic_point`; strides at ``rtol`` (1e-12: finite
    differences of 1e-7 see the map, not the integration's noise). The last
    point is closed by :func:`newton_point` at the record's tolerance
    (:func:`problem`'s rtol 1e-10)."""
    design = problem(n_samples=n_samples)
    design.rtol, design.atol = rtol, 0.1 * rtol
    check = problem(n_samples=n_samples)
    t0 = time.perf_counter()
    mu = Thumper().mu
    values = dict(start)
    for speed, friction, floor, pitch in stages:
        imposed = (*goal_a(mu, headroom), gait(speed))
        imposed += () if friction is None else (friction_cone(friction),)
        imposed += () if floor is None else (stop_pushes(floor),)
        imposed += () if pitch is None else (pitch_range(pitch),)
        imposed += tuple(TIES[name]() for name in ties)
        values = relaxed(design, values, imposed, weight=weight, max_nfev=max_nfev)
        values, per = periodic_point(design, values)
        st = _stride(design, values)
        if st is not None:
            m = margins(st)
            print(f"stage {speed}:{friction}:{floor}:{pitch}: max |P(x) - x| {per:.2e}, "
                  f"speed {m['speed - 1.25 m/s'] + SPEED:.4f}, friction {m['friction cone']:.4f}, "
                  f"stop {m['stop pushes']:.4f}, lift-off in sd {m['lift-off in sd']:.4f}, "
                  f"pitch range {np.ptp(st.samples['q_Tor']):.4f}, "
                  f"{time.perf_counter() - t0:.0f} s",
                  file=sys.stderr, flush=True)  # fmt: skip
    values, per = newton_point(check, values)
    st = check.stride(values)
    n = design.strides + check.strides
    return LsqResult(values, st, per, n, time.perf_counter() - t0,
                     "continuation in the gait's targets (relaxed least squares, periodicity "
                     "on the section point per stage), then Newton on the section point",
                     method="continuation")  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m hopsim.studies.thumper_orbit")
    ap.add_argument("--method", choices=("slsqp", "lsq", "continuation"), default="slsqp")
    ap.add_argument("--max-iter", type=int, default=300, help="slsqp iterations, lsq evaluations")
    ap.add_argument("--tol", type=float, default=1e-9)
    ap.add_argument("--start", help="a JSON record whose values start the search")
    ap.add_argument("--impose", nargs="*", default=[], choices=IMPOSABLE,
                    help="lsq: constraints imposed besides goal A's")  # fmt: skip
    ap.add_argument("--weight", type=float, default=10.0, help="lsq: the hinge weight W")
    ap.add_argument(
        "--stages",
        nargs="+",
        type=stage,
        default=[stage(t) for t in STAGES],
        help="continuation: SPEED:FRICTION:FLOOR[:PITCH] per stage ('-': not imposed)",
    )
    ap.add_argument("--tie", nargs="*", default=[], choices=tuple(TIES),
                    help="continuation: tie θ̄_mLS^min to the maximum compression "
                    f"(compression), ℓ^max to {FLIGHT_FRACTION} of the flight distance "
                    "(flight)")  # fmt: skip
    ap.add_argument("--headroom", type=float, default=0.0,
                    help="continuation: the fraction of each motor's limit kept free")  # fmt: skip
    ap.add_argument(
        "--samples",
        type=int,
        default=N_SAMPLES,
        help="continuation: samples of a stride the constraints are checked on",
    )
    ap.add_argument("--out", help="the record's path (default: the stored orbit's)")
    args = ap.parse_args(argv)
    start = json.loads(Path(args.start).read_text())["values"] if args.start else None
    command = "python -m hopsim.studies.thumper_orbit " + " ".join(
        sys.argv[1:] if argv is None else argv
    )
    if args.method == "lsq":
        result = lsq({**START, **(start or {})}, args.max_iter, tuple(args.impose), args.weight)
    elif args.method == "continuation":
        result = continuation({**START, **(start or {})}, tuple(args.stages), args.max_iter,
                              args.weight, ties=tuple(args.tie), headroom=args.headroom,
                              n_samples=args.samples)  # fmt: skip
    else:
        result = optimise(problem(start), "SLSQP", max_iter=args.max_iter, tol=args.tol)
    out = Path(args.out) if args.out else DATA / f"{NAME}.json"
    rec = record(result, command.strip(), out.stem)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(rec, indent=2) + "\n")
    print(json.dumps({k: v for k, v in rec.items() if k != "values"}, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
