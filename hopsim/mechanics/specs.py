"""Lagrangians of the generated models (:mod:`hopsim.mechanics.generate`).

Each function returns the :class:`LagrangianSpec` of one model, written like the
thesis section it follows; ``SPECS`` maps the generator's command-line names to
them.
"""

from __future__ import annotations

import sympy as sp

from .lagrange import LagrangianSpec, total_derivative


def aslip() -> LagrangianSpec:
    """ASLIP stance, Poulakakis (2009) §3.3: the flight Lagrangian (3.1),
    L_f = ½ m (ẋ_cm² + ẏ_cm²) + ½ J θ̇² − m g y_cm, with the toe pinned at the
    origin, i.e. the COM given by the constraint (3.6)

        x_cm = L cos θ − l sin(θ + φ),   y_cm = L sin θ + l cos(θ + φ),

    in the stance coordinates q_s = (l, φ, θ) (leg length, leg angle to the
    torso, torso pitch from +x). The leg force u1 does work on l and the hip
    torque u2 on φ, so B_s u = (u1, u2, 0) as in (3.7). The spring is no part of
    the Lagrangian (Remark 3.1): it is in u1 (P (4.79)). Points: the COM and
    the hip, both relative to the toe."""
    leg, phi, theta = q = sp.symbols("l phi theta", real=True)
    *_, thetad = qd = sp.symbols("ld phid thetad", real=True)
    m, J, L, g = params = sp.symbols("m J L g", positive=True)
    u1, u2 = inputs = sp.symbols("u1 u2", real=True)
    psi = theta + phi
    x_cm = L * sp.cos(theta) - leg * sp.sin(psi)  # (3.6)
    y_cm = L * sp.sin(theta) + leg * sp.cos(psi)
    xd_cm = total_derivative(x_cm, q, qd, (0, 0, 0))
    yd_cm = total_derivative(y_cm, q, qd, (0, 0, 0))
    T = m * (xd_cm**2 + yd_cm**2) / 2 + J * thetad**2 / 2  # (3.1)
    V = m * g * y_cm
    return LagrangianSpec(
        name="aslip",
        source="Poulakakis (2009) §3.3, eq. (3.1) with the constraint (3.6); compare (3.7)",
        spec="hopsim.mechanics.specs.aslip",
        q=q,
        qd=qd,
        params=params,
        T=T,
        V=V,
        inputs=inputs,
        Q=(u1, u2, sp.S.Zero),
        points={"com": (x_cm, y_cm), "hip": (-leg * sp.sin(psi), leg * sp.cos(psi))},
        module="hopsim.models.generated.aslip_eqs",
    )


SPECS = {"aslip": aslip}
