"""The outer loop of Thumper's compliant HZD controller, Poulakakis (2009)
§6.5.2, eq. (6.73)–(6.76) and the multipliers (6.80): a discrete LQR on the
parameters β_LQR = (β_s,Tor, β_s,mLS, β_f), designed on our own linearised
return map of the closed loop with β fixed.

The map is the closed loop's ``touchdown`` section (TD⁺, seven coordinates,
:data:`~hopsim.control.compliant_hzd.slots.OUTER_COORDS`; P linearises at
x_f⁻ just before the impact, eight coordinates) with β_LQR as event inputs
set at that event. Its linearisation (P (6.50)), δx[k+1] = A δx[k] + B δβ[k],
comes by central differences; :func:`~hopsim.analysis.event_lqr.dlqr` gives
K for β = β̄ − K (x − x̄) (P's (6.73) with K of the opposite sign). What P's
structure predicts (P_NOTES H7): the inner loop is deadbeat, so with β fixed
A has rank ≤ 3 (at least four zero multipliers on our section, five on P's);
with the outer loop A − B K has rank ≤ 6 (at least one zero here, two on
P's).

The weights: Q = I and R = I by default; :func:`hopsim.studies.thumper_recovery.weight_sweep`
compares R = diag(r1, r2, r3) against (6.81). On the fast orbit, R =
diag(1e5, r2, 1e5), which leaves the correction to β_s,mLS (the energy
injected in stance) and all but fixes β_s,Tor and β_f, rejects the whole of
(6.81) within both motor limits with the motors saturated for 7 ≤ r2 ≤ 70
(0.97 of it for 5, 0.38 for 100: ``python -m
hopsim.studies.thumper_recovery thumper-continuation --r1 1e5 --r2 3 5 7 10
20 30 50 70 100 --r3 1e5``); with r2 = 20, 13 strides to 1 %, |λ| 0.62, 0.56, 0.56 and
four zeros, unsaturated 11 strides with u_LA up to 44 N m: scenario
``thumper-fast-recovery``. Near the edge:
an LQR on β_s,mLS alone (the other two fixed) with the weight 10 or 30
rejects the whole, with 3 or 100 only 0.86 or 0.41 of it; 1e4 in place of
1e5 on the other two fails in the first stance. On the stored orbit the
best of those weights reach 0.78 of it (39 strides).

Why the whole of (6.81) is out of reach on the fast orbit with R = I
(``thumper-continuation``; 2026-12-25): the linearisation predicts the next
touchdown point to a few per cent at 0.01 of (6.81) (with the outer loop and
with β fixed), but at the whole of it the motor's rate q̇_mLS at the next
touchdown is 40 times the linear prediction, and 23 ms into that stance
the ground would have to pull on the toe (F^N < 0).
The outer loop's first correction is what carries the first stride off:
β moves by (0.16, 0.07, 0.06) rad and the stride lands 13.7° off in pitch
and 0.54 m/s in speed, against 1.4° and 0.31 m/s with β fixed (which then
loses contact within three strides). Other weights barely move the reach
(the largest fraction rejected, 60 strides, and within both torque
limits): Q = I, R = I 0.66 and 0.22; Q by the inverse squares of (6.81)'s
own sizes (Bryson's rule) 0.70 and 0.25; R = 10 I 0.66–0.70; with the gain
K scaled by 0.7, 0.5 or 0.3, 0.66 of (6.81) is no longer rejected (F^N
turns negative in stance; from the whole with 0.5 K or 0.3 K, the maximum
compression comes after β_s,set). A sweep of R over diag(r1, r2, r3),
each r in (0.3, 3, 30) (27 designs, 34 s): 0.66–0.70 and 0.19–0.22. What
binds within the limits is u_LA, not the outer loop's weights: on 0.5 of
(6.81) it peaks at 81 N m (limit 32.8) 30–50 ms into the second stance,
swinging to −71 N m within 15 ms, while the torso follows its stance
constraint from the touchdown state to the new β_s,Tor; at 0.2 of (6.81)
it is 31 N m with the outer loop and 98 N m with β fixed (which then loses
contact), against 25.5 N m on the orbit. An orbit with more of the motors'
limits free (``--headroom 0.35`` from the fast orbit, 174 s: |u_LA| ≤ 20.7
N m, |u_LS| ≤ 28.1 N m, 1.26 m/s) moves the reach within the limits from
0.22 to 0.25 only (0.63 with any torque): not stored. Saturating the motors
(``saturate``, 2026-12-25) brings the reach within the limits to 0.64 on
the fast orbit and 0.33 on the stored one, where β fixed (stable there)
reaches 0.66; bounding the outer loop's correction |β − β̄| (0.01–0.1, a
trial) lowers it to 0.06–0.36. What stops the whole of (6.81) is the stance
timing: with θ sweeping faster the injection ends while the COM still
falls, and the next flight is too short for the leg's swing
(``thumper-recovery``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analysis.event_lqr import EventLQR, design_event_lqr
from ..analysis.return_map import ReturnMap
from ..control import close_loop
from ..control.compliant_hzd import CompliantHZD
from ..control.compliant_hzd.slots import OUTER_INPUTS
from ..models.thumper import Thumper
from .thumper_orbit import DISABLE, controller_values  # the strides of the orbit design


@dataclass(frozen=True)
class OuterLoop:
    """An outer-loop design: the LQR (A, B, K, multipliers) and the
    controller that applies it."""

    design: EventLQR
    controller: CompliantHZD

    @property
    def fixed_beta_multipliers(self) -> np.ndarray:
        """|λ| of A (β fixed), largest first."""
        return np.abs(self.design.open_loop_multipliers)

    @property
    def multipliers(self) -> np.ndarray:
        """|λ| of A − B K (with the outer loop), largest first."""
        return np.abs(self.design.multipliers)


def design_outer_loop(
    values: dict[str, float],
    x_bar: np.ndarray,
    Q: np.ndarray | None = None,
    R: np.ndarray | None = None,
    rtol: float = 1e-11,
    atol: float = 1e-12,
) -> OuterLoop:
    """The discrete LQR of (6.73) for the design ``values`` (the controller's
    parameters, as :func:`hopsim.studies.thumper_orbit.controller_values`
    reads them) at the touchdown point ``x_bar`` (a fixed point of its map);
    ``Q``, ``R`` default to identities."""
    base = CompliantHZD(**controller_values(values))
    loop = close_loop(Thumper(), base)
    sec = loop.sections()["touchdown"]
    z0 = loop.discrete_state(sec.lift(loop.state_names, np.asarray(x_bar, dtype=float)))
    rmap = ReturnMap(
        loop, sec, rtol=rtol, atol=atol, inputs=OUTER_INPUTS, z0=z0, disable=DISABLE
    )  # z0: the discrete states of x̄'s update (the default lift of 0 has θ̇ = 0)
    design = design_event_lqr(rmap, x_bar, Q=Q, R=R, method="fd")
    return OuterLoop(design, base.with_outer_loop(design))
