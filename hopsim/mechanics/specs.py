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
        variational=True,
        motion_points=("com",),
        simplify="trigsimp",  # M and h reduce to P's (3.7) form
    )


def _thumper_bodies() -> dict:
    """Thumper's unconstrained model, Poulakakis (2009) §5.3.1, (5.6)–(5.15),
    in q_e = (q_LA, q_LS, q_mLS, q_Tor, x_cm, y_cm) with the conventions of
    THUMPER.md §1: angles clockwise-positive from the vertical, u(a) =
    (sin a, cos a); ψ = q_Tor + q_LA the leg angle, the thigh at ψ + q_LS and
    the shin at ψ − q_LS (absolute, as (5.7) needs: P_NOTES E9).

    Bodies relative to the hip: torso COM L_T u(q_Tor); thigh COM −c_Th
    u(ψ + q_LS); knee −d u(ψ + q_LS); shin COM knee − c_Sh u(ψ − q_LS); toe
    knee − d u(ψ − q_LS). The hip is placed so that the mass-weighted bodies
    have their centre at (x_cm, y_cm), so D_e = blkdiag(A(q_s), m I₂) (5.9).
    K_e = K^link + K^tr (5.7), K^tr = ½ q̇_trᵀ diag(J_LA, J_LS, J_mLS) q̇_tr on
    q_tr = (q_LA, q_LS, q_mLS), the pulley rates relative to the torso as in
    (B.3). V_e = m g y_cm + ½ k_T θ_B² with θ_B = μ1 q_LS − μ2 q_mLS
    (5.4), (5.10)–(5.11); the spring is unilateral (θ_B ≤ 0), which the model's
    phases enforce (stopper impact at θ_B = 0), not the Lagrangian. Inputs
    (5.14): u_LA through the rigid leg-angle path, n_LA u_LA on q_LA; u_LS on the
    motor shaft q_mLS.

    Returns the symbols, the energy parts and the points, for the full model
    and the two phase models built from it."""
    qla, qls, qmls, qtor, xcm, ycm = q = sp.symbols("q_LA q_LS q_mLS q_Tor x_cm y_cm", real=True)
    qd = sp.symbols("q_LAd q_LSd q_mLSd q_Tord x_cmd y_cmd", real=True)
    qlad, qlsd, qmlsd, qtord, _xcmd, _ycmd = qd
    params = sp.symbols(
        "m_Tor J_Tor L_T m_Th J_Th c_Th m_Sh J_Sh c_Sh d J_LA J_LS J_mLS k_T mu1 mu2 n_LA g",
        positive=True,
    )
    m_t, j_t, l_t, m_th, j_th, c_th, m_sh, j_sh, c_sh, d, j_la, j_ls, j_mls, k_t, mu1, mu2 = params[
        :16
    ]
    n_la, g = params[16:]
    u_la, u_ls = inputs = sp.symbols("u_LA u_LS", real=True)

    def unit(a):
        return sp.Matrix([sp.sin(a), sp.cos(a)])

    psi = qtor + qla
    r_tor = l_t * unit(qtor)
    r_th = -c_th * unit(psi + qls)
    r_knee = -d * unit(psi + qls)
    r_sh = r_knee - c_sh * unit(psi - qls)
    r_toe = r_knee - d * unit(psi - qls)
    m = m_t + m_th + m_sh
    hip = sp.Matrix([xcm, ycm]) - (m_t * r_tor + m_th * r_th + m_sh * r_sh) / m

    def vel(pos):
        return sp.Matrix([total_derivative(c, q, qd, (0,) * 6) for c in pos])

    def trans(mass, pos):
        v = vel(pos)
        return mass * (v[0] ** 2 + v[1] ** 2) / 2

    k_torso = trans(m_t, hip + r_tor) + j_t * qtord**2 / 2
    k_links = (
        trans(m_th, hip + r_th)
        + j_th * (qtord + qlad + qlsd) ** 2 / 2
        + trans(m_sh, hip + r_sh)
        + j_sh * (qtord + qlad - qlsd) ** 2 / 2
    )
    k_tr = (j_la * qlad**2 + j_ls * qlsd**2 + j_mls * qmlsd**2) / 2  # (B.3)
    theta_b = mu1 * qls - mu2 * qmls  # (5.4)
    return {
        "q": q,
        "qd": qd,
        "params": params,
        "inputs": inputs,
        "Q": (n_la * u_la, sp.S.Zero, u_ls, sp.S.Zero, sp.S.Zero, sp.S.Zero),
        "energies": {
            "torso": k_torso,
            "links": k_links,
            "transmission": k_tr,
            "spring": k_t * theta_b**2 / 2,  # (5.5)
            "gravity": m * g * ycm,
        },
        "points": {
            "toe": tuple(hip + r_toe),
            "hip": tuple(hip),
            "knee": tuple(hip + r_knee),
            "torso": tuple(hip + r_tor),
        },
    }


def _energy(b: dict, kind: str) -> sp.Expr:
    names = ("torso", "links", "transmission") if kind == "T" else ("spring", "gravity")
    return sum((b["energies"][n] for n in names), sp.S.Zero)


def thumper() -> LagrangianSpec:
    """Thumper's unconstrained 6-DOF model (:func:`_thumper_bodies`): the
    impacts and the phase constraints are solved on it."""
    b = _thumper_bodies()
    return LagrangianSpec(
        name="thumper",
        source="Poulakakis (2009) §5.3.1, eq. (5.6)-(5.15) with (5.1)-(5.5), App. B",
        spec="hopsim.mechanics.specs.thumper",
        q=b["q"],
        qd=b["qd"],
        params=b["params"],
        T=_energy(b, "T"),
        V=_energy(b, "V"),
        inputs=b["inputs"],
        Q=b["Q"],
        points=b["points"],
        module="hopsim.models.generated.thumper_eqs",
        simplify="product_to_sum",
        energies=b["energies"],
    )


def thumper_flight() -> LagrangianSpec:
    """Thumper in flight, Poulakakis (2009) §5.3.2, (5.16)–(5.33): the spring
    locked on its stop, θ_B = 0, i.e. q_mLS = μ q_LS with μ = μ1/μ2 (5.18),
    substituted into the full Lagrangian; 5 DOF r = (q_LA, q_LS, q_Tor, x_cm,
    y_cm). The inputs' generalized forces follow by virtual work: u_LS acts on
    q_mLS = μ q_LS, so on q_LS with μ u_LS."""
    b = _thumper_bodies()
    qla, qls, qmls, qtor, xcm, ycm = b["q"]
    qlad, qlsd, qmlsd, qtord, xcmd, ycmd = b["qd"]
    mu1, mu2 = b["params"][14:16]
    lock = {qmls: mu1 / mu2 * qls, qmlsd: mu1 / mu2 * qlsd}
    n_la_u_la, _, u_ls, *_ = b["Q"]
    return LagrangianSpec(
        name="thumper_flight",
        source="Poulakakis (2009) §5.3.2, eq. (5.16)-(5.33): the full model with (5.18)",
        spec="hopsim.mechanics.specs.thumper_flight",
        q=(qla, qls, qtor, xcm, ycm),
        qd=(qlad, qlsd, qtord, xcmd, ycmd),
        params=b["params"],
        T=_energy(b, "T").subs(lock),
        V=_energy(b, "V").subs(lock),
        inputs=b["inputs"],
        Q=(n_la_u_la, mu1 / mu2 * u_ls, sp.S.Zero, sp.S.Zero, sp.S.Zero),
        module="hopsim.models.generated.thumper_flight_eqs",
        simplify="product_to_sum",
    )


def thumper_stance() -> LagrangianSpec:
    """Thumper in stance, Poulakakis (2009) §5.3.3, (5.34)–(5.60): the toe
    pinned at the origin, so (x_cm, y_cm) = (x_cm, y_cm) − p_toe(q_e), a
    function of q_s = (q_LA, q_LS, q_mLS, q_Tor) alone, substituted into the
    full Lagrangian; 4 DOF. Point ``com``: the centre of mass relative to the
    toe (its acceleration gives the ground reaction m (ẍ_cm, ÿ_cm + g), the
    corrected (5.57))."""
    b = _thumper_bodies()
    q, qd = b["q"], b["qd"]
    qs, qsd = q[:4], qd[:4]
    xcm, ycm = q[4:]
    toe = b["points"]["toe"]
    com = (xcm - toe[0], ycm - toe[1])  # independent of (x_cm, y_cm): toe = (x_cm, y_cm) + f(q_s)
    com_rate = [total_derivative(c, qs, qsd, (0,) * 4) for c in com]
    pinned = {q[4]: com[0], q[5]: com[1], qd[4]: com_rate[0], qd[5]: com_rate[1]}
    return LagrangianSpec(
        name="thumper_stance",
        source="Poulakakis (2009) §5.3.3, eq. (5.34)-(5.60): the full model with the toe pinned",
        spec="hopsim.mechanics.specs.thumper_stance",
        q=qs,
        qd=qsd,
        params=b["params"],
        T=_energy(b, "T").subs(pinned),
        V=_energy(b, "V").subs(pinned),
        inputs=b["inputs"],
        Q=b["Q"][:4],
        points={"com": com},
        module="hopsim.models.generated.thumper_stance_eqs",
        simplify="product_to_sum",
        motion_points=("com",),
    )


SPECS = {
    "aslip": aslip,
    "thumper": thumper,
    "thumper_flight": thumper_flight,
    "thumper_stance": thumper_stance,
}
