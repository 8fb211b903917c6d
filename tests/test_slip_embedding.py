"""The SLIP-embedding controller of Poulakakis (2009) §4.3–4.4 on the ASLIP.

Pointwise: the decoupling (4.35), θ̈ = v^ε for any u1 under (4.42), the
Frobenius coordinates (4.40)–(4.41) with E3's sign, g_z (4.55) with E4's
denominator, and on Z the identity (4.64) (the COM acceleration is the
ES-SLIP's), θ̈ = 0, the ground force through the COM, u1 = cos χ F_ES-SLIP
(4.65), u2 = u2* (4.36). Along runs: the COM equals the ES-SLIP's over 10
strides for three ε and two parameter sets (P_NOTES C2, the central claim),
the pitch error follows η̇ = A(ε) η (4.49) off Z, the energy law holds along
the closed-loop stance, hybrid invariance (Lemma 4.13) with (4.67)–(4.68) and
the enlarged rule (4.75)–(4.76), compiled against reference engine. The
closed-loop return map on P's 5-dim lift-off section has the ES-SLIP's three
multipliers plus two pitch multipliers that vanish as ε → 0 (Cor. 4.4).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

from hopsim import simulate
from hopsim.analysis.fixed_points import find_fixed_point
from hopsim.analysis.return_map import ReturnMap
from hopsim.analysis.stability import jacobian
from hopsim.control import CONTROLLERS, close_loop
from hopsim.control import slip_embedding as se
from hopsim.control.slip_embedding import SLIPEmbedding
from hopsim.hybrid.outcomes import Status
from hopsim.models import aslip as a
from hopsim.models import es_slip as es
from hopsim.models.aslip import ASLIP
from hopsim.params import ParameterError

TIGHT = {"rtol": 1e-12, "atol": 1e-13}
XD_BAR = 2.402410503915
# two parameter sets: the nominal one (an upright torso, the ES-SLIP of
# hopsim.models.es_slip), and another plant and target (a leaning torso, a
# softer pretensioned spring, another touchdown angle); the identity (4.64)
# holds for any of them (P_NOTES C2: inputs I)
SETS = {
    "nominal": ({"r0": 1.15}, {}),
    "leaning": (
        {"r0": 1.1, "L": 0.2, "J": 1.5, "m": 30.0},
        {"theta_bar": math.pi / 2 - 0.08, "k": 9000.0, "dr": 0.03, "psi_bar": 0.25,
         "E_bar": 420.0, "xd_bar": 2.0, "K_E": 1.0, "K_xd": 0.15},
    ),
}  # fmt: skip


def embedding(which: str = "nominal", **gains: float):
    """(plant, controller, target ES-SLIP, closed loop) of a parameter set."""
    plant_changes, target = SETS[which]
    plant = ASLIP(unloaded_liftoff=0.0, **plant_changes)
    ctrl = SLIPEmbedding.for_plant(plant, **{**target, **gains})
    return plant, ctrl, ctrl.target(plant), close_loop(plant, ctrl)


def inputs(loop, y):
    """(u1ᵃ, u2) of the stance law at the ASLIP state ``y``."""
    q = np.concatenate([loop.pack(), [0.0]])
    return se.law(a.STANCE, 0.0, y, q, loop.layout)


def accelerations(plant, y, u1, u2):
    """(l̈, φ̈, θ̈) of the ASLIP (3.7) with total leg force u1 and hip torque u2."""
    p = plant.pack()
    u1a = u1 - p[a.P_KA] * (p[a.P_LNAT] - y[a.LEG])
    return np.array(a.stance_accelerations(y, p, u1a, u2))


def random_stance_states(plant, n=20, theta=None, seed=1):
    """Stance states near upright running; with ``theta`` on Z (θ = theta, θ̇ = 0)."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        on_z = theta is not None
        th = theta if on_z else math.pi / 2 + rng.uniform(-0.2, 0.2)
        thd = 0.0 if on_z else rng.uniform(-1.0, 1.0)
        psi = rng.uniform(-0.3, 0.3)
        out.append(plant.stance_state(rng.uniform(0.7, 0.9), psi - th, th, rng.uniform(-1, 1),
                                      rng.uniform(-3, 3), thd))  # fmt: skip
    return out


def test_registered_and_refuses_the_open_loop_liftoff():
    assert CONTROLLERS["slip-embedding"] is SLIPEmbedding
    with pytest.raises(ParameterError, match="unloaded_liftoff=0"):
        SLIPEmbedding.for_plant(ASLIP())
    with pytest.raises(ParameterError, match="unknown target"):
        SLIPEmbedding.for_plant(ASLIP(unloaded_liftoff=0.0), kappa=1.0)
    ctrl = SLIPEmbedding.for_plant(ASLIP(unloaded_liftoff=0.0))
    assert (ctrl.params["K_P"], ctrl.params["K_V"], ctrl.params["eps"]) == (
        300.0, 2.0 * math.sqrt(300.0), 1.2)  # fmt: skip  # P §4.6


def test_decoupling_and_pitch_input_for_any_leg_force():
    """(4.35): θ̈ = L_g1 L_f h u1 + L_g2 L_f h u2 (L_f² h = 0); with u2 of (4.42)
    θ̈ = v^ε whatever u1 is."""
    plant, ctrl, _, _ = embedding()
    pr, c = plant.params, ctrl.params
    rng = np.random.default_rng(2)
    for y in random_stance_states(plant):
        u1, u2 = rng.uniform(-500, 1500), rng.uniform(-50, 50)
        a1, a2 = se.decoupling(y[a.LEG], y[a.PHI], pr.J, pr.L)
        assert accelerations(plant, y, u1, u2)[2] == pytest.approx(a1 * u1 + a2 * u2, abs=1e-9)
        u2 = se.hip_torque(u1, y[a.LEG], y[a.PHI], y[a.TH], y[a.DTH], pr.J, pr.L,
                           c["theta_bar"], c["K_P"], c["K_V"], c["eps"])  # fmt: skip
        v = se.pitch_input(y[a.TH], y[a.DTH], c["theta_bar"], c["K_P"], c["K_V"], c["eps"])
        assert accelerations(plant, y, u1, u2)[2] == pytest.approx(v, abs=1e-9 * (1 + abs(v)))


def _gamma_rates(plant, y, u2, bracket_sign):
    """(γ̇1, γ̇2) parts that depend on the inputs: c(q) · q̈ for γ = c(q) · q̇."""
    pr = plant.params
    leg, phi = y[a.LEG], y[a.PHI]
    qdd = accelerations(plant, y, 500.0, u2)
    s = math.sin(phi)
    # E3's bracket; (4.41) as printed, −1 + L sin φ / l + J/(m l (L sin φ − l)), is its negative
    bracket = bracket_sign * (1.0 - pr.L * s / leg + pr.J / (pr.m * leg * (leg - pr.L * s)))
    return qdd[0] + pr.L * math.cos(phi) * qdd[2], qdd[1] + bracket * qdd[2]


def test_frobenius_coordinates_with_E3_sign():
    """Lemma 4.9 part 3: L_g2 γ1 = L_g2 γ2 = 0 with γ2's bracket of P_NOTES E3;
    the printed (4.41) gives L_g2 γ2 ≠ 0. The coordinates of
    :func:`zero_dynamics_coordinates` are E3's."""
    plant, _, _, _ = embedding()
    pr = plant.params
    for y in random_stance_states(plant, n=5):
        g1a, g2a = _gamma_rates(plant, y, 0.0, +1)
        g1b, g2b = _gamma_rates(plant, y, 10.0, +1)
        assert g1b - g1a == pytest.approx(0.0, abs=1e-10)
        assert g2b - g2a == pytest.approx(0.0, abs=1e-10)
        _, p2a = _gamma_rates(plant, y, 0.0, -1)
        _, p2b = _gamma_rates(plant, y, 10.0, -1)
        assert abs(p2b - p2a) > 1e-3
        z = se.zero_dynamics_coordinates(y[a.LEG], y[a.PHI], 0.0, 0.0, 1.0, pr.m, pr.J, pr.L)
        s = math.sin(y[a.PHI])
        assert z[3] == pytest.approx(
            1 - pr.L * s / y[a.LEG] + pr.J / (pr.m * y[a.LEG] * (y[a.LEG] - pr.L * s))
        )


def test_restriction_input_vector_is_E4s():
    """(4.53)–(4.55): on Z under u2* the leg force u1 enters φ̈ with
    L cos z2 / (m z1 (L sin z2 − z1)) (P_NOTES E4), not the printed
    L cos z2 / (m z1 (L cos z2 − z1)); l̈ with 1/m."""
    plant, ctrl, _, _ = embedding()
    pr = plant.params
    for y in random_stance_states(plant, n=5, theta=math.pi / 2):
        leg, phi = y[a.LEG], y[a.PHI]

        def qdd(u1, y=y, leg=leg, phi=phi):
            u2 = se.hip_torque(u1, leg, phi, y[a.TH], 0.0, pr.J, pr.L, ctrl.params["theta_bar"],
                               300.0, 30.0, 1.0)  # fmt: skip
            return accelerations(plant, y, u1, u2)

        d = (qdd(100.0) - qdd(0.0)) / 100.0
        corrected = pr.L * math.cos(phi) / (pr.m * leg * (pr.L * math.sin(phi) - leg))
        printed = pr.L * math.cos(phi) / (pr.m * leg * (pr.L * math.cos(phi) - leg))
        assert d[0] == pytest.approx(1.0 / pr.m, rel=1e-9)
        assert d[1] == pytest.approx(corrected, rel=1e-8)
        assert abs(d[1] - printed) > 0.1 * abs(corrected)
        assert d[2] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("which", sorted(SETS))
def test_identity_4_64_pointwise_on_Z(which):
    """On Z the closed-loop ASLIP's COM acceleration is the ES-SLIP's (4.17) at
    the same COM state, θ̈ = 0, the ground force passes through the COM with
    magnitude F_ES-SLIP, u1 = cos χ F_ES-SLIP (4.65) and u2 = u2* (4.36)."""
    plant, ctrl, target, loop = embedding(which)
    p, pt = plant.pack(), target.pack()
    theta_bar = ctrl.params["theta_bar"]
    L = plant.params.L
    for y in random_stance_states(plant, theta=theta_bar):
        u1a, u2 = inputs(loop, y)
        dy = np.zeros(10)
        a.dynamics(a.STANCE, 0.0, y, p, (u1a, u2), dy)
        assert dy[a.DTH] == pytest.approx(0.0, abs=1e-11)
        # the ES-SLIP at the same COM state, the toe where the ASLIP's is
        f_t, f_n = a.ground_reaction(y, p, u1a, u2)
        x_toe = y[a.X] - L * math.cos(theta_bar) + y[a.LEG] * math.sin(theta_bar + y[a.PHI])
        rx, ry = y[a.X] - x_toe, y[a.Y]
        r = math.hypot(rx, ry)
        al = math.atan2(-rx, ry)
        rd = (rx * y[a.DX] + ry * y[a.DY]) / r
        ald = -(ry * y[a.DX] - rx * y[a.DY]) / (r * r)
        ys = np.array([y[a.X], y[a.DX], y[a.Y], y[a.DY], al, ald, r, rd])
        ds = np.zeros(8)
        es.vector_field(es.STANCE, 0.0, ys, pt, ds)
        scale = 1.0 + np.max(np.abs(ds))
        assert dy[a.DX] == pytest.approx(ds[es.DXC], abs=1e-12 * scale)
        assert dy[a.DY] == pytest.approx(ds[es.DZC], abs=1e-12 * scale)
        F = es.leg_force(ys, pt)
        assert f_t * ry - f_n * rx == pytest.approx(0.0, abs=1e-10 * abs(F))  # through the COM
        assert math.hypot(f_t, f_n) == pytest.approx(abs(F), rel=1e-12)
        u1 = u1a + p[a.P_KA] * (p[a.P_LNAT] - y[a.LEG])
        s = math.sin(y[a.PHI])
        leg = y[a.LEG]
        assert u1 == pytest.approx((leg - L * s) / r * F, rel=1e-12)
        assert u2 == pytest.approx(L * leg * math.cos(y[a.PHI]) * u1 / (L * s - leg), rel=1e-10)


def events(traj, kinds=("touchdown", "liftoff")):
    return [e for e in traj.events if e.guard in kinds]


def paired(target, loop, plant, ctrl, y_target, strides):
    """The ES-SLIP and the closed-loop ASLIP from the same COM state on Z."""
    y_aslip = ctrl.embedded_state(plant, y_target, "flight")
    kw = {"phase": "flight", "stop_at": "liftoff", "stop_count": strides, "t_end": 30.0,
          "dt_sample": 2e-3, **TIGHT}  # fmt: skip
    return simulate(target, y_target, **kw), simulate(loop, y_aslip, **kw)


@pytest.mark.parametrize("which", sorted(SETS))
@pytest.mark.parametrize("eps", [0.5, 1.2, 3.0])
def test_com_equals_the_es_slip_over_ten_strides(which, eps):
    """P (4.64), Lemma 4.10, Lemma 4.13, the central claim (P_NOTES C2): from
    the same state on Z the closed-loop ASLIP's COM is the ES-SLIP's to
    ≤ 1e-9 m over 10 strides, with the same touchdown and lift-off times, and
    the torso stays at θ̄ (θ̈ ≡ 0 on Z), for every ε."""
    plant, ctrl, target, loop = embedding(which, eps=eps)
    start = target.flight_state(ctrl.params["xd_bar"] + 0.1, 1.2, 0.6)  # off the gait
    ref, run = paired(target, loop, plant, ctrl, start, 10)
    assert ref.outcome.ok and run.outcome.ok
    assert len(run.events_of("liftoff")) == 10
    t, i, j = np.intersect1d(ref.t, run.t, return_indices=True)
    assert len(t) > 0.9 * len(ref.t)
    assert np.max(np.abs(ref.x("x_c")[i] - run.x("x_cm")[j])) <= 1e-9
    assert np.max(np.abs(ref.x("z_c")[i] - run.x("y_cm")[j])) <= 1e-9
    assert np.max(np.abs(ref.x("xd_c")[i] - run.x("xd_cm")[j])) <= 1e-8
    assert [e.guard for e in events(ref)] == [e.guard for e in events(run)]
    for e, f in zip(events(ref), events(run), strict=True):
        assert abs(e.t - f.t) <= 1e-9
    assert np.max(np.abs(run.x("theta") - ctrl.params["theta_bar"])) <= 1e-9
    assert np.max(np.abs(run.x("thetad"))) <= 1e-8


def test_pitch_error_follows_the_linear_ode_off_Z():
    """(4.47), (4.49): from θ − θ̄ = 0.03, θ̇ = 0.5 at touchdown the pitch error
    is the solution of η̇ = A(ε) η through the stance (K_V = 2√K_P: critically
    damped, ω = √K_P/ε), while u1 is the ES-SLIP's projected force (nothing in
    it cancels the pitch)."""
    for eps in (0.6, 1.2):
        plant, ctrl, _, loop = embedding(eps=eps)
        th0, w0 = math.pi / 2 + 0.03, 0.5
        y0 = plant.stance_state(0.88, 0.15 - th0, th0, -0.5, -2.0, w0)
        traj = simulate(loop, y0, phase="stance", stop_at="liftoff", t_end=2.0,
                        dt_sample=1e-3, **TIGHT)  # fmt: skip
        st = traj.mode == a.STANCE
        t = traj.t[st]
        om = math.sqrt(ctrl.params["K_P"]) / eps
        eta = (0.03 + (w0 + om * 0.03) * t) * np.exp(-om * t)
        assert t[-1] > 0.1
        np.testing.assert_allclose(traj.x("theta")[st] - math.pi / 2, eta, atol=1e-10)
        assert np.ptp(traj.observables["u1"][st]) > 100.0


def target_energy(run, ctrl, target):
    """E(z) of (4.61) along the closed-loop run (θ̇ = 0 on Z), the toe–COM
    distance r and its rate ṙ."""
    pr, c = target.params, ctrl.params
    obs = run.observables
    rx, ry = run.x("x_cm") - obs["x_foot"], run.x("y_cm") - obs["z_foot"]
    r = np.hypot(rx, ry)
    rd = (rx * run.x("xd_cm") + ry * run.x("yd_cm")) / r
    kin = 0.5 * pr.m * (run.x("xd_cm") ** 2 + run.x("yd_cm") ** 2)
    E = kin + pr.m * pr.g * run.x("y_cm") + 0.5 * c["k"] * (pr.r0 + c["dr"] - r) ** 2
    return E, r, rd


def test_energy_law_along_the_closed_loop_stance():
    """P_NOTES C2 corollary / B2 for the closed loop: along every stance
    dE/dt = −K_P^E ṙ² (E − Ē) with E = E(z) of (4.61), pointwise from the
    ground force: dE/dt = v · F − k (r0 + Δr − r) ṙ."""
    plant, ctrl, target, loop = embedding()
    start = target.flight_state(XD_BAR + 0.1, 1.2, 0.6)
    _, run = paired(target, loop, plant, ctrl, start, 3)
    E, r, rd = target_energy(run, ctrl, target)
    obs, st = run.observables, run.mode == a.STANCE
    c = ctrl.params
    dE = run.x("xd_cm") * obs["F_x"] + run.x("yd_cm") * obs["F_z"]
    dE -= c["k"] * (target.params.r0 + c["dr"] - r) * rd
    law = -c["K_E"] * rd**2 * (E - c["E_bar"])
    assert np.max(np.abs(law[st])) > 1.0
    np.testing.assert_allclose(dE[st], law[st], atol=1e-8 * np.max(np.abs(law[st])))
    assert np.ptp(E[(run.mode == a.FLIGHT) & (run.t < run.events_of("touchdown")[0].t)]) < 1e-9


def test_touchdown_rule_is_4_67_4_68():
    """(4.67)–(4.68): l^td from (4.67), φ^td the arcsin of (4.68) on its branch
    cos φ > 0 where cos(ψ − θ̄) > 0 (upright: the toe ahead of the COM, ψ > 0),
    the other branch −π − arcsin behind it, and the COM r0 (−sin ψ, cos ψ) from
    the toe either way."""
    L, r0 = 0.25, 1.15
    for psi in (-0.3, -0.05, 0.1, 0.2, 0.4):
        for theta in (math.pi / 2, math.pi / 2 - 0.1, math.pi / 2 + 0.15):
            leg, phi = se.touchdown_leg(psi, theta, L, r0)
            assert leg == pytest.approx(
                math.sqrt(L**2 + r0**2 + 2 * L * r0 * math.sin(psi - theta))
            )
            assert math.cos(phi) == pytest.approx(r0 * math.cos(psi - theta) / leg, abs=1e-12)
            arcsin = math.asin((leg**2 + L**2 - r0**2) / (2 * L * leg))
            branch = arcsin if math.cos(psi - theta) > 0 else -math.pi - arcsin
            assert math.remainder(phi - branch, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
            # toe below the hip by the leg, COM L from the hip along θ
            hip = np.array([-leg * math.sin(theta + phi), leg * math.cos(theta + phi)])
            com = hip + L * np.array([math.cos(theta), math.sin(theta)])
            np.testing.assert_allclose(
                com, r0 * np.array([-math.sin(psi), math.cos(psi)]), atol=1e-14
            )


def test_lift_off_update_sets_psi_and_the_leg():
    """Lemma 4.13 / (4.66): ψ from the lift-off speed, the leg held at (4.67)–(4.68);
    the touchdown that follows is on Z with the COM at r0 (−sin ψ, cos ψ)."""
    plant, ctrl, target, loop = embedding()
    start = target.flight_state(XD_BAR + 0.1, 1.2, 0.6)
    _, run = paired(target, loop, plant, ctrl, start, 2)
    c = ctrl.params
    lo = run.events_of("liftoff")[0]
    psi = c["psi_bar"] + c["K_xd"] * (lo.y_after[a.DX] - c["xd_bar"])
    assert lo.z_after[0] == pytest.approx(psi, abs=1e-15)
    leg, phi = se.touchdown_leg(psi, c["theta_bar"], plant.params.L, plant.params.r0)
    assert (lo.y_after[a.LEG], lo.y_after[a.PHI]) == (leg, phi)
    td = run.events_of("touchdown")[1]
    assert td.y_before[a.Y] == pytest.approx(plant.params.r0 * math.cos(psi), abs=1e-12)


def test_enlarged_rule_lands_the_com_like_the_es_slip_off_Z():
    """(4.75)–(4.76): on Z the enlarged rule is (4.67)–(4.68) (Remark 4.14, the
    runs agree); off Z (the torso turning in flight) the COM still lands
    r0 (−sin ψ, cos ψ) from the toe, which (4.67)–(4.68) misses."""
    plant, ctrl, target, loop = embedding()
    _, ctrl_e, _, loop_e = embedding(enlarged=True)
    start = target.flight_state(XD_BAR, 1.2, 0.6)
    _, on_z = paired(target, loop, plant, ctrl, start, 2)
    _, on_z_e = paired(target, loop_e, plant, ctrl_e, start, 2)
    assert [e.t for e in on_z.events] == pytest.approx([e.t for e in on_z_e.events], abs=1e-12)
    off = ctrl.embedded_state(plant, start, "flight")
    off[a.DTH] = 0.4  # the torso turns in flight: off Z
    for lp, enlarged in ((loop, False), (loop_e, True)):
        traj = simulate(lp, off, phase="flight", stop_at="touchdown", stop_count=2, t_end=3.0,
                        dt_sample=0.0, **TIGHT)  # fmt: skip
        lo, td = traj.events_of("liftoff")[0], traj.events_of("touchdown")[1]
        psi = lo.z_after[0]
        miss = abs(td.y_before[a.Y] - plant.params.r0 * math.cos(psi))
        assert (miss < 1e-10) == enlarged, miss


def test_compiled_and_reference_closed_loop_agree():
    plant, ctrl, target, loop = embedding()
    y0 = ctrl.embedded_state(plant, target.flight_state(XD_BAR + 0.1, 1.2, 0.6), "flight")
    y0[a.DTH] = 0.2  # off Z: the pitch loop acts
    kw = {"phase": "flight", "stop_at": "liftoff", "stop_count": 2, "t_end": 3.0,
          "dt_sample": 0.0, **TIGHT}  # fmt: skip
    c, r = simulate(loop, y0, **kw), simulate(loop, y0, backend="reference", **kw)
    assert [e.guard for e in c.events] == [e.guard for e in r.events]
    for e, f in zip(c.events, r.events, strict=True):
        assert abs(e.t - f.t) < 1e-9
        np.testing.assert_allclose(e.y_after, f.y_after, atol=1e-7)


@pytest.fixture(scope="module")
def target_gait():
    """The ES-SLIP's fixed point on its lift-off section, its FD Jacobian and
    the flight and stance times of its stride."""
    _, _, target, _ = embedding()
    rmap = ReturnMap(target, "liftoff")
    fp = find_fixed_point(rmap, {"xd_c": XD_BAR, "z_c": 1.15 * math.cos(0.2), "zd_c": 1.2})
    assert fp.converged
    stride = simulate(target, rmap.lift(fp.x), phase="flight", stop_at="liftoff", dt_sample=0.0)
    t_f = stride.events_of("touchdown")[0].t
    return fp, jacobian(rmap, fp.x), t_f, fp.T - t_f


@pytest.mark.parametrize("enlarged", [False, True])
def test_closed_loop_multipliers_are_the_es_slips_plus_two_pitch_ones(target_gait, enlarged):
    """P Cor. 4.4 and the text after (4.31) (P_NOTES C4): on the 5-dim lift-off
    section the closed loop's fixed point is the ES-SLIP's on Z; its Jacobian
    is block-triangular (Z is hybrid invariant: a COM perturbation on Z stays on
    Z), its COM block is the ES-SLIP's Jacobian, so its multipliers are the
    ES-SLIP's three (to 1e-6) plus two pitch multipliers, the eigenvalues of
    e^{A(ε) T_s} [[1, T_f], [0, 1]] (η̇ = A(ε) η in stance, constant θ̇ in
    flight), which go to 0 as ε → 0. Jacobians by central differences on the
    closed-loop return map (hopsim.analysis.return_map), with the same steps
    in the COM coordinates for both models."""
    fp, J_target, t_f, t_s = target_gait
    lam_target = np.linalg.eigvals(J_target)
    pitch = []
    for eps in (1.2, 0.6, 0.3):
        plant, ctrl, _, loop = embedding(eps=eps, enlarged=enlarged)
        rmap = ReturnMap(loop, se.liftoff_section(plant))
        x = np.array([*fp.x, ctrl.params["theta_bar"], 0.0])
        assert np.max(np.abs(rmap.residual(x))) < 1e-10  # the ES-SLIP's fixed point, on Z
        J = jacobian(rmap, x)
        assert np.max(np.abs(J[3:, :3])) < 1e-9
        np.testing.assert_allclose(J[:3, :3], J_target, atol=1e-8)
        om = math.sqrt(ctrl.params["K_P"]) / eps
        A = np.array([[0.0, 1.0], [-om * om, -2.0 * om]])  # (4.49) with K_V = 2√K_P
        predicted = expm(A * t_s) @ np.array([[1.0, t_f], [0.0, 1.0]])
        np.testing.assert_allclose(J[3:, 3:], predicted, atol=1e-7)
        lam = np.linalg.eigvals(J)
        expected = np.concatenate([lam_target, np.linalg.eigvals(predicted)])
        np.testing.assert_allclose(np.sort(np.abs(lam)), np.sort(np.abs(expected)), atol=1e-6)
        pitch.append(np.max(np.abs(np.linalg.eigvals(J[3:, 3:]))))
    assert pitch[0] > pitch[1] > pitch[2] and pitch[2] < 1e-2
    np.testing.assert_allclose(pitch, [0.45791, 0.12688, 0.0017482], rtol=1e-4)  # ours, recorded


def test_unloaded_liftoff_off_leaves_stance_at_r0_only():
    """With ``unloaded_liftoff = 0`` the ASLIP's HGA6 guard l = l_nat never
    fires (a closed loop lifts off at r = r0, (3.12)); with 1 it is l − l_nat."""
    y = ASLIP().stance_state(0.95, -1.4, math.pi / 2)
    for flag, value in ((1.0, 0.95 - 0.91), (0.0, -1.0)):
        p = ASLIP(unloaded_liftoff=flag).pack()
        assert a.guard(a.UNLOADED, 0.0, y, p) == pytest.approx(value)


def _converges(rmap, x, x_star, strides=20):
    """Whether ``strides`` returns from ``x`` end within 1e-4 of ``x_star``."""
    for _ in range(strides):
        r = rmap(x)
        if not r.ok:
            return False
        x = r.x
    return bool(np.max(np.abs(x - x_star)) < 1e-4)


def test_enlarged_rule_rejects_larger_pitch_errors(target_gait):
    """P §4.6.1 (P_NOTES C5): the touchdown rule with the actual pitch
    (4.75)–(4.76) enlarges the basin. A pitch error δθ at lift-off (P Fig. 4.6
    perturbs there): with (4.67)–(4.68) δθ = +0.2 and −0.1 rad fall within a
    few strides (the leg lands δθ off its angle); with (4.75)–(4.76) the same
    errors, and +0.3 and −0.25 rad, return to the gait. (On a 0.05 rad grid
    ours rejects up to +0.10 / −0.05 rad with the first rule, beyond +0.40 /
    to −0.25 with the second; from −0.3 rad the first touchdown would pull on
    the ground: contact lost at the start of that stance.)"""
    fp, _, _, _ = target_gait
    x_star = np.array([*fp.x, math.pi / 2, 0.0])
    maps = {}
    for enlarged in (False, True):
        plant, _, _, loop = embedding(enlarged=enlarged)
        maps[enlarged] = ReturnMap(loop, se.liftoff_section(plant))
    for d_theta in (0.2, -0.1):
        x = x_star + np.array([0.0, 0.0, 0.0, d_theta, 0.0])
        assert not _converges(maps[False], x, x_star)
        assert _converges(maps[True], x, x_star)
    for d_theta in (0.3, -0.25, 0.05):
        assert _converges(maps[True], x_star + np.array([0, 0, 0, d_theta, 0]), x_star)
    first = maps[True](x_star + np.array([0, 0, 0, -0.3, 0]))
    assert first.outcome.status == Status.CONTACT_LOST  # at the touchdown, t = 0.245 s
    assert _converges(maps[False], x_star + np.array([0, 0, 0, 0.05, 0]), x_star)
