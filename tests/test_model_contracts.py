"""Contracts every registered model keeps (a model added to the registry is
checked here without a line of its own): a state layout with unique names,
the compiled and the scipy reference path through the same events, energy
conserved where the model says it is, finite observables, and Poincaré
sections whose reduce and lift invert each other."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import assert_finite, max_event_difference

from hopsim import simulate
from hopsim.analysis import ReturnMap
from hopsim.models import MODELS

T_END = 1.0  # a few strides of every model
# where a model's default start (a resting pose) only falls: a thesis gait's apex
# (the SLIP's default hop in place ends at its lift-off: no foothold, issue 13)
STARTS = {
    "slip": {"xd_c": 3.0, "z_c": 0.26},  # S §4.1.2
    "pitching-slip": {"xd_c": 13.1966, "z_c": 0.2003, "alpha": np.pi, "alphad": -44.1199},
    "body-slip": {"xd_c": 8.6373, "z_c": 0.2303, "alpha": np.pi, "alphad": -28.9829},
}


@pytest.fixture(scope="module")
def runs():
    """(compiled, reference) from each model's default start or its STARTS entry."""
    out = {}
    for name, cls in MODELS.items():
        m = cls()
        y0 = m.state(**STARTS.get(name, {}))
        out[name] = tuple(
            simulate(m, y0, phase=m.initial_phase, t_end=T_END, dt_sample=1e-3, backend=b)
            for b in ("compiled", "reference")
        )
    return out


@pytest.mark.parametrize("name", sorted(MODELS))
def test_state_layout(name):
    m = MODELS[name]()
    names = m.state_names
    assert len(set(names)) == len(names) == m.system.n
    assert m.state().shape == (m.system.n,)
    m.system.phase_index(m.initial_phase)  # raises for an unknown phase
    assert len(m.pack()) >= len(type(m.params).names())


@pytest.mark.parametrize("name", sorted(MODELS))
def test_compiled_and_reference_paths_agree(runs, name):
    compiled, reference = runs[name]
    assert compiled.events, f"{name}: no event within {T_END} s from the default start"
    assert compiled.outcome.status == reference.outcome.status
    assert [e.guard for e in compiled.events] == [e.guard for e in reference.events]
    dt, dy = max_event_difference(compiled, reference)
    assert dt < 1e-8 and dy < 1e-6, (dt, dy)


@pytest.mark.parametrize("name", sorted(MODELS))
def test_observables_are_finite(runs, name):
    for traj in runs[name]:
        assert_finite(traj)
        assert np.all(np.isfinite(traj.observables["E_total"]))


@pytest.mark.parametrize("name", sorted(n for n, c in MODELS.items() if c.conservative))
def test_energy_is_conserved(runs, name):
    energy = runs[name][0].observables["E_total"]
    assert np.ptp(energy) <= 1e-8 * np.max(np.abs(energy))


@pytest.mark.parametrize(
    ("name", "section"),
    sorted((n, s) for n, c in MODELS.items() for s in c().sections()),
)
def test_sections_reduce_and_lift_invert_each_other(runs, name, section):
    """A state the run reaches on the section: reduced, lifted and reduced
    again gives the same point; the lifted state lies on the section."""
    compiled, _ = runs[name]
    rmap = ReturnMap(MODELS[name](), section)
    sec = rmap.section
    hits = [e for e in compiled.events if e.guard == sec.guard]
    assert hits, f"{name}: the run does not reach {section} within {T_END} s; add a start"
    y = hits[0].y_after if sec.after else hits[0].y_before
    names = rmap.model.state_names
    x = sec.reduce(names, y)
    x_again = sec.reduce(names, rmap.lift(x), reference=x)
    np.testing.assert_allclose(x_again, x, rtol=0, atol=1e-12)
