"""The compliant HZD controller's virtual constraints along a run, as
Poulakakis (2009) plots them: the controlled variables beside their desired
values (Fig. 6.7; Fig. 6.13 during a recovery) and the stance phase
variables s_Tor, s_mLS (Fig. 6.8), with the flight's s_f.

At every sample the controller's own outputs (:func:`.outputs.outputs`,
with the discrete states in force at that sample) give y = q_c − h^d(σ),
so the desired value is h^d = q_c − y: what the figures show is what the
law regulated, not a second implementation of the constraints.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ...jit import njit
from ...models.generated import thumper_eqs as eqs
from ...params import ParameterError
from .outputs import I_LS, I_MLS, I_TOR, I_X, configuration, leg_angle, outputs
from .slots import PH, SC, Q, Z

if TYPE_CHECKING:
    from ...hybrid.trajectory import Trajectory

NAMES = ("q_Tor", "q_mLS", "toe_x_rel", "q_LS")  # stance (6.2), then flight (6.14)
PHASE_VARIABLES = ("s_Tor", "s_mLS", "s_f")  # (6.6), (6.8), (6.15)


@njit(cache=True, error_model="numpy")
def constraint_samples(y, mode, z, p, at):
    """(q_c, h^d, s, e) at every sample (rows of ``y``, phases ``mode``,
    discrete states ``z`` by rows; ``p`` without the discrete states): q_c
    and h^d in the order of :data:`NAMES`, those of the other phase NaN;
    s in the order of :data:`PHASE_VARIABLES`, unclamped (s_mLS < 0 while
    the motor holds, s > 1 past β_s,set), NaN outside their phase and s_mLS
    NaN in compression, where the correction polynomial (6.51) in its own
    variable holds the motor and θ_mLS^min is not yet set; e the largest of
    |y| and |ẏ| of the phase's two outputs."""
    n, n_p = y.shape[0], p.shape[0]
    pz = np.empty(n_p + z.shape[1])
    pz[:n_p] = p
    qc = np.full((n, 4), np.nan)
    hd = np.full((n, 4), np.nan)
    s = np.full((n, 3), np.nan)
    err = np.empty(n)
    for i in range(n):
        pz[n_p:] = z[i]
        q, qd = configuration(y[i], at)
        out, rate = outputs(mode[i], q, qd, pz, at)[:2]
        err[i] = max(abs(out[0]), abs(out[1]), abs(rate[0]), abs(rate[1]))
        if mode[i] == at[PH.stance]:
            c0, c1, j = q[I_TOR], q[I_MLS], 0
            theta, top = leg_angle(q), pz[at[Z.beta_set]]
            lo_tor, lo_mls = pz[at[Z.theta_Tor_min]], pz[at[Z.theta_mLS_min]]
            s[i, 0] = (theta - lo_tor) / (top - lo_tor)
            if pz[at[Z.kappa]] != SC:  # θ_mLS^min is set at sc → si (6.66)
                s[i, 1] = (theta - lo_mls) / (top - lo_mls)
        else:
            c0, c1, j = eqs.toe_kinematics(q, qd, pz)[0][0] - q[I_X], q[I_LS], 2
            s[i, 2] = (q[I_X] - pz[at[Z.x_cm_f]]) / pz[at[Q.l_max]]
        qc[i, j], qc[i, j + 1] = c0, c1
        hd[i, j], hd[i, j + 1] = c0 - out[0], c1 - out[1]
    return qc, hd, s, err


def phase_entry_error(traj: Trajectory) -> float:
    """The largest |y| or |ẏ| just after any event's update of ``traj`` (P_NOTES
    H5: the inner loop (6.59)–(6.70) puts every phase entry on the zero
    dynamics, y = ẏ = 0); NaN for a run without events."""
    loop = _hzd_loop(traj, "phase_entry_error")
    if not traj.events:
        return float("nan")
    err = constraint_samples(
        np.array([e.y_after for e in traj.events]),
        np.array([traj.phase_names.index(e.phase_after) for e in traj.events], dtype=np.int64),
        np.array([e.z_after for e in traj.events]),
        loop.pack(),
        loop.layout,
    )[3]
    return float(np.max(err))


def _hzd_loop(traj: Trajectory, caller: str):
    """The closed loop of ``traj``, which must be Thumper's under the
    compliant HZD controller (a ParameterError from ``caller`` says so)."""
    loop = traj.model
    if getattr(getattr(loop, "controller", None), "name", None) != "compliant-hzd":
        got = getattr(loop, "name", loop)
        raise ParameterError(
            f"{caller}: pass a run of Thumper closed with the compliant HZD controller "
            f"(close_loop(Thumper(), CompliantHZD(...))), got one of {got!r}"
        )
    return loop


def constraints(traj: Trajectory) -> dict[str, np.ndarray]:
    """The virtual constraints of a run of Thumper under the compliant HZD
    controller, by name: each of :data:`NAMES` and its desired value
    (``NAME_d``), and the phase variables :data:`PHASE_VARIABLES`, NaN in
    the other phase (:func:`constraint_samples`)."""
    loop = _hzd_loop(traj, "constraints")
    qc, hd, s, _ = constraint_samples(
        np.ascontiguousarray(traj.y, dtype=float),
        np.ascontiguousarray(traj.mode, dtype=np.int64),
        np.ascontiguousarray(traj.z, dtype=float),
        loop.pack(),
        loop.layout,
    )
    out = {name: qc[:, k] for k, name in enumerate(NAMES)}
    out.update({f"{name}_d": hd[:, k] for k, name in enumerate(NAMES)})
    out.update({name: s[:, k] for k, name in enumerate(PHASE_VARIABLES)})
    return out
