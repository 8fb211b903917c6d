"""Thumper under the compliant HZD controller on its stored nominal orbit
or the continuation's (:mod:`.thumper_orbit`, :data:`ORBITS`): the
multipliers (6.80) with β fixed and with the outer loop
(:mod:`.thumper_outer_loop`), the recovery from the perturbation (6.81),
Poulakakis (2009) §6.7, Figs. 6.12–6.16, and the largest fraction of it
rejected (:func:`largest_rejected`).

**The perturbation** (6.81) is P's, on the state just before a touchdown of
the orbit, x_f⁻: +2° on q_LA, q_LS and q_Tor, +10°/s on their rates, +0.1 m/s
on ẋ_cm and ẏ_cm; the motor follows the leg shape on its stop (q_mLS = μ
q_LS, q̇_mLS = μ q̇_LS, the flight constraint (5.18)) and y_cm is moved so
that the toe is on the ground (P_NOTES H8). The touchdown impact Δ_f→s then
gives the point on the closed loop's touchdown section the run starts from.

**Errors at touchdown** (Fig. 6.12): the torso pitch q_Tor and the forward
speed ẋ_cm just before each touchdown, minus the orbit's. The recovery
``strides`` is the first touchdown k after which both stay within 1 % of
their values at the perturbed touchdown (our reading of P's "converge").

**Stance checks**: F^N and |F^T|/F^N over every stance sample (the ratio
inside stance, not at its first and last samples, as the orbit design; and
``max_friction_ratio_core``, outside the first and last 5 % of each stance,
:data:`CONE_EDGE`: P_NOTES H9 reads Fig. 6.15 as within 0.7 "except at the
very start and end of stance", 9–11 ms of our stances);
the motor torques over the whole run; the torso pitch peak to peak
(Fig. 6.14, P about 10°) and the fraction of samples with a motor at or
beyond its limit. The runs disable the stop's release and the friction
cone as ends of a run, as the orbit design does (the stand-in orbit leaves
both: :mod:`.thumper_orbit`); F^N reaching 0 is a lift-off
(below).

**Lift-off before the stop** (P §6.7 on Fig. 6.14: lift-off occurs when
either the spring deflection or F^N becomes zero, and "when liftoff occurs
with the spring compressed, the corresponding elastic energy is dissipated
into heat in the actuator", the flight then starting on the stop): the
model's ``unloaded`` lift-off (:mod:`hopsim.models.thumper.dynamics`), so
F^N reaching 0 in stance starts a flight instead of ending the run. Its
last stance sample has F^N = 0 to within the event location's rounding
(a few 1e-12 N): :data:`F_N_ROUNDING`. On the fast orbit with R = I and
saturated motors, the runs from 0.66 and 0.8 of (6.81), which ended as
contact lost without it, lift off so (twice, with θ_B down to −4.5e-3 rad,
and once) and then end at a touchdown whose impulse leaves the friction
cone. A stop that would have to pull in flight (``stop_releases``) stays
disabled here, as in the orbit design.

**Saturated motors** (``saturate``, our extension; P's law does not
saturate): u_LA held at its limit with u_LS keeping the motor output's
ÿ = v (:func:`hopsim.control.compliant_hzd.outputs.saturated`). On the
fast orbit this moves the largest fraction of (6.81) rejected within both
limits from 0.22 to 0.64, the same reach as without limits (0.66). Tried
and not kept (2026-12-25): the same projection along the second output's
line enforcing also the friction cone and F^N ≥ 0 in stance, or the stop's
torque ≥ 0 in flight (both affine in u): on the fast orbit itself, with
either, the torso pitches past horizontal in the second stride (0.64 s):
the orbits use what those constraints take, so they would have to be
designed with them.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..analysis.orbit_optimisation import lift_at_event
from ..control import close_loop
from ..control.compliant_hzd import CompliantHZD
from ..control.compliant_hzd.samples import phase_entry_error
from ..control.compliant_hzd.slots import SC
from ..hybrid.simulate import simulate
from ..hybrid.trajectory import Trajectory
from ..metrics import phase_spread
from ..models.generated import thumper_eqs as eqs
from ..models.thumper import Thumper
from ..models.thumper import dynamics as dyn
from ..params import ParameterError
from . import thumper_orbit as orbit
from .thumper_outer_loop import OuterLoop, design_outer_loop

DEG = math.pi / 180.0
PERTURBATION = {  # (6.81), on x_f⁻
    "q_LA": 2.0 * DEG, "q_LS": 2.0 * DEG, "q_Tor": 2.0 * DEG,
    "q_LAd": 10.0 * DEG, "q_LSd": 10.0 * DEG, "q_Tord": 10.0 * DEG,
    "x_cmd": 0.1, "y_cmd": 0.1,
}  # fmt: skip
DISABLE = ("stop_releases", "friction_cone")  # checked as values, not ends of a run
CONVERGED = 0.01  # 1 % of the error at the perturbed touchdown
F_N_ROUNDING = 1e-9  # N: F^N at an unloaded lift-off, zero up to the event's location
CONE_EDGE = 0.05  # P Fig. 6.15's "very start and end" of a stance: our reading, 5 % of it
ZERO = 1e-3  # |λ| below it counts as zero (central differences leave ~1e-4)
RTOL, ATOL = 1e-10, 1e-11
P_MULTIPLIERS = (0.79, -0.09, -0.09, 0.01, 0.0, 0.0, 0.0, 0.0)  # (6.80)
P_PITCH_PEAK_TO_PEAK_DEG = 10.0  # Fig. 6.14, "about"


@dataclass(frozen=True)
class Nominal:
    """The stored orbit: its record, its touchdown point, the state just
    before its touchdown (x_f⁻), the closed loop with β fixed and the
    outer-loop design at that point."""

    record: dict[str, Any]
    x_bar: np.ndarray
    x_minus: np.ndarray
    fixed: Any
    outer: OuterLoop

    def loop(self, outer_loop: bool, saturate: bool = False):
        """The closed loop, with the outer loop or with β fixed; with
        ``saturate``, the motors saturated at their limits
        (:meth:`~hopsim.control.compliant_hzd.CompliantHZD.with_saturation`)."""
        if not (outer_loop or saturate):
            return self.fixed
        controller = self.outer.controller if outer_loop else self.fixed.controller
        return close_loop(Thumper(), controller.with_saturation(saturate))


ORBITS = (orbit.NAME, "thumper-continuation")  # the orbits of data/ a run can start on


def outer_weights(R: Any) -> tuple[float, float, float]:
    """``R`` as the three dlqr weights on (β_s,Tor, β_s,mLS, β_f), each a
    finite positive number; a ParameterError says what to change."""
    ok = isinstance(R, list | tuple) and len(R) == 3
    if not (ok and all(isinstance(r, int | float) and math.isfinite(r) and r > 0 for r in R)):
        raise ParameterError(
            f"thumper: R is three positive weights on (beta_Tor, beta_mLS, beta_f), got {R!r}"
        )
    return float(R[0]), float(R[1]), float(R[2])


def nominal(name: str = orbit.NAME, R: tuple[float, float, float] | None = None) -> Nominal:
    """The orbit ``name`` of :data:`ORBITS` (default the stored one,
    ``thumper-nominal.json``), its x_f⁻ from one stride and its outer loop
    (Q = I; R = diag(``R``) on (β_s,Tor, β_s,mLS, β_f), default I)."""
    if name not in ORBITS:
        raise ParameterError(f"thumper: no orbit {name!r}; stored: {ORBITS}")
    record = json.loads((orbit.DATA / f"{name}.json").read_text())
    values = record["values"]
    x_bar = np.array([values[c] for c in orbit.SECTION])
    fixed = close_loop(Thumper(), CompliantHZD(**orbit.controller_values(values)))
    tr = _run(fixed, x_bar, 1, 0.0)
    x_minus = np.asarray(tr.events[-1].y_before[: len(Thumper().state_names)], dtype=float)
    weights = None if R is None else np.diag(outer_weights(R))
    outer = design_outer_loop(values, x_bar, R=weights, rtol=RTOL, atol=ATOL)
    return Nominal(record, x_bar, x_minus, fixed, outer)


def _run(loop, x: np.ndarray, touchdowns: int, dt_sample: float) -> Trajectory:
    """Strides of ``loop`` from the touchdown point ``x`` until the
    ``touchdowns``-th touchdown."""
    y0, z0 = lift_at_event(loop, loop.sections()["touchdown"], x)
    return run_from(loop, y0, z0, touchdowns, dt_sample)


def run_from(
    loop, y0: np.ndarray, z0, touchdowns: int, dt_sample: float, backend: str = "compiled"
) -> Trajectory:
    """Strides of ``loop`` from the lifted touchdown state ``y0`` (discrete
    states ``z0``) until the ``touchdowns``-th touchdown, at the studies'
    tolerances, on the engine ``backend``."""
    return simulate(loop, y0, z0=z0, phase="stance", stop_at="touchdown", stop_count=touchdowns,
                    t_end=60.0, dt_sample=dt_sample, rtol=RTOL, atol=ATOL, disable=DISABLE,
                    check_start=False, backend=backend)  # fmt: skip


def perturbed_point(nom: Nominal, delta: dict[str, float] = PERTURBATION) -> np.ndarray:
    """The touchdown-section point after the perturbed x_f⁻ (module docstring)."""
    plant = Thumper()
    names, p = plant.state_names, plant.pack()
    y = nom.x_minus.copy()
    for name, d in delta.items():
        y[names.index(name)] += d
    y[dyn.Q_MLS], y[dyn.N_Q + dyn.Q_MLS] = plant.mu * y[dyn.Q_LS], plant.mu * y[dyn.N_Q + dyn.Q_LS]
    y[dyn.Y_CM] -= eqs.toe_position(y[: dyn.N_Q], p)[1]
    after = np.empty_like(y)
    dyn.reset(dyn.TOUCHDOWN, 0.0, y, p, after)
    loop = nom.fixed  # the controller adds no continuous states: the plant's state is the loop's
    return loop.sections()["touchdown"].reduce(loop.state_names, after)


@dataclass(frozen=True)
class Recovery:
    """A run from a perturbed touchdown, its pitch and speed errors before
    each touchdown (:func:`touchdown_errors`) and its :func:`measure`."""

    traj: Trajectory
    errors: dict[str, np.ndarray]
    metrics: dict[str, float]


def recover(
    nom: Nominal, outer_loop: bool, strides: int, delta: dict[str, float] = PERTURBATION,
    dt_sample: float = 1e-3, saturate: bool = False,
) -> Recovery:  # fmt: skip
    """The run from :func:`perturbed_point` for ``strides`` strides and its
    measures (module docstring), with the motors saturated if ``saturate``."""
    loop = nom.loop(outer_loop, saturate)
    tr = _run(loop, perturbed_point(nom, delta), strides + 1, dt_sample)
    errors = touchdown_errors(tr, nom.x_minus)
    return Recovery(tr, errors, measure(tr, errors, delta))


def strides_to(errors: np.ndarray, bound: float) -> float:
    """The first index k from which on every |error| ≤ bound (NaN if none)."""
    ok = np.abs(errors) <= bound
    for k in range(len(ok)):
        if ok[k:].all():
            return float(k)
    return math.nan


def touchdown_errors(tr: Trajectory, x_ref: np.ndarray) -> dict[str, np.ndarray]:
    """q_Tor and ẋ_cm just before each touchdown of ``tr`` minus the orbit's
    (``x_ref``: :attr:`Nominal.x_minus`)."""
    names = tr.state_names
    before = tr.event_states("touchdown")
    i, j = names.index("q_Tor"), names.index("x_cmd")
    return {"pitch": before[:, i] - x_ref[i], "speed": before[:, j] - x_ref[j]}


def stance_position(t: np.ndarray, stance: np.ndarray) -> np.ndarray:
    """Each sample's place in its stance, (t − t_start)/(t_end − t_start)
    between the stance's first and last samples (NaN outside stance and in a
    stance of one sample)."""
    out = np.full(len(t), math.nan)
    bounds = np.flatnonzero(np.diff(np.concatenate([[0], stance.astype(int), [0]])))
    for first, stop in zip(bounds[::2], bounds[1::2], strict=True):  # stance = [first, stop)
        span = t[stop - 1] - t[first]
        if span > 0.0:
            out[first:stop] = (t[first:stop] - t[first]) / span
    return out


def measure(tr: Trajectory, e: dict[str, np.ndarray], delta: dict[str, float]) -> dict[str, float]:
    """Errors at touchdown ``e`` (:func:`touchdown_errors`), recovery
    strides (NaN without a perturbation or without convergence), stance
    checks and pitch range, and what Fig. 6.13 shows: the spread of β_LQR
    over the touchdowns' updates and the largest correction there."""
    d_pitch, d_speed = abs(delta.get("q_Tor", 0.0)), abs(delta.get("x_cmd", 0.0))
    k = math.nan
    if d_pitch > 0.0 and d_speed > 0.0:
        k = max(strides_to(e["pitch"], CONVERGED * d_pitch),
                strides_to(e["speed"], CONVERGED * d_speed))  # fmt: skip
    obs = tr.observables
    stance = tr.mode == dyn.STANCE
    edges = np.flatnonzero(np.diff(stance.astype(int)) != 0)
    inner = stance.copy()
    inner[edges] = inner[edges + 1] = False  # the first and last sample of each stance
    inner[0] = inner[-1] = False
    ratio = np.abs(obs["F_T"][inner]) / obs["F_N"][inner]
    position = stance_position(tr.t, stance)
    core = stance & (position > CONE_EDGE) & (position < 1.0 - CONE_EDGE)
    core_ratio = np.abs(obs["F_T"][core]) / obs["F_N"][core]
    q_tor = tr.y[:, tr.state_names.index("q_Tor")]
    limits = Thumper().params
    at_limit = (np.abs(obs["u_LA"]) >= limits.u_LA_max) | (np.abs(obs["u_LS"]) >= limits.u_LS_max)
    stop = obs["stop_torque"][~stance]  # the hard stop's torque on the motor, flight samples
    z_names = tr.model.discrete_names
    z_td = np.array([ev.z_after for ev in tr.events if ev.guard == "touchdown"])
    theta = -1.5 * math.pi + tr.x("q_LA") + tr.x("q_Tor")  # (6.3)
    held = stance & (tr.x("kappa") == SC) & (theta >= tr.x("theta_corr_end"))  # (6.63) on
    q_mlsd = tr.x("q_mLSd")
    drift = phase_spread(obs["p_Tor"], tr.mode, dyn.FLIGHT)

    def after_touchdowns(name: str, reduce) -> float:  # a discrete state after each update
        col = z_td[:, z_names.index(name)] if len(z_td) else np.empty(0)
        return float(reduce(col)) if col.size else math.nan

    return {
        "strides": k + 1.0,  # touchdowns after the perturbed one (NaN stays NaN)
        "completed": float(tr.outcome.ok),
        "touchdowns": float(len(e["pitch"])),
        "pitch_error_last_deg": float(e["pitch"][-1] / DEG) if len(e["pitch"]) else math.nan,
        "speed_error_last": float(e["speed"][-1]) if len(e["speed"]) else math.nan,
        "min_F_N": float(np.min(obs["F_N"][stance])),
        "max_friction_ratio": float(np.max(ratio)) if ratio.size else math.nan,
        "max_friction_ratio_core": float(np.max(core_ratio)) if core_ratio.size else math.nan,
        "max_abs_u_LA": float(np.max(np.abs(obs["u_LA"]))),
        "max_abs_u_LS": float(np.max(np.abs(obs["u_LS"]))),
        "at_limit_fraction": float(np.mean(at_limit)),  # a motor at or beyond its limit
        "pitch_peak_to_peak_deg": float((np.max(q_tor) - np.min(q_tor)) / DEG),
        # stances ended at F^N = 0 with the spring compressed (P §6.7, Fig. 6.14)
        "unloaded_liftoffs": float(sum(ev.guard == "unloaded" for ev in tr.events)),
        # the stop's torque on the motor in flight: < 0, the stop would have to
        # pull (the locked flight (5.16) assumes it pushes; stop_releases is off)
        "min_stop_torque": float(np.min(stop)) if stop.size else math.nan,
        # Fig. 6.13: the outer loop moves the lift-off values β_s,Tor and β_s,mLS
        # from stride to stride (6.73), and the correction polynomial deforms the
        # q_mLS constraint at touchdown by the motor's error there, α_corr,0 (6.61)
        "beta_Tor_spread_deg": after_touchdowns("beta_Tor_lqr", np.ptp) / DEG,
        "beta_mLS_spread": after_touchdowns("beta_mLS_lqr", np.ptp),
        "max_abs_correction": after_touchdowns("corr0", lambda c: np.max(np.abs(c))),
        # invariants: y = ẏ = 0 at every phase entry (P_NOTES H5); the angular
        # momentum about the COM kept in flight under the torques (G4); the
        # motor at rest in compression once the correction has brought it back
        # (6.63), so the spring's work is passive there (H3)
        "phase_entry_error": phase_entry_error(tr),
        "flight_momentum_drift": math.nan if drift is None else drift,
        "max_abs_motor_rate_held": float(np.max(np.abs(q_mlsd[held]))) if held.any() else math.nan,
    }


def multiplier_metrics(nom: Nominal) -> dict[str, float]:
    """|λ| of the linearised map with β fixed and with the outer loop,
    largest first, how many vanish and the rank of the rest."""
    out: dict[str, float] = {}
    for name, lam in (("fixed", nom.outer.fixed_beta_multipliers),
                      ("outer", nom.outer.multipliers)):  # fmt: skip
        for i, v in enumerate(lam):
            out[f"{name}_{i + 1}"] = float(v)
        out[f"{name}_max"] = float(lam[0])
        out[f"{name}_zeros"] = float(np.sum(lam < ZERO))
        out[f"{name}_rank"] = float(len(lam) - np.sum(lam < ZERO))
    return out


def rejected(run: Recovery, within_limits: bool = False) -> bool:
    """The run completed its strides, F^N ≥ 0 on every stance sample (to
    :data:`F_N_ROUNDING`) and both touchdown errors converged; with
    ``within_limits``, also both motor torques stayed within their limits
    (P §6.6) throughout. (F^N reaching zero in stance is a lift-off, and a
    stance that starts with the leg pulling ends the run as contact lost:
    the samples are read as well, for runs with the contact checks off.)"""
    m = run.metrics
    pushes = m["min_F_N"] >= -F_N_ROUNDING
    if not (bool(m["completed"]) and math.isfinite(m["strides"]) and pushes):
        return False
    limits = Thumper().params
    return not within_limits or (
        m["max_abs_u_LA"] <= limits.u_LA_max and m["max_abs_u_LS"] <= limits.u_LS_max
    )


def largest_rejected(
    nom: Nominal,
    outer_loop: bool,
    strides: int,
    steps: int = 6,
    within_limits: bool = False,
    saturate: bool = False,
) -> tuple[float, Recovery | None]:
    """The largest fraction s of (6.81) whose run :func:`rejected` (with
    ``within_limits``: the torques within the motor limits too; with
    ``saturate``, the motors saturated, so they are), by
    bisection on [0, 1] in ``steps`` halvings (s = 1 if the whole of it is),
    and that run (None if no fraction tried was): a measure of the closed
    loop's reach along P's perturbation, which our stand-in orbits do not
    reject whole. Bisection assumes the rejected fractions form an interval
    from 0; the runs it makes are the evidence, not a proof of it."""

    def attempt(s: float) -> Recovery:
        delta = {k: s * v for k, v in PERTURBATION.items()}
        return recover(nom, outer_loop, strides, delta, saturate=saturate)

    best: tuple[float, Recovery | None] = (0.0, None)
    whole = attempt(1.0)  # the perturbation (6.81) itself
    if rejected(whole, within_limits):
        return 1.0, whole
    lo, hi = 0.0, 1.0
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        r = attempt(mid)
        if rejected(r, within_limits):
            lo, best = mid, (mid, r)
        else:
            hi = mid
    return best


WEIGHTS = (0.3, 3.0, 30.0, 1e5)  # each r of R = diag(r1, r2, r3) in :func:`weight_sweep`


def weight_sweep(
    name: str,
    weights: tuple[tuple[float, ...], ...] = (WEIGHTS, WEIGHTS, WEIGHTS),
    strides: int = 60,
    saturate: bool = True,
) -> list[dict[str, Any]]:
    """The outer loop's dlqr weights R = diag(r1, r2, r3) on (β_s,Tor,
    β_s,mLS, β_f), each r_i from ``weights[i]`` (Q = I), on the orbit
    ``name``: for each, the largest fraction of (6.81) rejected within both
    motor limits (:func:`largest_rejected`, the motors saturated if
    ``saturate``), the strides that run needed and the largest |λ| with the
    outer loop; best first. A weight of 1e5 all but fixes that β."""
    rows = []
    grid = [(a, b, c) for a in weights[0] for b in weights[1] for c in weights[2]]
    for i, R in enumerate(grid, 1):
        nom = nominal(name, R=R)
        scale, run = largest_rejected(nom, True, strides, within_limits=True, saturate=saturate)
        rows.append({"R": R, "scale": scale, "outer_max": float(nom.outer.multipliers[0]),
                     "strides": None if run is None else run.metrics["strides"]})  # fmt: skip
        print(f"[{i}/{len(grid)}] R = diag{R}: {scale:.3f} of (6.81) rejected", flush=True)
    return sorted(rows, key=lambda r: -r["scale"])


def main(argv: list[str] | None = None) -> None:
    """``python -m hopsim.studies.thumper_recovery ORBIT [--r1 R ...] [--r2 R
    ...] [--r3 R ...] [--unsaturated]``: the weight sweep on ORBIT (each
    weight's values default to :data:`WEIGHTS`), as a table."""
    import argparse

    ap = argparse.ArgumentParser(description="the outer loop's dlqr weights against (6.81)")
    ap.add_argument("orbit", choices=ORBITS)
    for i, beta in enumerate(("beta_Tor", "beta_mLS", "beta_f"), 1):
        ap.add_argument(f"--r{i}", type=float, nargs="+", default=list(WEIGHTS),
                        help=f"the weights on {beta} to try")  # fmt: skip
    ap.add_argument(
        "--unsaturated",
        action="store_true",
        help="P's law (a run counts only with its torques within the limits)",
    )
    args = ap.parse_args(argv)
    weights = (tuple(args.r1), tuple(args.r2), tuple(args.r3))
    rows = weight_sweep(args.orbit, weights, saturate=not args.unsaturated)
    print(f"{'R':<28} {'fraction of (6.81)':>18} {'strides':>8} {'max |λ|':>8}")
    for r in rows:
        strides = "—" if r["strides"] is None else f"{r['strides']:.0f}"
        print(f"{r['R']!s:<28} {r['scale']:18.3f} {strides:>8} {r['outer_max']:8.3f}")


if __name__ == "__main__":
    main()
