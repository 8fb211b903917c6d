"""Physics invariants as hypothesis properties (issue 13 part 6), over every
registered model that has the structure the invariant needs:

* energy is conserved by the passive conservative models, over long runs too;
* the compiled engine and the scipy reference give the same events at the
  same times;
* no touchdown is missed in flight: the foot height of the samples never
  crosses the ground downwards without a touchdown event;
* the energy lost at each touchdown equals the model's closed form
  (``touchdown_loss`` / ``impact_loss`` of its module).

Starts are points of the model's apex section (or its default state) moved by
plausible amounts; a start the model refuses is skipped, a run that falls is
checked up to its fall."""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest
from conftest import make_start
from fuzz_cases import PROFILE
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from hopsim.hybrid.simulate import simulate
from hopsim.models import MODELS, SLIP
from hopsim.params import ParameterError

EXAMPLES = {"short": 25, "long": 400}[PROFILE]
SETTINGS = settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize=PROFILE == "short",
    database=None,
    suppress_health_check=list(HealthCheck),
)


# models whose default state falls at once start from a thesis gait instead
GAIT_STARTS = {"pitching-slip": "pitch-T12", "body-slip": "body-T15"}


def _base(name: str):
    """(model, a start state, its phase, its apex section): the model's default
    state or its thesis gait (:data:`GAIT_STARTS`)."""
    if name in GAIT_STARTS:
        m, y0 = make_start(GAIT_STARTS[name])
    else:
        m = MODELS[name]()
        y0 = m.state()
    apex = m.sections().get("apex")
    return m, y0, m.initial_phase if apex is None else apex.phase, apex


@st.composite
def plausible_start(draw, name: str, spread: float = 0.1):
    """A start near the model's default apex: each reduced coordinate moved by
    up to ``spread`` × max(|value|, 1)."""
    m, y0, phase, apex = _base(name)
    if apex is None:
        idx = range(len(y0))
        x = y0.copy()
    else:
        x = apex.reduce(m.state_names, y0)
        idx = range(len(x))
    for i in idx:
        x[i] += draw(st.floats(-spread, spread)) * max(abs(x[i]), 1.0)
    if apex is not None:
        try:
            y = apex.lift(m.state_names, x)
        except ParameterError:
            assume(False)
    else:
        y = x
    try:
        m.validate_state(y, m.system.phase_index(phase))
    except ParameterError:
        assume(False)
    return m, y, phase


def _energy(model, y: np.ndarray, phase: str) -> float:
    mode = np.array([model.system.phase_index(phase)])
    return float(model.observables(y[None, :], mode)["E_total"][0])


CONSERVATIVE = [n for n in sorted(MODELS) if MODELS[n].conservative]


@pytest.mark.parametrize("name", CONSERVATIVE)
def test_energy_is_conserved(name):
    @SETTINGS
    @given(plausible_start(name))
    def prop(start):
        m, y0, phase = start
        tr = simulate(m, y0, phase=phase, t_end=5.0, dt_sample=1e-2)
        E = m.observe(tr.y, tr.mode, tr.t, tr.z)["E_total"]
        assert np.max(np.abs(E - E[0])) <= 1e-8 * max(abs(E[0]), 1.0)

    prop()


@settings(SETTINGS, max_examples=3 if PROFILE == "short" else 50)
@given(st.floats(-0.05, 0.05), st.floats(-0.005, 0.005))
def test_energy_is_conserved_over_a_thousand_strides(dxd, dz):
    """Starts in the basin of the stable SLIP gait of S §4.1.2 run 300 s
    (over 1000 strides) at events only; every event keeps the start's energy."""
    m = SLIP()
    tr = simulate(m, m.state(xd_c=3.0 + dxd, z_c=0.26 + dz), t_end=300.0, dt_sample=0.0)
    assert tr.outcome.ok and len(tr.events_of("touchdown")) > 1000
    E0 = _energy(m, tr.y_start, "flight")
    drift = max(abs(_energy(m, e.y_after, e.phase_after) - E0) for e in tr.events)
    assert drift <= 1e-7 * E0


@pytest.mark.parametrize("name", sorted(MODELS))
def test_compiled_and_reference_events_agree(name):
    @settings(SETTINGS, max_examples=max(EXAMPLES // 5, 5))
    @given(plausible_start(name))
    def prop(start):
        m, y0, phase = start
        runs = [
            simulate(m, y0, phase=phase, t_end=0.4, dt_sample=0.0, backend=b)
            for b in ("compiled", "reference")
        ]
        c, r = runs
        assert [e.guard for e in c.events] == [e.guard for e in r.events]
        assert c.outcome.status == r.outcome.status
        for ec, er in zip(c.events, r.events, strict=True):
            assert abs(ec.t - er.t) <= 1e-7, (ec.guard, ec.t, er.t)

    prop()


def _touchdown_guard(model) -> str | None:
    kinds = [g.name for g in model.system.guards if g.kind == "touchdown"]
    return kinds[0] if kinds else None


FOOTED = [n for n in sorted(MODELS) if _touchdown_guard(MODELS[n]())]


@pytest.mark.parametrize("name", FOOTED)
def test_no_touchdown_missed_in_flight(name):
    @SETTINGS
    @given(plausible_start(name))
    def prop(start):
        m, y0, phase = start
        tr = simulate(m, y0, phase=phase, t_end=2.0, dt_sample=2e-3)
        assert missed_touchdowns(tr) == []

    prop()


def missed_touchdowns(tr) -> list[str]:
    """Sample pairs in one flight between which the foot height crosses the
    ground downwards with no event."""
    if len(tr.t) < 2:
        return []
    m = tr.model
    h = m.observe(tr.y, tr.mode, tr.t, tr.z)["z_foot"]
    flight = tr.mode == m.system.phase_index("flight")
    event_t = np.array([e.t for e in tr.events])
    missed = []
    for i in np.flatnonzero(flight[:-1] & flight[1:] & (tr.t[1:] > tr.t[:-1])):
        between = np.any((event_t > tr.t[i]) & (event_t <= tr.t[i + 1]))
        if h[i] > 1e-9 and h[i + 1] < -1e-9 and not between:
            missed.append(f"foot {h[i]:.3g} -> {h[i + 1]:.3g} m at t = {tr.t[i]:.6g} s")
    return missed


def test_missed_touchdowns_are_seen():
    """The property can fail: with the touchdown guard switched off, the foot
    goes through the ground in flight and the check says where."""
    tr = simulate(SLIP(), t_end=0.5, dt_sample=2e-3, disable=("touchdown",))
    assert len(missed_touchdowns(tr)) == 1


def _loss_function(model_type):
    module = sys.modules[model_type.__module__]
    return getattr(module, "touchdown_loss", None) or getattr(module, "impact_loss", None)


IMPACTING = [n for n in FOOTED if _loss_function(MODELS[n])]


@pytest.mark.parametrize("name", IMPACTING)
def test_impact_loss_equals_its_closed_form(name):
    loss = _loss_function(MODELS[name])

    @SETTINGS
    @given(plausible_start(name))
    def prop(start):
        m, y0, phase = start
        tr = simulate(m, y0, phase=phase, t_end=1.0, dt_sample=0.0)
        td = _touchdown_guard(m)
        for e in tr.events_of(td):
            lost = _energy(m, e.y_before, e.phase_before) - _energy(m, e.y_after, e.phase_after)
            want = loss(e.y_before, tr.params)
            assert lost == pytest.approx(want, abs=1e-9 * max(1.0, abs(lost))), e.t
            assert want >= 0.0 and math.isfinite(want)

    prop()
