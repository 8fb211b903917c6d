"""SLIP, pitching-SLIP and body-SLIP (Stivala 2023 §4): conservation laws,
the touchdown loss of the body-SLIP, the runs of §4.1–4.3 and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import (
    STARTS,
    assert_finite,
    event_observables,
    make_start,
    phase_segments,
)

from hopsim import SLIP, BodySLIP, ParameterError, PitchingSLIP, Status, simulate
from hopsim.models.slip import AL, DAL, DXC, DZC, touchdown_loss

BACKENDS = ("compiled", "reference")
ALL_RUNS: list = []  # every trajectory of this module, for the NaN check


def run(key, backend="compiled", strides=50, dt_sample=1e-3, **changes):
    model, y0 = make_start(key, **changes)
    tr = simulate(
        model,
        y0,
        backend=backend,
        stop_at="apex",
        stop_count=strides,
        t_end=1000.0,
        dt_sample=dt_sample,
    )
    ALL_RUNS.append(tr)
    return tr


def touchdowns_before_fall(tr) -> int:
    return len(tr.events_of("touchdown"))


def energy_over_run(tr):
    """E_total of all samples and of the states before and after every event."""
    eb, ea = event_observables(tr, "E_total")
    return np.concatenate([tr.observables["E_total"], eb, ea])


# --------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def conservative_runs():
    """50 strides of the SLIP (S §4.1.2) and of the stable pitching-SLIP gait
    (S Table 13, apex height corrected), both backends."""
    return {(key, b): run(key, b) for key in ("slip-stable", "pitch-T13") for b in BACKENDS}


@pytest.fixture(scope="module")
def body_runs():
    """Body-SLIP gaits 1 and 2 (S Tables 15, 16) without controller, and gait 1
    with J_c = 0, both backends, until they fall (at most 50 strides)."""
    runs = {}
    for b in BACKENDS:
        runs[("body-T15", b)] = run("body-T15", b)
        runs[("body-T16", b)] = run("body-T16", b)
        runs[("body-T15-Jc0", b)] = run("body-T15", b, J_c=0.0)
    return runs


@pytest.fixture(scope="module")
def fall_runs():
    """The unstable starts of S §4.1.4, §4.2.2 and §4.2.4.2 (and the Table 12
    gait with all four printed digits), run until they fall."""
    return {
        (key, b): run(key, b, strides=200, dt_sample=1e-2)
        for key in ("slip-unstable", "pitch-T14", "pitch-4242", "pitch-T12")
        for b in BACKENDS
    }


# --------------------------------------------------------------------------- D. conservation


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("key", ["slip-stable", "pitch-T13"])
def test_energy_conserved_over_50_strides(conservative_runs, key, backend):
    tr = conservative_runs[(key, backend)]
    assert tr.outcome.status == Status.COMPLETED
    assert len(tr.events_of("apex")) == 50
    E = energy_over_run(tr)
    E0 = E[0]
    drift = np.max(np.abs(E - E0)) / E0
    print(f"{key} {backend}: E0 = {E0:.6f} J, max relative drift {drift:.2e}")
    assert drift <= 1e-9


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("key", ["slip-stable", "pitch-T13"])
def test_energy_constant_in_each_flight(conservative_runs, key, backend):
    tr = conservative_runs[(key, backend)]
    model = tr.model
    n = 0
    for phase, ys in phase_segments(tr):
        if phase != "flight" or len(ys) < 3:
            continue
        E = model.observables(ys, np.zeros(len(ys), dtype=np.int64))["E_total"]
        assert np.max(np.abs(E - E[0])) / E[0] <= 1e-9
        n += 1
    assert n >= 49


def test_table13_energy(conservative_runs):
    """The corrected Table 13 apex has the printed energy E = 167.3822 J."""
    E0 = conservative_runs[("pitch-T13", "compiled")].observables["E_total"][0]
    assert abs(E0 - 167.3822) <= 0.05


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("key", ["body-T15", "body-T16", "body-T15-Jc0"])
def test_body_slip_energy_constant_in_each_phase(body_runs, key, backend):
    tr = body_runs[(key, backend)]
    model = tr.model
    E_scale = tr.observables["E_total"][0]
    n = 0
    for phase, ys in phase_segments(tr):
        if len(ys) < 2:
            continue
        mode = np.full(len(ys), model.system.phase_index(phase), dtype=np.int64)
        E = model.observables(ys, mode)["E_total"]
        assert np.max(np.abs(E - E[0])) / E_scale <= 1e-9, phase
        n += 1
    assert n >= 10


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("key", ["body-T15", "body-T16"])
def test_body_slip_touchdown_loss(body_runs, key, backend):
    """The energy drop at each touchdown is ΔE = m J_c μ² / (2 (J_c + m r0²)),
    and it is positive whenever μ_TD ≠ 0 (S §4.3.1)."""
    tr = body_runs[(key, backend)]
    p = tr.model.pack()
    r0 = tr.model.params.r0
    eb, ea = event_observables(tr, "E_total")
    tds = [i for i, e in enumerate(tr.events) if e.guard == "touchdown"]
    assert len(tds) >= 5
    losses = []
    for i in tds:
        y = tr.events[i].y_before
        drop = eb[i] - ea[i]
        loss = touchdown_loss(y, p)
        assert abs(drop - loss) <= 1e-9 * eb[i]
        mu = r0 * y[DAL] + math.cos(y[AL]) * y[DXC] + math.sin(y[AL]) * y[DZC]
        if abs(mu) > 1e-6:
            assert drop > 0.0
        losses.append(loss)
    # off the exact gait the landings are not loss-free
    assert max(losses) > 1e-4
    print(f"{key} {backend}: touchdown losses {[f'{x:.2e}' for x in losses]} J")


@pytest.mark.parametrize("backend", BACKENDS)
def test_body_slip_gait1_without_controller_runs_down(body_runs, backend):
    """S §4.3.2: the passive body-SLIP gaits are unstable; off the gait every
    landing costs energy, which nothing restores: E only ever decreases (at
    touchdowns) and the robot falls."""
    tr = body_runs[("body-T15", backend)]
    eb, ea = event_observables(tr, "E_total")
    E = np.concatenate([[tr.observables["E_total"][0]], np.ravel(np.column_stack([eb, ea]))])
    assert np.all(np.diff(E) <= 1e-9 * E[0])
    assert E[0] - E[-1] > 1e-2
    assert tr.outcome.status == Status.FELL


@pytest.mark.parametrize("backend", BACKENDS)
def test_body_slip_without_leg_inertia_is_lossless(body_runs, backend):
    tr = body_runs[("body-T15-Jc0", backend)]
    p = tr.model.pack()
    eb, ea = event_observables(tr, "E_total")
    tds = [i for i, e in enumerate(tr.events) if e.guard == "touchdown"]
    assert len(tds) >= 3
    for i in tds:
        assert touchdown_loss(tr.events[i].y_before, p) == 0.0
        assert abs(eb[i] - ea[i]) <= 1e-12


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize(
    "key", ["slip-stable", "pitch-T13", "body-T15", "body-T16", "body-T15-Jc0"]
)
def test_angular_momentum_about_foot_continuous_at_touchdown(
    conservative_runs, body_runs, key, backend
):
    tr = {**conservative_runs, **body_runs}[(key, backend)]
    lb, la = event_observables(tr, "l_f")
    tds = [i for i, e in enumerate(tr.events) if e.guard == "touchdown"]
    assert len(tds) >= 3
    for i in tds:
        assert abs(lb[i]) > 0.1  # a forward-running gait has l_f well away from 0
        assert abs(la[i] - lb[i]) <= 1e-9 * abs(lb[i])


# --------------------------------------------------------------------------- E. thesis runs


@pytest.mark.parametrize("backend", BACKENDS)
def test_slip_converges_to_stable_gait(conservative_runs, backend):
    """S §4.1.2: successive apex states (ẋ_c, z_c) agree to 1e-9 within 50
    strides and stay so."""
    tr = conservative_runs[("slip-stable", backend)]
    apex = tr.event_states("apex")[:, [1, 2]]
    step = np.max(np.abs(np.diff(apex, axis=0)), axis=1)
    below = np.nonzero(step <= 1e-9)[0]
    assert below.size
    k = int(below[0])
    print(
        f"slip-stable {backend}: apex map converged to 1e-9 at stride {k + 1}; "
        f"apex (xd_c, z_c) = {apex[-1]}"
    )
    assert k < 49
    assert np.all(step[k:] <= 1e-9)
    # the converged gait is not the start: the SLIP did move to another member
    assert np.max(np.abs(apex[-1] - [3.0, 0.26])) > 1e-3


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize(
    ("key", "max_steps", "near_periodic"),
    [
        ("slip-unstable", 30, 1e-3),  # S §4.1.4: "falls ... after ten steps"
        ("pitch-T14", 200, 1e-4),  # S §4.2.2: "eventually falls"
        ("pitch-4242", 200, None),  # S §4.2.4.2: "falls to the ground after 24 steps"
        ("pitch-T12", 200, 1e-2),  # Table 12 with four digits
    ],
)
def test_unstable_gaits_fall(fall_runs, key, backend, max_steps, near_periodic):
    """The unstable gaits fall (step counts depend on the digits kept:
    CONVENTIONS.md says treat them as qualitative)."""
    tr = fall_runs[(key, backend)]
    assert tr.outcome.status == Status.FELL, tr.outcome.reason
    assert tr.outcome.reason.startswith("fell:")
    steps = touchdowns_before_fall(tr)
    print(
        f"{key} {backend}: fell after {steps} steps at t = {tr.events[-1].t:.4f} s "
        f"({tr.outcome.reason.split(';')[0]})"
    )
    assert 3 <= steps <= max_steps
    if near_periodic is not None:
        # started on a (numerically) periodic gait: the first stride returns close
        _, y0 = make_start(key)
        a1 = tr.event_states("apex")[0]
        shift = 0.0 if key.startswith("slip") else -2.0 * math.pi  # one somersault
        d = np.abs(a1[[1, 2, 4, 5]] - y0[[1, 2, 4, 5]] - [0.0, 0.0, shift, 0.0])
        assert np.max(d) <= near_periodic


def test_fall_step_counts_agree_between_backends(fall_runs):
    for key in ("slip-unstable", "pitch-T14", "pitch-4242", "pitch-T12"):
        comp, ref = fall_runs[(key, "compiled")], fall_runs[(key, "reference")]
        assert touchdowns_before_fall(comp) == touchdowns_before_fall(ref)
        assert abs(comp.events[-1].t - ref.events[-1].t) <= 1e-6


# --------------------------------------------------------------------------- α is an angle


def stance_state(model, alpha, alphad, r, rd):
    """A stance state with the foot at the origin (x_c = −r sin α, z_c = r cos α)."""
    s, c = math.sin(alpha), math.cos(alpha)
    return model.state(
        x_c=-r * s,
        xd_c=-rd * s - r * alphad * c,
        z_c=r * c,
        zd_c=rd * c - r * alphad * s,
        alpha=alpha,
        alphad=alphad,
        r=r,
        rd=rd,
    )


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("turns", [0, -1, 1])
def test_outcome_is_2pi_periodic_in_alpha(backend, turns):
    """A pitching-SLIP stance start with the leg near horizontal that tips over
    in its stance: the same run with α shifted by whole turns (as after
    somersaults) must end the same way, with the leg_horizontal fall at the
    same time."""
    model = PitchingSLIP()
    r0 = model.params.r0
    ref = simulate(
        model,
        stance_state(model, 1.5, 1.0, 0.8 * r0, -1.0),
        phase="stance",
        t_end=5.0,
        dt_sample=0,
        backend=backend,
    )
    assert ref.outcome.status == Status.FELL and ref.events[-1].guard == "leg_horizontal"
    y0 = stance_state(model, 1.5 + 2.0 * math.pi * turns, 1.0, 0.8 * r0, -1.0)
    tr = simulate(model, y0, phase="stance", t_end=5.0, dt_sample=0, backend=backend)
    ALL_RUNS.append(tr)
    assert [e.guard for e in tr.events] == [e.guard for e in ref.events]
    assert tr.outcome.status == Status.FELL
    assert abs(tr.events[-1].t - ref.events[-1].t) <= 1e-9


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_touchdown_that_would_pull_ends_as_contact_lost_there(backend):
    """A pitching-SLIP hop whose second touchdown, with the leg 88° from the
    vertical, leaves the COM moving away from the foot (ṙ⁺ > 0): the leg
    would stretch past r0 and pull, F_N = K_r (r0 − r) cos α < 0 from the
    touchdown on, though F_N = 0 at the touchdown itself. The run ends as
    contact lost at the touchdown (the grazing rule of hopsim.hybrid.system),
    not with a stance on a pulling leg."""
    model = PitchingSLIP()
    r0 = model.params.r0
    y0 = stance_state(model, 1.3, 1.0, 0.9 * r0, -1.0)
    tr = simulate(model, y0, phase="stance", t_end=5.0, dt_sample=0, backend=backend)
    ALL_RUNS.append(tr)
    assert [e.guard for e in tr.events] == ["bottom", "liftoff", "touchdown", "contact_lost"]
    assert tr.outcome.status == Status.CONTACT_LOST
    touchdown, lost = tr.events[-2:]
    assert touchdown.y_after[7] > 1.0  # ṙ⁺ (index of rd in the state)
    assert model.state_names[7] == "rd"
    assert abs(lost.t - touchdown.t) <= 1e-12


# --------------------------------------------------------------------------- F. outcomes, bad input


@pytest.mark.parametrize("backend", BACKENDS)
def test_backward_touchdown_angle_falls_without_raising(backend):
    """α_TD = −0.3011 cannot lift off properly (CONVENTIONS.md): a FELL outcome
    with a reason, never an exception."""
    model = SLIP(alpha_TD=-0.3011)
    y0 = model.state(x_c=0.0, xd_c=2.26, z_c=0.9169, alpha=-0.3011)
    tr = simulate(model, y0, t_end=50.0, backend=backend)
    ALL_RUNS.append(tr)
    assert tr.outcome.status == Status.FELL
    assert "fell" in tr.outcome.reason and "t =" in tr.outcome.reason
    assert tr.events[-1].kind == "fall"
    assert touchdowns_before_fall(tr) <= 2


def test_unknown_parameter_names_it_and_the_known_ones():
    with pytest.raises(ParameterError) as err:
        SLIP(foo=1)
    msg = str(err.value)
    assert "foo" in msg
    for name in ("m", "K_r", "r0", "g", "alpha_TD"):
        assert name in msg


@pytest.mark.parametrize(("name", "value"), [("m", -1.0), ("K_r", 0.0), ("r0", 0.0)])
def test_out_of_range_parameter(name, value):
    with pytest.raises(ParameterError) as err:
        SLIP(**{name: value})
    msg = str(err.value)
    assert msg.startswith(f"{name} = ")
    assert f"{name} must be > 0" in msg


@pytest.mark.parametrize("cls", [SLIP, BodySLIP])
def test_foot_below_ground_raises(cls):
    model = cls()
    alpha = 0.35 if cls is SLIP else 0.0
    y0 = model.state(x_c=0.0, xd_c=1.0, z_c=0.5 * model.params.r0, alpha=alpha)
    with pytest.raises(ParameterError, match="below the ground"):
        simulate(model, y0)


def test_bad_backend_raises():
    model, y0 = make_start("slip-stable")
    with pytest.raises(ValueError, match="backend"):
        simulate(model, y0, backend="matlab")


def test_every_start_is_admissible():
    for key in STARTS:
        model, y0 = make_start(key)
        model.validate_state(y0, model.system.phase_index("flight"))


def test_no_nan_in_any_run(conservative_runs, body_runs, fall_runs):
    assert len(ALL_RUNS) >= 18
    for tr in ALL_RUNS:
        assert_finite(tr)
