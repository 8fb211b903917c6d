"""The compliant HZD controller on Thumper (Poulakakis (2009) §6.2–6.5,
hopsim.control.compliant_hzd): one stride of a hand-set design through all
four phases f → sc → si → sd → f → sc; the outputs and their rates vanish
at every phase entry (the inner loop, (6.59)–(6.70)) and stay zero (the
input–output linearisation (6.28) makes ÿ = v exactly), the impacts keep
their invariants in closed loop, the motor is held in compression, and the
compiled and reference paths agree."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import max_event_difference

from hopsim import simulate
from hopsim.analysis.event_lqr import EventLQR
from hopsim.control import close_loop
from hopsim.control.compliant_hzd import CompliantHZD, slots, updates
from hopsim.control.compliant_hzd import outputs as out
from hopsim.hybrid.outcomes import Status
from hopsim.models.generated import thumper_eqs as eqs
from hopsim.models.thumper import Thumper
from hopsim.models.thumper import dynamics as dyn
from hopsim.params import ParameterError
from hopsim.studies.thumper_outer_loop import design_outer_loop

PLANT = Thumper()
Q_LS = PLANT.leg_shape(0.9)
HOLD = PLANT.mu * Q_LS  # the motor at the leg's touchdown shape with the spring on its stop
THETA_TD = -1.5 * math.pi - 0.3


def design(**changes: float) -> dict[str, float]:
    """A hand-set design (not a periodic orbit): the torso brought to −0.1 rad
    (pitched back), 0.5 rad of motor travel injected, the toe brought 0.27 m
    ahead of the COM in flight. (An upright torso's constraint pulls on the
    ground just after the touchdown from :data:`START`, F^N = −12.5 N, which
    ends the run as contact lost.)"""
    values = dict(
        alpha_Tor2=-0.1, alpha_Tor3=-0.1, beta_Tor=-0.1,
        alpha_mLS_hold=HOLD, alpha_mLS3=HOLD + 0.5, beta_mLS=HOLD + 0.5,
        theta_min_bar=THETA_TD, theta_mLS_min_bar=THETA_TD + 0.2, set_range=0.25,
        alpha_f21=-0.2, alpha_f31=0.0, alpha_f41=0.27, alpha_f51=0.27, beta_f=0.27,
        alpha_f22=Q_LS, alpha_f32=Q_LS, alpha_f42=Q_LS, alpha_f52=Q_LS, alpha_f62=Q_LS,
        l_max=0.35, K_P=100.0, K_V=20.0, eps=1.0,
    )  # fmt: skip
    return {**values, **changes}


LOOP = close_loop(PLANT, CompliantHZD(**design()))
# The design's stances start outside the friction cone (|F^T|/F^N = 2.6 just
# after the first touchdown), which a run with the cone on reports as slipped
# (test_a_stance_that_starts_outside_the_cone_is_an_outcome); the tests of the
# controller read the cone as a value, as the studies do.
DISABLE = ("friction_cone",)
KAPPA = LOOP.discrete_names.index("kappa")
N = len(PLANT.state_names)


# an apex at 1 m/s, the toe 5 cm above the ground and 0.2 rad ahead of the hip
START = PLANT.flight_state(-0.2, Q_LS, 0.0, 0.0, 0.0, (0.0, 0.0, 0.0, 1.0, 0.0))
START[dyn.Y_CM] = 0.05 - eqs.toe_position(START[: dyn.N_Q], PLANT.pack())[1]


def _run(backend: str = "compiled", loop=LOOP):
    y0 = loop.state(**dict(zip(PLANT.state_names, START, strict=True)))
    return simulate(loop, y0, t_end=2.0, stop_at="touchdown", stop_count=2, backend=backend,
                    dt_sample=1e-3, rtol=1e-10, atol=1e-11, disable=DISABLE)  # fmt: skip


@pytest.fixture(scope="module")
def stride():
    return _run()


def _outputs(loop, y, z, phase: str):
    p = np.concatenate([loop.pack(), z])
    o, r, _, _ = out.outputs(loop.system.phase_index(phase), y[:6], y[6:12], p, loop.layout)
    return o, r


def test_the_stride_runs_through_the_four_phases(stride):
    assert stride.outcome.status == Status.COMPLETED, stride.outcome.reason
    guards = [e.guard for e in stride.events]
    assert guards == ["touchdown", "max_compression", "injection_end", "stopper", "touchdown"]
    # κ of (6.19) after each event: sc, si, sd, f, sc
    assert [e.z_after[KAPPA] for e in stride.events] == [0, 1, 2, 3, 0]


def test_outputs_and_rates_vanish_at_every_phase_entry(stride):
    """H5: y = ẏ = 0 (≤ 1e-8) just after each event's update, including the
    touchdown with q̇_mLS ≠ 0 that needs the correction polynomial with the
    (6.61) fix (its second entry divided by ṡ_corr)."""
    for e in stride.events:
        o, r = _outputs(LOOP, e.y_after, e.z_after, e.phase_after)
        assert np.max(np.abs(o)) <= 1e-8 and np.max(np.abs(r)) <= 1e-8, (e.guard, o, r)
    td = stride.events[-1]  # after a flight that changed the leg shape
    assert abs(td.y_after[dyn.Q_MLS] - HOLD) > 1e-2
    assert abs(td.y_after[dyn.N_Q + dyn.Q_MLS]) > 1e-2  # q̇_mLS⁺ ≠ 0
    corr = [LOOP.discrete_names.index(f"corr{k}") for k in range(5)]
    assert np.max(np.abs(td.z_after[corr])) > 1e-3


def test_phase_entry_error_is_the_largest_output_after_an_update(stride):
    """samples.phase_entry_error: the largest |y|, |ẏ| over the events'
    states after their updates, as the loop above reads them one by one."""
    from hopsim.control.compliant_hzd.samples import phase_entry_error

    worst = max(
        float(np.max(np.abs(np.concatenate(_outputs(LOOP, e.y_after, e.z_after, e.phase_after)))))
        for e in stride.events
    )
    assert phase_entry_error(stride) == pytest.approx(worst, rel=1e-12, abs=1e-300)
    assert phase_entry_error(stride) <= 1e-8


def test_outputs_stay_zero_in_every_phase(stride):
    """ÿ = v exactly (6.28): from y = ẏ = 0 the outputs stay at zero up to
    the integration error."""
    worst = 0.0
    for y, z, m in zip(stride.y, stride.z, stride.mode, strict=True):
        o, _ = _outputs(LOOP, y, z, LOOP.system.phases[m].name)
        worst = max(worst, float(np.max(np.abs(o))))
    assert worst < 1e-7


def test_motor_held_in_compression_after_the_correction(stride):
    """§6.2.1, Remark 6.9: in sc, once the correction has run out, q_mLS =
    ᾱ_s,(−1,2), so the spring stores energy passively; at si⁺ q̇_mLS = 0."""
    end = LOOP.discrete_names.index("theta_corr_end")
    held = [
        y[dyn.Q_MLS] - HOLD
        for y, z, m in zip(stride.y, stride.z, stride.mode, strict=True)
        if m == dyn.STANCE and z[KAPPA] == 0 and y[0] + y[3] - 1.5 * math.pi > z[end]
    ]
    assert len(held) > 20 and np.max(np.abs(held)) < 1e-8
    si = stride.events[1]
    assert abs(si.y_after[dyn.N_Q + dyn.Q_MLS]) < 1e-8


LOOP_SAT = close_loop(PLANT, CompliantHZD(**design(), saturate=1.0))


@pytest.mark.parametrize("phase", ["stance", "flight"])
def test_saturated_law_holds_u_la_at_its_limit_and_keeps_the_motor_output(stride, phase):
    """Our extension (outputs.saturated): with the limits above the law's
    torques it gives P's law; with u_LA_max at half of |u_LA| it gives
    ±u_LA_max and the u_LS that keeps ÿ = v on the motor output (q_mLS in
    stance, q_LS in flight), and the torso output loses it; u_LS beyond
    its limit is clipped."""
    at, mode = LOOP.layout, LOOP.system.phase_index(phase)
    la_max, ls_max = (slots.L.plant.u_LA_max, slots.L.plant.u_LS_max)
    checked = 0
    for y, z, m in zip(stride.y[::25], stride.z[::25], stride.mode[::25], strict=True):
        if m != mode:
            continue
        p, p_sat = (np.concatenate([lp.pack(), z]) for lp in (LOOP, LOOP_SAT))
        u = out.law(mode, 0.0, y, p, at)
        assert out.law(mode, 0.0, y, p_sat, at) == u  # the limits are far
        p_sat[at[la_max]] = 0.5 * abs(u[0])
        u_la, u_ls = out.law(mode, 0.0, y, p_sat, at)
        assert u_la == math.copysign(0.5 * abs(u[0]), u[0])
        q, qd = y[:6], y[6:12]
        o, r, W, c = out.outputs(mode, q, qd, p, at)
        plant_mode = dyn.STANCE if phase == "stance" else dyn.FLIGHT
        f0, g1, g2 = dyn.phase_response(plant_mode, tuple(q), tuple(qd), PLANT.pack())
        kp, kv = 100.0, 20.0  # the design's K_P/ε², K_V/ε
        qdd = np.asarray(f0) + u_la * np.asarray(g1) + u_ls * np.asarray(g2)
        acc = [np.asarray(W[i]) @ qdd + c[i] for i in (0, 1)]
        assert acc[1] == pytest.approx(-kp * o[1] - kv * r[1], abs=1e-6 * (1.0 + abs(acc[1])))
        assert abs(acc[0] - (-kp * o[0] - kv * r[0])) > 1e-3
        p_sat[at[ls_max]] = 0.5 * abs(u_ls)
        assert out.law(mode, 0.0, y, p_sat, at) == (u_la, math.copysign(0.5 * abs(u_ls), u_ls))
        checked += 1
    assert checked >= 3


@pytest.mark.parametrize("loop", [LOOP, LOOP_SAT], ids=["law", "saturated"])
def test_closed_loop_rates_from_the_laws_response_are_the_plants(stride, loop):
    """outputs.law_and_dynamics (the closed loop's vector field) gives the
    law's inputs and the rates of the plant's own dynamics under them, to
    rounding, at samples of every phase; in the saturated loop with u_LA's
    limit at half the law's torque, so that saturation is active."""
    at = loop.layout
    la_max = at[slots.L.plant.u_LA_max]
    phases = set()
    for y, z, m in zip(stride.y[::10], stride.z[::10], stride.mode[::10], strict=True):
        p = np.concatenate([loop.pack(), z])
        if loop is LOOP_SAT:
            p[la_max] = 0.5 * abs(out.law(m, 0.0, y, p, at)[0])
        plant_rates, fused_rates = np.zeros(N), np.full(N, np.nan)
        u = out.law(m, 0.0, y, p, at)
        dyn.dynamics(m, 0.0, y, PLANT.pack(), u, plant_rates)
        assert out.law_and_dynamics(m, 0.0, y, p, fused_rates, at) == u
        scale = 1.0 + np.abs(plant_rates)
        assert np.max(np.abs(fused_rates - plant_rates) / scale) < 1e-11
        phases.add(int(m))
    assert phases == {dyn.FLIGHT, dyn.STANCE}


def test_a_stance_that_starts_outside_the_cone_is_an_outcome(stride):
    """The touchdown's torques put the ground force outside the friction cone
    from the first instant of stance: with the cone on, the run ends there
    as slipped (a guard already past zero as its phase starts), instead of
    running on a stance it never flags."""
    y0 = LOOP.state(**dict(zip(PLANT.state_names, START, strict=True)))
    run = simulate(LOOP, y0, t_end=2.0, stop_at="touchdown", stop_count=2, dt_sample=0.0,
                   rtol=1e-10, atol=1e-11)  # fmt: skip
    assert run.outcome.status == Status.SLIPPED
    assert "already at the start of stance" in run.outcome.reason
    assert run.t_final == pytest.approx(stride.events[0].t, abs=1e-12)


def test_saturate_is_zero_or_one():
    with pytest.raises(ParameterError, match="saturate is 0"):
        CompliantHZD(**design(), saturate=0.5)
    assert CompliantHZD(**design()).with_saturation().params["saturate"] == 1.0


def test_impacts_in_closed_loop(stride):
    """Toe at rest after touchdown (5.62); across the hard stop v_cm unchanged
    (5.87) and θ̇_B⁺ = 0; kinetic energy never increases at an impact."""
    p = PLANT.pack()
    for e in stride.events:
        qa, qda = e.y_after[: dyn.N_Q], e.y_after[dyn.N_Q : 2 * dyn.N_Q]
        qdb = e.y_before[dyn.N_Q : 2 * dyn.N_Q]
        if e.guard == "touchdown":
            assert np.max(np.abs(dyn.eqs.toe_velocity(qa, qda, p))) < 1e-12
        if e.guard == "stopper":
            np.testing.assert_allclose(qda[4:], qdb[4:], atol=1e-12)
            assert abs(dyn.spring_deflection(qda, p)) < 1e-12
        kin_b = dyn.eqs.kinetic_energy(qa, qdb, p)
        kin_a = dyn.eqs.kinetic_energy(qa, qda, p)
        assert kin_a <= kin_b + 1e-9, e.guard
        if e.guard in ("max_compression", "injection_end"):  # identity resets (6.33)
            np.testing.assert_array_equal(e.y_after, e.y_before)


def test_compiled_and_reference_paths_agree_on_a_closed_loop_stride(stride):
    ref = _run("reference")
    assert [e.guard for e in ref.events] == [e.guard for e in stride.events]
    dt, dy = max_event_difference(stride, ref)
    assert dt < 1e-7 and dy < 1e-5


def test_correction_polynomial_meets_its_five_conditions():
    """(6.61)–(6.62): h_corr and h_corr' at s_in, and h_corr, h_corr',
    h_corr'' = 0 at s_fin."""
    s_in, s_fin = 0.13, 0.63
    e = np.array([0.4, -1.7, 0.0, 0.0, 0.0])
    a = np.linalg.solve(updates.correction_matrix(s_in, s_fin), e)
    h_in = out.polynomial(a, s_in)
    h_fin = out.polynomial(a, s_fin)
    np.testing.assert_allclose(h_in[:2], e[:2], atol=1e-12)
    np.testing.assert_allclose(h_fin, 0.0, atol=1e-12)
    np.testing.assert_allclose(out.polynomial(np.array([1.0, 2.0, 3.0]), 2.0), (17, 14, 6))


def test_maximum_compression_after_the_settling_angle_is_an_outcome():
    """A β_s,set before the spring's maximum compression leaves no injection
    subphase: the run ends at the start of si with a reason naming the fix."""
    loop = close_loop(PLANT, CompliantHZD(**design(set_range=0.05)))
    tr = _run(loop=loop)
    assert tr.outcome.status == Status.FELL
    assert "beta_s,set (6.32)" in tr.outcome.reason and "raise set_range" in tr.outcome.reason


def test_stride_map_has_rank_three(stride):
    """P_NOTES H7: the inner loop is deadbeat, so the lift-off state lies on
    Z_sd ∩ {θ_B = 0}, where only three numbers are free, and the stride map
    from the touchdown section (TD⁺, seven coordinates) has rank ≤ 3 at any
    point with lift-off in sd: at least four multipliers are exactly zero
    (with P's eight-dimensional x_f⁻, at least five). Central differences on
    the compiled stride, h = 1e-5 (noise about 1e-6)."""
    sec = LOOP.sections()["touchdown"]
    x0 = sec.reduce(LOOP.state_names, stride.events[0].y_after)

    def step(x):
        y0 = sec.lift(LOOP.state_names, x)
        run = simulate(LOOP, y0, phase="stance", stop_at="touchdown", t_end=2.0, dt_sample=0.0,
                       rtol=1e-12, atol=1e-13, check_start=False, disable=DISABLE)  # fmt: skip
        assert run.outcome.status == Status.COMPLETED, run.outcome.reason
        assert [e.guard for e in run.events][-2:] == ["stopper", "touchdown"]
        assert "injection_end" in [e.guard for e in run.events]
        return sec.reduce(LOOP.state_names, run.events[-1].y_after, reference=x)

    h = 1e-5
    J = np.column_stack([(step(x0 + h * e) - step(x0 - h * e)) / (2 * h) for e in np.eye(len(x0))])
    sv = np.linalg.svd(J, compute_uv=False)
    assert sv[2] > 1e-2 * sv[0]  # three directions matter
    assert np.all(sv[3:] < 1e-4 * sv[0]), sv
    eig = np.sort(np.abs(np.linalg.eigvals(J)))
    assert np.all(eig[:4] < 1e-3), eig


BETA = ("beta_Tor", "beta_mLS", "beta_f")


def _outer_point(y):
    """The touchdown section's point x of the outer loop (slots.OUTER_COORDS)."""
    names = PLANT.state_names
    return np.array([y[names.index(c)] for c in slots.OUTER_COORDS])


def test_without_a_gain_the_outer_loop_holds_beta_bar(stride):
    """K = 0 (the default): β_LQR = β̄_LQR before and after every event; the
    outer loop's point is the touchdown section's."""
    sec = PLANT.sections()["touchdown"]
    assert sec.coords == slots.OUTER_COORDS and set(slots.OUTER_ANGLES) == set(sec.angles)
    idx = [LOOP.discrete_names.index(f"{b}_lqr") for b in BETA]
    want = [design()[b] for b in BETA]
    for e in stride.events:
        assert list(e.z_before[idx]) == want and list(e.z_after[idx]) == want


def test_outer_loop_sets_beta_at_touchdown_6_73():
    """With a gain K and x̄: at each touchdown β_LQR = β̄ − K (x⁺ − x̄) on the
    post-impact point, the outputs then use it (the torso constraint ends at
    β_s,Tor as updated) and stay zero at the phase entries."""
    rng = np.random.default_rng(4)
    K = 0.02 * rng.standard_normal((3, len(slots.OUTER_COORDS)))
    x_bar = _outer_point(_run().events[0].y_after) + 0.01
    base = CompliantHZD(**design())
    d = EventLQR("touchdown", slots.OUTER_COORDS, BETA, ("q_LA", "q_Tor"), x_bar,
                 np.array([design()[b] for b in BETA]), np.eye(7), np.zeros((7, 3)), np.eye(7),
                 np.eye(3), np.eye(7), K, "fd")  # fmt: skip
    loop = close_loop(PLANT, base.with_outer_loop(d))
    tr = _run(loop=loop)
    assert tr.outcome.status == Status.COMPLETED, tr.outcome.reason
    idx = [loop.discrete_names.index(f"{b}_lqr") for b in BETA]
    touchdowns = [e for e in tr.events if e.guard == "touchdown"]
    assert len(touchdowns) == 2
    for e in touchdowns:
        want = np.array([design()[b] for b in BETA]) - K @ (_outer_point(e.y_after) - x_bar)
        np.testing.assert_allclose(e.z_after[idx], want, rtol=0, atol=1e-14)
    e = touchdowns[0]
    p = np.concatenate([loop.pack(), e.z_after])
    h, _, _ = out.torso_constraint(THETA_TD + 10.0, p, loop.layout)  # past s_Tor = 1
    assert h == e.z_after[idx[0]] != design()["beta_Tor"]
    for ev in tr.events:
        o, r = _outputs(loop, ev.y_after, ev.z_after, ev.phase_after)
        assert np.max(np.abs(o)) <= 1e-8 and np.max(np.abs(r)) <= 1e-8


def test_outer_loop_design_must_match():
    base = CompliantHZD(**design())
    one = np.eye(1)
    d = EventLQR("touchdown", ("q_LA",), BETA, (), np.zeros(1), np.zeros(3), one,
                 np.zeros((1, 3)), one, np.eye(3), one, np.zeros((3, 1)), "fd")  # fmt: skip
    with pytest.raises(ParameterError, match="outer loop needs a design on"):
        base.with_outer_loop(d)


def test_outer_loop_lqr_on_the_linearised_map(stride):
    """design_outer_loop (P (6.73), dlqr on our own linearised map, central
    differences) at the hand-set design's first touchdown point (not a fixed
    point: the linearisation and its structure exist at any point whose
    stride lifts off in sd). P_NOTES H7: with β fixed at least four
    multipliers vanish (rank ≤ 3 on our seven-coordinate section); β moves
    the same three lift-off numbers, so A − B K keeps them, and the LQR puts
    the rest inside the unit circle (here A has a multiplier 3.0). The
    controller it returns applies that gain."""
    sec = LOOP.sections()["touchdown"]
    x0 = sec.reduce(LOOP.state_names, stride.events[0].y_after)
    ol = design_outer_loop(design(), x0)
    fixed, closed = ol.fixed_beta_multipliers, ol.multipliers
    assert np.sum(fixed < 1e-4) >= 4 and fixed[0] > 1.0, fixed
    assert np.sum(closed < 1e-4) >= 4 and closed[0] < 1.0, closed
    gain = np.array([ol.controller.params[n] for n in slots.OUTER_GAIN]).reshape(3, -1)
    np.testing.assert_array_equal(gain, ol.design.K)
    np.testing.assert_array_equal([ol.controller.params[n] for n in slots.OUTER_X_BAR], x0)


def test_a_touchdown_with_the_leg_angle_not_increasing_is_an_outcome(stride):
    """θ (6.3) parametrises the stance constraints, so it must increase: a
    stance start with θ̇ ≤ 0 ends at once as fallen, with the reason and the
    fix, instead of running on an undefined constraint."""
    sec = LOOP.sections()["touchdown"]
    x = sec.reduce(LOOP.state_names, stride.events[0].y_after)
    i_la, i_tor = sec.coords.index("q_LAd"), sec.coords.index("q_Tord")
    x[i_la] = -x[i_tor] - 0.5  # θ̇ = −0.5 rad/s
    y0 = sec.lift(LOOP.state_names, x)
    run = simulate(LOOP, y0, phase="stance", stop_at="touchdown", t_end=1.0, dt_sample=0.0,
                   rtol=1e-10, atol=1e-11, check_start=False, disable=DISABLE)  # fmt: skip
    assert run.outcome.status == Status.FELL and run.t_final == 0.0
    assert "theta (6.3) stops increasing" in run.outcome.reason
    assert "q_LAd + q_Tord > 0" in run.outcome.reason


def _event_samples(stride, guard: str, phase: str):
    """The constraint samples (:func:`constraint_samples`) of the states and
    discrete states just after each ``guard`` event, in ``phase``."""
    from hopsim.control.compliant_hzd.samples import constraint_samples

    events = [e for e in stride.events if e.guard == guard]
    assert events, guard
    y = np.array([e.y_after for e in events])
    z = np.array([e.z_after for e in events])
    mode = np.full(len(events), LOOP.system.phase_index(phase), dtype=np.int64)
    return constraint_samples(y, mode, z, LOOP.pack(), LOOP.layout)


def test_constraints_along_a_run_figs_6_7_and_6_8(stride):
    """The virtual constraints as P's figures show them: the controlled
    variables are the plant's coordinates (the toe's from the array
    kinematics), their desired values are met (the outputs stay zero),
    past s = 1 the stance constraints hold β_LQR exactly (6.4), (6.7), and
    the phase variables start where the updates put them: s_Tor = 0 at
    touchdown (θ_Tor^min = θ, (6.59)), s_mLS = 0 at maximum compression
    (θ_mLS^min = θ, (6.66)), s_Tor = 1 at the end of injection (θ = β_s,set),
    s_f = 0 at lift-off (x_cm^f+ = x_cm, (6.15))."""
    from hopsim.control.compliant_hzd.samples import NAMES, constraints

    c = constraints(stride)
    stance = stride.mode == LOOP.system.phase_index("stance")
    kappa = stride.z[:, KAPPA]
    np.testing.assert_array_equal(c["q_Tor"][stance], stride.x("q_Tor")[stance])
    np.testing.assert_array_equal(c["q_LS"][~stance], stride.x("q_LS")[~stance])
    p = PLANT.pack()
    toe = [eqs.toe_position(np.ascontiguousarray(y[: dyn.N_Q]), p)[0] - y[dyn.X_CM]
           for y in stride.y[~stance]]  # fmt: skip
    np.testing.assert_allclose(c["toe_x_rel"][~stance], toe, rtol=0, atol=1e-14)
    for name, phase in zip(NAMES, (stance, stance, ~stance, ~stance), strict=True):
        assert np.isnan(c[name][~phase]).all() and np.isnan(c[f"{name}_d"][~phase]).all()
        assert np.max(np.abs(c[name][phase] - c[f"{name}_d"][phase])) < 1e-7, name
    assert np.isnan(c["s_mLS"][stance & (kappa == slots.SC)]).all()
    assert np.isnan(c["s_f"][stance]).all() and np.isnan(c["s_Tor"][~stance]).all()
    sd = stance & (kappa == slots.SD) & (c["s_Tor"] > 1.0)
    assert sd.sum() > 5
    for name, beta in (("q_Tor", "beta_Tor_lqr"), ("q_mLS", "beta_mLS_lqr")):
        np.testing.assert_array_equal(c[f"{name}_d"][sd],
                                      stride.z[sd, LOOP.discrete_names.index(beta)])  # fmt: skip
    for guard, phase, column, value in (("touchdown", "stance", 0, 0.0),
                                        ("max_compression", "stance", 1, 0.0),
                                        ("injection_end", "stance", 0, 1.0),
                                        ("stopper", "flight", 2, 0.0)):  # fmt: skip
        s = _event_samples(stride, guard, phase)[2][:, column]
        np.testing.assert_allclose(s, value, rtol=0, atol=1e-9, err_msg=guard)


def test_constraints_need_a_run_of_the_hzd_loop():
    from hopsim.control.compliant_hzd.samples import constraints

    passive = simulate(PLANT, START, t_end=0.05)
    with pytest.raises(ParameterError, match="compliant HZD"):
        constraints(passive)


def test_constraint_figure_has_the_six_rows(stride):
    """plot_constraints: per run the four constraints, each with its desired
    value, and the two rows of phase variables."""
    from hopsim.viz import thumper as fig

    figure = fig.plot_constraints({"a": stride, "b": stride}, "t")
    axes = np.array(figure.axes).reshape(6, 2)
    for ax in axes[:4, 0]:
        assert len([ln for ln in ax.get_lines() if ln.get_linestyle() == "--"]) == 1
    assert axes[4, 1].get_ylabel() == "$s$ in stance"
