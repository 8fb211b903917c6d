"""Engine tests: closed-form flight, the half-open trigger rule, compiled vs
reference agreement, outcomes (chattering), event-location precision.

Model-independent checks use the bouncing ball of ``conftest.py``, which both
engines integrate numerically (it declares no closed form).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from conftest import (
    ALPHA_AP,
    assert_finite,
    ball_impact_times,
    make_start,
    max_event_difference,
)
from scipy.optimize import brentq

from hopsim import PitchingSLIP, Status, simulate
from hopsim.models.slip import AL, DAL, DZC, ZC

G = 9.81
BACKENDS = ("compiled", "reference")


# --------------------------------------------------------------------------- helpers


def foot_height(tau, y0, r0, g=G):
    """h(τ) = z0 + ż0 τ − g τ²/2 − r0 cos(α0 + α̇ τ) of a flight from y0."""
    return y0[ZC] + y0[DZC] * tau - 0.5 * g * tau * tau - r0 * np.cos(y0[AL] + y0[DAL] * tau)


def brute_force_touchdown(y0, r0, n=2_000_001, g=G):
    """Earliest downward zero of the foot height after it was strictly above
    ground, from a uniform grid of ``n`` points refined by brentq."""
    z_low = y0[ZC] + r0  # beyond this drop the foot is surely below ground
    t_max = (y0[DZC] + math.sqrt(y0[DZC] ** 2 + 2.0 * g * z_low)) / g
    tau = np.linspace(0.0, t_max, n)
    h = foot_height(tau, y0, r0, g)
    above = np.nonzero(h > 0.0)[0]
    assert above.size, "foot never above ground"
    first = above[0]
    below = np.nonzero(h[first:] <= 0.0)[0]
    assert below.size, "no touchdown on the grid"
    i = first + below[0]
    return brentq(lambda s: foot_height(s, y0, r0, g), tau[i - 1], tau[i], xtol=1e-15, rtol=1e-15)


def flights(tr, y0, t0=0.0):
    """(state at the flight start, flight duration) of every flight that ends
    in a touchdown, for a run started in flight from y0 at t0."""
    out = []
    t_start, y_start = t0, y0
    for e in tr.events:
        if e.guard == "touchdown":
            out.append((y_start, e.t - t_start))
        if e.phase_after == "flight" and e.phase_before == "stance":
            t_start, y_start = e.t, e.y_after
    return out


# --------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def slip_run():
    """S §4.1.2 start, 20 apexes, compiled closed-form flight, events only."""
    model, y0 = make_start("slip-stable")
    tr = simulate(model, y0, stop_at="apex", stop_count=20, t_end=100.0, dt_sample=0)
    assert tr.outcome.status == Status.COMPLETED
    return model, y0, tr


# case -> strides compared. The Table 14 gait is "very unstable": any difference
# between the engines (truncation error ~1e-13) grows about five-fold per stride,
# so 1e-9 holds for its first five strides; its full run to the fall is compared
# with a tolerance that allows for that growth (test_very_unstable_gait_to_the_fall).
C_CASES = {"slip-stable": 10, "pitch-T12": 10, "pitch-T14": 5, "body-T15": 10}


def run_pair(key, strides, dt_sample=1e-3):
    model, y0 = make_start(key)
    return tuple(
        simulate(
            model,
            y0,
            backend=b,
            stop_at="apex",
            stop_count=strides,
            t_end=100.0,
            rtol=1e-11,
            atol=1e-12,
            dt_sample=dt_sample,
        )
        for b in BACKENDS
    )


@pytest.fixture(scope="module")
def pair_runs():
    """The C cases on both backends (rtol 1e-11, atol 1e-12)."""
    return {key: run_pair(key, n) for key, n in C_CASES.items()}


# --------------------------------------------------------------------------- A. closed forms


@pytest.mark.parametrize(
    ("z0", "alpha"), [(0.26, 0.35), (0.9169, 0.3011), (0.25, 0.0), (0.30, -0.2)]
)
def test_slip_touchdown_time_from_apex(z0, alpha):
    """Touchdown from an apex at rest in z: τ = sqrt(2 (z0 − r0 cos α)/g)."""
    model, _ = make_start("slip-stable", alpha_TD=alpha)
    y0 = model.state(x_c=0.0, xd_c=3.0, z_c=z0, zd_c=0.0, alpha=alpha)
    tr = simulate(model, y0, stop_at="touchdown", dt_sample=0)
    (td,) = tr.events
    r0 = model.params.r0
    expected = math.sqrt(2.0 * (z0 - r0 * math.cos(alpha)) / G)
    assert td.guard == "touchdown"
    assert abs(td.t - expected) <= 1e-12
    # the logged pre-impact state is the ballistic one at that time
    assert abs(td.y_before[DZC] + G * expected) <= 1e-12
    assert abs(td.y_before[ZC] - r0 * math.cos(alpha)) <= 1e-12


def test_slip_apex_and_flight_time_after_liftoff(slip_run):
    """After each lift-off: apex height z_LO + ż_LO²/(2g) at ż_LO/g later, and the
    next touchdown at the root of z_LO + ż_LO τ − g τ²/2 = r0 cos α_TD."""
    model, _, tr = slip_run
    r0, alpha_td = model.params.r0, model.params.alpha_TD
    ev = tr.events
    checked = 0
    for i, e in enumerate(ev):
        if e.guard != "liftoff" or i + 2 >= len(ev):
            continue
        lo = e.y_after
        assert lo[AL] == alpha_td and lo[DAL] == 0.0  # eq. (25)
        apex, td = ev[i + 1], ev[i + 2]
        assert (apex.guard, td.guard) == ("apex", "touchdown")
        assert abs(apex.y_before[ZC] - (lo[ZC] + lo[DZC] ** 2 / (2.0 * G))) <= 1e-12
        assert abs((apex.t - e.t) - lo[DZC] / G) <= 1e-12
        c = lo[ZC] - r0 * math.cos(alpha_td)
        tau = (lo[DZC] + math.sqrt(lo[DZC] ** 2 + 2.0 * G * c)) / G
        assert abs((td.t - e.t) - tau) <= 1e-12
        checked += 1
    assert checked >= 15


@pytest.mark.parametrize("key", ["pitch-T12", "pitch-T14", "body-T15"])
def test_somersault_touchdown_is_earliest_root(key):
    """Every flight of a somersaulting run ends at the earliest downward root of
    h(τ): h > 0 on a dense grid before it, and it matches a brute-force root."""
    model, y0 = make_start(key)
    tr = simulate(model, y0, stop_at="apex", stop_count=6, t_end=100.0, dt_sample=0)
    r0 = model.params.r0
    fl = flights(tr, y0)
    assert len(fl) >= 4
    for y_start, tau in fl:
        s = np.linspace(0.0, tau, 200_001)[1:-1]
        assert np.all(foot_height(s, y_start, r0) > 0.0)
        assert foot_height(tau, y_start, r0) <= 1e-15  # post-trigger side
        assert abs(tau - brute_force_touchdown(y_start, r0)) <= 1e-9


def graze_start(alphad: float, depth: float):
    """A pitching-SLIP apex (α = π) whose fast-rotating leg sweeps the foot
    ``depth`` metres below the ground (negative: above) for a moment near α = 0,
    long before the solid touchdown one revolution later."""
    model = PitchingSLIP()
    r0 = model.params.r0
    period = math.pi / abs(alphad)
    s = np.linspace(0.5 * period, 1.5 * period, 2_000_001)
    base = -0.5 * G * s**2 - r0 * np.cos(ALPHA_AP + alphad * s)
    z0 = -float(base.min()) - depth
    return model, model.state(alpha=ALPHA_AP, alphad=alphad, xd_c=1.0, z_c=z0)


def test_grazing_touchdown_is_found():
    """A dip of 1 µm lasting ~0.1 ms, between two samples of any reasonable
    step-based search: the closed form must still find it."""
    model, y0 = graze_start(-50.0, 1e-6)
    r0 = model.params.r0
    tr = simulate(model, y0, stop_at="touchdown", dt_sample=0)
    (td,) = tr.events
    root = brute_force_touchdown(y0, r0)
    assert root < 0.07  # the graze near α = 0, not the touchdown one turn later (~0.167 s)
    assert abs(td.t - root) <= 1e-9
    # the case is nasty: a search with the rotation-bounded step 0.1/|α̇| sees
    # the foot above ground at every sample before the later root
    coarse = np.arange(0.0, 0.16, 0.1 / 50.0)
    assert np.all(foot_height(coarse, y0, r0) > 0.0)


def test_near_graze_is_not_a_touchdown():
    """The foot passes 1 µm above the ground: the touchdown is the later root."""
    model, y0 = graze_start(-50.0, -1e-6)
    tr = simulate(model, y0, stop_at="touchdown", dt_sample=0)
    (td,) = tr.events
    root = brute_force_touchdown(y0, model.params.r0)
    assert root > 0.1
    assert abs(td.t - root) <= 1e-9


@pytest.mark.xfail(
    strict=True,
    reason="reference engine: integrated flight checks the foot height only at step "
    "ends (max_step = 0.1 rad of leg rotation) and misses grazing touchdowns "
    "shallower than ~1e-4 m",
)
def test_grazing_touchdown_reference():
    model, y0 = graze_start(-50.0, 1e-6)
    tr = simulate(model, y0, stop_at="touchdown", dt_sample=0, backend="reference")
    assert abs(tr.events[0].t - brute_force_touchdown(y0, model.params.r0)) <= 1e-9


def short_hop():
    """A pitching-SLIP stance start whose lift-off is followed by a 12 ms hop
    with the foot at most 0.18 mm above ground (leg near horizontal)."""
    model = PitchingSLIP()
    r0, al, dal, r, rd = model.params.r0, 1.4, 0.5, 0.95 * model.params.r0, -0.5
    s, c = math.sin(al), math.cos(al)
    y0 = model.state(
        x_c=-r * s,
        xd_c=-rd * s - r * dal * c,
        z_c=r * c,
        zd_c=rd * c - r * dal * s,
        alpha=al,
        alphad=dal,
        r=r,
        rd=rd,
    )
    return model, y0, r0


@pytest.mark.parametrize(
    "backend",
    [
        "compiled",
        pytest.param(
            "reference",
            marks=pytest.mark.xfail(
                strict=True,
                reason="reference engine: a guard is armed only when seen on its "
                "pre-trigger side at a step end; a hop shorter than the first "
                "integrator step never arms the touchdown guard, the run falls "
                "(com_ground) instead",
            ),
        ),
    ],
)
def test_short_hop_touchdown(backend):
    model, y0, r0 = short_hop()
    tr = simulate(model, y0, phase="stance", t_end=5.0, dt_sample=0, backend=backend)
    seq = [e.guard for e in tr.events]
    assert seq[:3] == ["bottom", "liftoff", "touchdown"]
    lo, td = tr.events[1], tr.events[2]
    assert abs((td.t - lo.t) - brute_force_touchdown(lo.y_after, r0)) <= 1e-9


# --------------------------------------------------------------------------- B. half-open rule


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("key", ["slip-stable", "pitch-T12"])
def test_apex_start_does_not_fire_apex(key, backend):
    model, y0 = make_start(key)
    assert y0[DZC] == 0.0
    tr = simulate(
        model, y0, stop_at="apex", stop_count=3, t_end=100.0, dt_sample=0, backend=backend
    )
    assert tr.events[0].guard == "touchdown"
    assert tr.events[0].t > 0.05
    assert all(e.t > 0.0 for e in tr.events)


@pytest.mark.parametrize("key", C_CASES)
def test_apexes_one_stride_apart(pair_runs, key):
    """Between two apexes lies exactly one stride: touchdown, bottom, lift-off."""
    for tr in pair_runs[key]:
        seq = [e.guard for e in tr.events]
        apexes = [i for i, g in enumerate(seq) if g == "apex"]
        assert len(apexes) >= 3
        for i, j in itertools.pairwise(apexes):
            assert seq[i + 1 : j] == ["touchdown", "bottom", "liftoff"]
            assert tr.events[j].t - tr.events[i].t > 0.1


@pytest.mark.parametrize("key", C_CASES)
def test_no_event_logged_twice(pair_runs, key):
    """Event times strictly increase: no guard re-fires right after an event."""
    for tr in pair_runs[key]:
        t = np.array([e.t for e in tr.events])
        assert np.all(np.diff(t) > 1e-6), [(e.guard, e.t) for e in tr.events]


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize(("model_key", "alphad"), [("slip-stable", 0.0), ("pitch-T12", -3.0)])
def test_foot_on_ground_moving_up_does_not_touch_down(model_key, alphad, backend):
    """Foot exactly at ground height, rising: no touchdown at t = 0; with a
    still leg the apex is at ż/g and the touchdown at 2 ż/g."""
    model, _ = make_start(model_key)
    r0, alpha, zd = model.params.r0, 0.35, 1.0  # 0.35 is also the SLIP's alpha_TD
    y0 = model.state(
        x_c=0.0, xd_c=2.0, z_c=r0 * math.cos(alpha), zd_c=zd, alpha=alpha, alphad=alphad
    )
    tr = simulate(model, y0, stop_at="touchdown", dt_sample=0, backend=backend)
    seq = [e.guard for e in tr.events]
    assert seq == ["apex", "touchdown"]
    tol = 1e-12 if backend == "compiled" else 1e-10
    assert abs(tr.events[0].t - zd / G) <= tol
    if alphad == 0.0:
        assert abs(tr.events[1].t - 2.0 * zd / G) <= tol
    else:
        assert abs(tr.events[1].t - brute_force_touchdown(y0, r0)) <= 1e-9


@pytest.mark.parametrize("backend", BACKENDS)
def test_ball_half_open(ball_cls, backend):
    """Model-independent: a ball at its top (v = 0) does not fire 'top' at t = 0;
    a ball on the ground moving up does not fire 'impact' at t = 0."""
    ball = ball_cls(e=1.0)
    tr = simulate(
        ball,
        ball.state(z=1.0, v=0.0),
        max_events=2,
        dt_sample=0,
        backend=backend,
        disable=("impact_b",),
    )
    assert [e.guard for e in tr.events] == ["impact", "top"]
    assert abs(tr.events[0].t - math.sqrt(2.0 / G)) <= 1e-12
    tr = simulate(
        ball,
        ball.state(z=0.0, v=2.0),
        max_events=2,
        dt_sample=0,
        backend=backend,
        disable=("impact_b",),
    )
    assert [e.guard for e in tr.events] == ["top", "impact"]
    assert abs(tr.events[0].t - 2.0 / G) <= 1e-12
    assert abs(tr.events[1].t - 4.0 / G) <= 1e-12


# ----------------------------------------------------------------------- C. compiled vs reference


@pytest.mark.parametrize("key", C_CASES)
def test_compiled_matches_reference(pair_runs, key):
    comp, ref = pair_runs[key]
    assert [e.guard for e in comp.events] == [e.guard for e in ref.events]
    assert comp.outcome.status == ref.outcome.status
    assert len(comp.events) >= 20
    dt, dy = max_event_difference(comp, ref)
    print(
        f"{key}: {len(comp.events)} events, {comp.outcome.status.name}, "
        f"max |dt| = {dt:.2e} s, max |dy| = {dy:.2e}"
    )
    assert dt <= 1e-9
    assert dy <= 1e-9
    # the samples agree too (they lie on one global grid)
    assert comp.t.shape == ref.t.shape
    assert np.max(np.abs(comp.t - ref.t)) <= 1e-9
    assert np.max(np.abs(comp.y - ref.y)) <= 1e-8


@pytest.mark.parametrize(
    "name", ["N_STAGES", "N_STAGES_EXTENDED", "INTERPOLATOR_POWER", "A", "B", "C", "E3", "E5", "D"]
)
def test_dop853_tableau_is_scipys(name):
    """The compiled stepper's copy of the DOP853 tableau (kept so that a process
    need not import scipy.integrate) equals the one scipy's reference path
    steps with, bit for bit."""
    from scipy.integrate._ivp import dop853_coefficients as scipys

    from hopsim.hybrid import dop853_tableau as ours

    theirs, mine = np.asarray(getattr(scipys, name)), np.asarray(getattr(ours, name))
    assert mine.dtype == theirs.dtype and mine.shape == theirs.shape
    assert mine.tobytes() == theirs.tobytes()


def test_dop853_step_matches_the_tableau():
    """The stepper's written-out stages (:func:`hopsim.hybrid.dop853._stepper_source`)
    against one DOP853 step done with scipy's tableau in numpy, as scipy's
    ``rk_step``, ``_estimate_error_norm`` and ``_dense_output_impl`` do it, on a
    nonlinear field: stages, 8th-order solution, error norm and dense-output
    coefficients to rounding."""
    from numba import njit
    from scipy.integrate._ivp import dop853_coefficients as tab

    from hopsim.hybrid import dop853 as rk

    @njit
    def field(mode, t, y, p, dy):
        for i in range(y.shape[0]):
            dy[i] = math.sin(p[0] * y[(i + 1) % y.shape[0]]) - 0.3 * t * y[i]

    @njit
    def one_step(t, y, h, p, rtol, atol):
        n = y.shape[0]
        K = np.zeros((rk.N_STAGES_EXTENDED, n))
        F = np.empty((rk.INTERPOLATOR_POWER, n))
        f0, y_new, work = np.empty(n), np.empty(n), np.empty(2 * n)
        field(0, t, y, p, f0)
        rk.rk_step(field, 0, t, y, f0, h, p, K, y_new, work)
        err = rk.error_norm(K, h, y, y_new, rtol, atol)
        rk.dense_coefficients(field, 0, t, h, y, y_new, K[rk.N_STAGES], p, K, F, work)
        return K, y_new, err, F

    def f(t, y):
        return np.sin(p[0] * np.roll(y, -1)) - 0.3 * t * y

    p, t, h, rtol, atol = np.array([1.7]), 0.4, 0.05, 1e-9, 1e-10
    y = np.array([0.3, -1.2, 0.8, 2.1, -0.4, 0.05, 1.1])
    K, y_new, err, F = one_step(t, y, h, p, rtol, atol)
    n_s = tab.N_STAGES
    Kr = np.zeros((tab.N_STAGES_EXTENDED, len(y)))
    Kr[0] = f(t, y)
    for s in range(1, n_s):
        Kr[s] = f(t + tab.C[s] * h, y + h * (tab.A[s, :s] @ Kr[:s]))
    y_ref = y + h * (tab.B @ Kr[:n_s])
    Kr[n_s] = f(t + h, y_ref)
    scale = atol + np.maximum(np.abs(y), np.abs(y_ref)) * rtol
    e5, e3 = (Kr[: n_s + 1].T @ tab.E5) / scale, (Kr[: n_s + 1].T @ tab.E3) / scale
    den = np.sum(e5**2) + 0.01 * np.sum(e3**2)
    err_ref = abs(h) * np.sum(e5**2) / np.sqrt(den * len(y))
    for s in range(n_s + 1, tab.N_STAGES_EXTENDED):
        Kr[s] = f(t + tab.C[s] * h, y + h * (tab.A[s, :s] @ Kr[:s]))
    delta = y_ref - y
    F_ref = np.vstack(
        [delta, h * Kr[0] - delta, 2 * delta - h * (Kr[n_s] + Kr[0]), h * (tab.D @ Kr)]
    )
    np.testing.assert_allclose(K, Kr, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(y_new, y_ref, rtol=1e-15, atol=1e-15)
    # the estimate Σ E5_j K_j cancels O(1) stages down to ~1e-13 here, so the
    # two summation orders agree to ~1e-16 / 1e-13 relative, not to rounding
    assert err == pytest.approx(err_ref, rel=1e-3)
    # rows 3.. (h D K) cancel too: rounding relative to the stages' size h |K|
    np.testing.assert_allclose(F, F_ref, rtol=1e-12, atol=1e-12 * h * np.abs(Kr).max())


def test_very_unstable_gait_to_the_fall():
    """Table 14 start until it falls (8 strides): same events and outcome; the
    engine difference grows with the gait's instability but stays below 1e-7."""
    comp, ref = run_pair("pitch-T14", 200, dt_sample=0)
    assert comp.outcome.status == ref.outcome.status == Status.FELL
    assert [e.guard for e in comp.events] == [e.guard for e in ref.events]
    dt, dy = max_event_difference(comp, ref)
    print(f"pitch-T14 to the fall: max |dt| = {dt:.2e} s, max |dy| = {dy:.2e}")
    assert dt <= 1e-8 and dy <= 1e-7


@pytest.mark.parametrize("key", C_CASES)
def test_no_nan_in_engine_runs(pair_runs, key):
    for tr in pair_runs[key]:
        assert_finite(tr)


# --------------------------------------------------------------------------- F. ball: chattering


@pytest.mark.parametrize("backend", BACKENDS)
def test_zeno_ball_is_chattering(ball_cls, backend):
    """Restitution 0.5: bounce intervals halve, the impacts accumulate at
    t* = t1 (1 + 2e/(1−e)); the run must end as CHATTERING shortly before t*."""
    ball = ball_cls(e=0.5)
    tr = simulate(
        ball,
        ball.state(z=1.0, v=0.0),
        t_end=10.0,
        dt_sample=1e-3,
        backend=backend,
        disable=("impact_b",),
    )
    assert tr.outcome.status == Status.CHATTERING
    assert "chattering" in tr.outcome.reason
    t1 = math.sqrt(2.0 / G)
    t_star = t1 * (1.0 + 2.0 * 0.5 / (1.0 - 0.5))
    assert t_star - 1e-3 < tr.events[-1].t < t_star
    impacts = np.array([e.t for e in tr.events if e.guard == "impact"])
    assert len(impacts) >= 10
    assert np.max(np.abs(impacts - ball_impact_times(1.0, 0.5, len(impacts)))) <= 1e-12
    intervals = np.diff(impacts)
    np.testing.assert_allclose(intervals[1:] / intervals[:-1], 0.5, rtol=1e-6)
    assert_finite(tr)


# --------------------------------------------------------------------------- F/G. ball: precision


@pytest.fixture(scope="module")
def elastic_ball_runs(ball_cls):
    ball = ball_cls(e=1.0)
    return tuple(
        simulate(
            ball,
            ball.state(z=1.0, v=0.0),
            t_end=20.0,
            dt_sample=1e-2,
            backend=b,
            disable=("impact_b",),
        )
        for b in BACKENDS
    )


@pytest.mark.parametrize("i", [0, 1])
def test_elastic_ball_event_times(elastic_ball_runs, i):
    """Integrated (no closed form) impacts and tops at the closed-form times to
    1e-12 s over 22 bounces; the state at each impact is (0, ∓sqrt(2 g z0))."""
    tr = elastic_ball_runs[i]
    assert tr.outcome.status == Status.COMPLETED
    impacts = [e for e in tr.events if e.guard == "impact"]
    tops = [e for e in tr.events if e.guard == "top"]
    assert len(impacts) == 22 and len(tops) == 22
    t_imp = np.array([e.t for e in impacts])
    expected = ball_impact_times(1.0, 1.0, len(impacts))
    err = np.max(np.abs(t_imp - expected))
    err_top = np.max(np.abs(np.array([e.t for e in tops]) - (expected + math.sqrt(2.0 / G))))
    print(f"{tr.backend}: max impact-time error {err:.2e} s, top {err_top:.2e} s")
    assert err <= 1e-12
    assert err_top <= 1e-12
    v1 = math.sqrt(2.0 * G)
    for e in impacts:
        assert abs(e.y_before[0]) <= 1e-12 and abs(e.y_before[1] + v1) <= 1e-11
        assert e.y_after[0] == 0.0 and e.y_after[1] == -e.y_before[1]
    # energy of the elastic ball is conserved through the impacts
    E = tr.model.observables(tr.y, tr.mode)["E_total"]
    assert np.max(np.abs(E - G)) / G <= 1e-11
    assert_finite(tr)


def test_elastic_ball_compiled_matches_reference(elastic_ball_runs):
    comp, ref = elastic_ball_runs
    assert [e.guard for e in comp.events] == [e.guard for e in ref.events]
    assert comp.outcome.status == ref.outcome.status
    dt, dy = max_event_difference(comp, ref)
    assert dt <= 1e-12 and dy <= 1e-11
    assert np.max(np.abs(comp.y - ref.y)) <= 1e-11


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize(("offset", "winner"), [(1e-14, "impact"), (1e-6, "impact_b")])
def test_tie_rule(ball_cls, backend, offset, winner):
    """Two guards with roots closer than TIE_TIME: the one declared first wins,
    although the other root is (numerically) earlier; farther apart, the earlier
    root wins."""
    ball = ball_cls(e=1.0, offset=offset)
    tr = simulate(ball, ball.state(z=1.0, v=0.0), max_events=1, dt_sample=0, backend=backend)
    assert tr.events[0].guard == winner
    expected = math.sqrt(2.0 * (1.0 - (offset if winner == "impact_b" else 0.0)) / G)
    assert abs(tr.events[0].t - expected) <= 1e-12


def test_bad_backend_raises(ball_cls):
    ball = ball_cls()
    with pytest.raises(ValueError, match="backend"):
        simulate(ball, backend="fortran")


def test_a_replaced_system_compiles_its_own_kernel():
    """dataclasses.replace() of a system (here: the pitching SLIP with its
    flight integrated instead of in closed form) must not reuse the
    original's kernel."""
    import dataclasses

    from hopsim.hybrid.compiled import build_kernel, build_section_map

    model = PitchingSLIP()
    SYSTEM = model.system
    phases = tuple(dataclasses.replace(ph, closed_form=False) for ph in SYSTEM.phases)
    other = dataclasses.replace(SYSTEM, phases=phases, flow=None, event_time=None)
    assert build_kernel(other) is not build_kernel(SYSTEM)
    y0, p = model.state(zd_c=0.5), model.pack()  # rising: apex, then touchdown
    a = build_section_map(SYSTEM, "touchdown")(y0, 0, p, 60.0, 1e-11, 1e-12)[3]
    b = build_section_map(other, "touchdown")(y0, 0, p, 60.0, 1e-11, 1e-12)[3]
    assert 0.0 < np.max(np.abs(a - b)) < 1e-9  # two paths, one answer
