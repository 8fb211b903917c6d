"""The ASLIP of Poulakakis (2009) §3, eq. (3.1)–(3.19), Table 4.1.

The generated stance equations against P's printed (3.7); the ground reaction
(3.9) with its sign fixed (P_NOTES E1) against m (ẍ_cm, ÿ_cm + g); the
transition maps against the closed forms (3.14)–(3.15); the closed-form
touchdown against the ballistic solution; compiled against reference engine;
energy; the friction-cone outcome; a return map.

The passive ASLIP (u1ᵃ = u2 = 0, a free hip) pitches over within a stride or
two at Table 4.1 (P stabilises it by control, §4); multi-stride runs use a
small hip offset and a larger torso inertia (SMOOTH) and a generous μ_s.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
import sympy as sp
from checks import assert_close, is_zero
from scipy.optimize import brentq

from hopsim import ParameterError, Status, simulate
from hopsim.analysis.return_map import ReturnMap
from hopsim.mechanics.generate import derive
from hopsim.mechanics.specs import aslip as aslip_spec
from hopsim.models import MODELS, get_model
from hopsim.models import aslip as a
from hopsim.models.aslip import ASLIP

SMOOTH = {"J": 10.0, "L": 0.05, "mu_s": 5.0}  # passive runs that last several strides
RTOL = 1e-11


@pytest.fixture(scope="module")
def sym():
    spec = aslip_spec()
    leg, phi, th = spec.q
    ld, phid, thd = spec.qd
    m, J, L, g = spec.params
    return SimpleNamespace(spec=spec, d=derive(spec), l=leg, phi=phi, th=th, ld=ld, phid=phid,
                           thd=thd, m=m, J=J, L=L, g=g)  # fmt: skip


def test_layout_and_registry():
    assert get_model("aslip") is ASLIP and MODELS["aslip"] is ASLIP
    assert a.STATE_NAMES == ("x_cm", "xd_cm", "y_cm", "yd_cm", "theta", "thetad",
                             "l", "ld", "phi", "phid")  # fmt: skip
    names = [gd.name for gd in a.GUARDS]
    for k in ("TOUCHDOWN", "APEX", "UNLOADED", "LIFTOFF", "CONTACT_LOST", "FRICTION_CONE"):
        assert names.index(k.lower()) == getattr(a, k)
    p = ASLIP().pack()
    assert len(p) == a.N_P
    pr = ASLIP().params  # Table 4.1
    assert (pr.m, pr.J, pr.L, pr.l0, pr.l_nat, pr.k_A, pr.g) == (
        27.0, 1.0, 0.25, 0.9, 0.91, 7578.0, 9.81)  # fmt: skip


def test_generated_stance_equations_are_P_3_7(sym):
    """Poulakakis (2009) eq. (3.7): D_s, C_s q̇_s + G_s and B_s as printed."""
    m, J, L, g, leg, phi, th = sym.m, sym.J, sym.L, sym.g, sym.l, sym.phi, sym.th
    ld, phid, thd = sym.ld, sym.phid, sym.thd
    s, c = sp.sin(phi), sp.cos(phi)
    D = sp.Matrix(
        [
            [m, 0, m * L * c],
            [0, m * leg**2, m * leg * (leg - L * s)],
            [m * L * c, m * leg * (leg - L * s), J + m * L**2 + m * leg * (leg - 2 * L * s)],
        ]
    )
    Cqd = sp.Matrix(
        [
            m * L * s * thd**2 - m * leg * (phid + thd) ** 2,
            m * L * leg * c * thd**2 + 2 * m * leg * ld * (phid + thd),
            2 * m * (leg - L * s) * ld * (phid + thd) - m * L * leg * c * phid * (phid + 2 * thd),
        ]
    )
    G = sp.Matrix(
        [
            m * g * sp.cos(phi + th),
            -m * g * leg * sp.sin(phi + th),
            m * g * L * sp.cos(th) - m * g * leg * sp.sin(phi + th),
        ]
    )
    assert is_zero(sym.d.M - D)
    assert is_zero(sym.d.h - (Cqd + G))
    assert sp.Matrix([[1, 0], [0, 1], [0, 0]]) == sym.d.B
    # the potential is gravity only (Remark 3.1); C q̇ is what is left at g = 0
    assert is_zero(sym.d.h.subs(g, 0) - Cqd)


def random_stance(rng, model, n=30):
    """Stance states near the running configurations (toe at the origin)."""
    pr = model.params
    out = []
    for _ in range(n):
        th = math.pi / 2 + rng.uniform(-0.4, 0.4)
        psi = rng.uniform(-0.6, 0.6)
        out.append(model.stance_state(pr.l_nat * rng.uniform(0.7, 1.0), psi - th, th,
                                      *rng.uniform(-3.0, 3.0, 3)))  # fmt: skip
    return out


def test_ground_reaction_sign_fixed(rng_seed=3):
    """(3.9) corrected (P_NOTES E1) is m (ẍ_cm, ÿ_cm + g) for any inputs; as
    printed it is its negative. With the passive leg compressed F^N > 0 (3.10)."""
    rng = np.random.default_rng(rng_seed)
    model = ASLIP()
    p = model.pack()
    m, g = p[a.P_M], p[a.P_G]
    dy = np.empty(10)
    for y in random_stance(rng, model):
        u = (rng.uniform(-100, 100), rng.uniform(-30, 30))
        a.dynamics(a.STANCE, 0.0, y, p, u, dy)
        f_t, f_n = a.ground_reaction(y, p, *u)
        assert_close([f_t, f_n], [m * dy[a.DX], m * (dy[a.DY] + g)], RTOL)
        psi = y[a.TH] + y[a.PHI]
        u1 = a.leg_force(y, p, u[0])
        printed = [math.sin(psi) * u1 + math.cos(psi) * u[1] / y[a.LEG],
                   -math.cos(psi) * u1 + math.sin(psi) * u[1] / y[a.LEG]]  # fmt: skip
        assert_close(printed, [-f_t, -f_n], RTOL)
        # the COM slots move with the exact kinematics of (3.6)
        q, qd = a.stance_q(y)
        assert_close(dy[[a.X, a.Y]], a.eqs.com_jacobian(q, p) @ np.array(qd), RTOL)
        _f_t0, f_n0 = a.ground_reaction(y, p)
        assert f_n0 > 0.0 and a.guard(a.CONTACT_LOST, 0.0, y, p) == f_n0


def test_transition_maps_against_closed_forms():
    """Δ_s→f (3.15) with its printed j entries, Δ_f→s (3.14) with its printed
    j⁻¹ entries, and Δ_f→s ∘ Δ_s→f = id on the leg set to the touchdown values."""
    rng = np.random.default_rng(4)
    model = ASLIP()
    p = model.pack()
    L = p[a.P_L]
    for y in random_stance(rng, model):
        leg, phi, th = y[a.LEG], y[a.PHI], y[a.TH]
        sp_, cp = math.sin(phi + th), math.cos(phi + th)
        j = np.array(
            [
                [-sp_, -leg * cp, -leg * cp - L * math.sin(th)],
                [cp, -leg * sp_, -leg * sp_ + L * math.cos(th)],
                [0.0, 0.0, 1.0],
            ]
        )
        assert_close(a.full_jacobian((leg, phi, th), p), j, RTOL)
        x, yc = L * math.cos(th) - leg * sp_, L * math.sin(th) + leg * cp
        A = math.hypot(L * math.cos(th) - x, L * math.sin(th) - yc)
        jinv = np.array(
            [
                [(x - L * math.cos(th)) / A, (yc - L * math.sin(th)) / A,
                 (L * x * math.sin(th) - L * yc * math.cos(th)) / A],
                [(L * math.sin(th) - yc) / A**2, (x - L * math.cos(th)) / A**2,
                 (x * (L * math.cos(th) - x) + yc * (L * math.sin(th) - yc)) / A**2],
                [0.0, 0.0, 1.0],
            ]
        )  # fmt: skip
        assert_close(jinv @ j, np.eye(3), RTOL)
        # lift-off with the touchdown leg equal to this stance's, then touchdown
        p2 = p.copy()
        p2[a.P_LTD], p2[a.P_PHITD] = leg, phi
        yf, ys = np.empty(10), np.empty(10)
        a.reset(a.UNLOADED, 0.0, y, p2, yf)
        assert_close(yf[[a.Y, a.DX, a.DY, a.DTH]], [yc, *(j @ y[[a.DLEG, a.DPHI, a.DTH]])], RTOL)
        assert abs(a.guard(a.TOUCHDOWN, 0.0, yf, p2)) < 1e-14
        a.reset(a.TOUCHDOWN, 0.0, yf, p2, ys)
        assert_close(ys, y, RTOL)
        assert_close(ys[[a.DLEG, a.DPHI, a.DTH]], jinv @ yf[[a.DX, a.DY, a.DTH]], RTOL)


def test_touchdown_time_is_the_ballistic_solution():
    """Constant pitch: the toe falls with the COM, τ = (ẏ + √(ẏ² + 2 g h)) / g.
    Pitching: the first root of the toe height (3.4) along the closed form."""
    model = ASLIP()
    p = model.pack()
    g = p[a.P_G]
    y0 = model.state(yd_cm=0.7)
    h0 = a.guard(a.TOUCHDOWN, 0.0, y0, p)
    tau = a.event_time(a.TOUCHDOWN, y0, p)
    assert tau == pytest.approx((0.7 + math.sqrt(0.49 + 2 * g * h0)) / g, rel=1e-13)
    y0[a.DTH] = -2.5
    tau = a.event_time(a.TOUCHDOWN, y0, p)
    yt = np.empty(10)

    def height(t):
        a.flow(a.FLIGHT, t, y0, p, yt)
        return a.guard(a.TOUCHDOWN, t, yt, p)

    grid = np.linspace(0.0, 1.0, 20001)
    first = np.argmax(np.array([height(t) for t in grid]) <= 0.0)
    root = brentq(height, grid[first - 1], grid[first], xtol=1e-15)
    assert tau == pytest.approx(root, abs=1e-12)


@pytest.fixture(scope="module")
def runs():
    """Four strides of the passive SMOOTH ASLIP on both engines."""
    model = ASLIP(**SMOOTH)
    y0 = model.state()
    kw = {"stop_at": "apex", "stop_count": 4, "t_end": 10.0, "dt_sample": 0.0}
    return model, {b: simulate(model, y0, backend=b, **kw) for b in ("compiled", "reference")}


def test_compiled_and_reference_agree(runs):
    _, tr = runs
    c, r = tr["compiled"], tr["reference"]
    assert c.outcome.ok and r.outcome.ok
    assert [e.guard for e in c.events] == [e.guard for e in r.events]
    assert [e.guard for e in c.events].count("touchdown") == 4
    assert max(abs(e.t - f.t) for e, f in zip(c.events, r.events, strict=True)) < 1e-9
    assert_close(c.events[-1].y_after, r.events[-1].y_after, 1e-8)


def test_a_touchdown_with_no_ground_force_is_no_pull_on_either_path():
    """The passive ASLIP lands with its spring at rest length: F^N = 0 in
    exact arithmetic at the touchdown, about ±1e-12 N in floating point,
    rounded differently by the two paths. A stance that starts with F^N
    below zero ends as contact lost; rounding must not (START_TOLERANCE):
    from this apex (one the bench maps, bench/bench_aslip_map.py) both paths
    complete the stride with the same apex."""
    model = ASLIP()
    sec = model.sections()["apex"]
    x = sec.reduce(model.state_names, model.state())
    x[sec.index("xd_cm")] = np.linspace(1.8, 2.4, 50)[15]
    y0 = sec.lift(model.state_names, x)
    runs = [simulate(model, y0, stop_at="apex", dt_sample=0.0, t_end=60.0, backend=b,
                     rtol=1e-11, atol=1e-12) for b in ("compiled", "reference")]  # fmt: skip
    for tr in runs:
        assert tr.outcome.ok, tr.outcome.reason
        assert [e.guard for e in tr.events] == ["touchdown", "unloaded", "apex"]
    assert_close(runs[0].events[-1].y_after, runs[1].events[-1].y_after, 1e-8)


def test_energy_is_conserved_over_strides(runs):
    """Passive flight and stance conserve E (l^td = l_nat: lift-off at the
    unloaded spring adds nothing), 1e-9 relative over four strides."""
    model, _tr = runs
    sim = simulate(model, model.state(), stop_at="apex", stop_count=4, t_end=10.0,
                   dt_sample=1e-3)  # fmt: skip
    E = model.observables(sim.y, sim.mode)["E_total"]
    assert np.ptp(E) / abs(E[0]) < 1e-9
    # Table 4.1 itself, through its first stance to the next apex
    t41 = ASLIP()
    sim = simulate(t41, t41.state(), stop_at="apex", t_end=2.0, dt_sample=1e-3)
    assert sim.outcome.ok
    E = t41.observables(sim.y, sim.mode)["E_total"]
    assert np.ptp(E) / abs(E[0]) < 1e-9


def test_ground_force_in_stance_and_friction_outcome(runs):
    model, _tr = runs
    sim = simulate(model, model.state(), stop_at="apex", stop_count=2, t_end=5.0)
    obs = model.observables(sim.y, sim.mode)
    st = sim.mode == a.STANCE
    assert st.any() and np.all(obs["F_N"][st] >= -1e-9) and obs["F_N"][st].max() > 300.0
    assert_close(obs["F_T"][st], obs["F_x"][st], 1e-9)
    assert_close(obs["F_N"][st], obs["F_z"][st], 1e-9)
    # lift-off when the spring unloads, not contact lost: the forces vanish together
    assert [e.guard for e in sim.events if e.phase_before == "stance"] == ["unloaded"] * 2
    # a slippery floor: the ground force leaves the friction cone (3.11)
    slippery = ASLIP(**{**SMOOTH, "mu_s": 0.1})
    out = simulate(slippery, slippery.state(), t_end=2.0)
    assert out.outcome.status is Status.SLIPPED
    assert out.events[-1].guard == "friction_cone"


def test_return_map(runs):
    """The apex return map of the ASLIP runs and agrees with the simulation."""
    model, tr = runs
    rm = ReturnMap(model, "apex")
    sec = model.sections()["apex"]
    x0 = sec.reduce(model.state_names, model.state())
    res = rm(x0)
    assert res.ok and res.T > 0.0
    first = tr["compiled"].events
    apex = next(e for e in first if e.guard == "apex")
    assert_close(res.x, sec.reduce(model.state_names, apex.y_after), 1e-9)
    # the touchdown section lifts to a stance state with the toe on the ground
    td = model.sections()["touchdown"]
    y = td.lift(model.state_names, np.array([math.pi / 2, -1.0, -1.5, 0.3]))
    model.validate_state(y, a.STANCE)


def test_kernel_key_covers_the_generated_module():
    """A regenerated equations module gives new cached kernels (README, kernel cache)."""
    from hopsim.hybrid.kernel_cache import source_files

    assert "hopsim.models.generated.aslip_eqs" in source_files({"hopsim.models.aslip"})


@pytest.mark.parametrize("leg", [0.0, 1e-300, 1e-3])
def test_flight_start_refuses_a_leg_of_no_length(leg):
    """The fuzz suite's reproducer: a flight held at l = 0 ran into the
    touchdown map (3.14), which divides by l, and logged a non-finite event.
    A flight start needs the leg at least as long as the stance fall rule's
    1 % of l_nat."""
    model = ASLIP()
    y = model.state()
    y[a.LEG] = leg
    with pytest.raises(ParameterError, match="l_nat"):
        simulate(model, y, t_end=1.0)
