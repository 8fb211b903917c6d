"""Contracts every registered controller keeps (hopsim.control.CONTROLLERS; a
controller added to the registry fails here until it has a case): its layout
resolves on its plant to slots inside the closed loop's state, parameter
array, phases and guards; the compiled and the scipy reference paths run the
closed loop through the same events and discrete states; its inputs are
finite; its discrete states are held between events (recorded before and
after each one, every sample carrying the last value) and change only at
events. Each case is a scenario's own setup (its controller table and start),
run for a short time."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import assert_finite, max_event_difference

from hopsim import scenarios, simulate
from hopsim.analysis import ReturnMap, find_fixed_point
from hopsim.analysis.event_lqr import design_event_lqr
from hopsim.control import CONTROLLERS, close_loop
from hopsim.control.event_lqr import EventLQRController
from hopsim.control.layout import resolve
from hopsim.models import SLIP
from hopsim.models.slip import energy

T_END = 1.0
# controller -> the scenario whose setup it is run with
SCENARIOS = {
    "energy": "hopper-controlled",
    "energy-momentum": "pitching-slip-closed-loop",
    "hyon-emura": "hyon-emura-p1",
    "raibert": "raibert-constant-speed",
    "rtm": "rtm-nominal",
    "slip-embedding": "slip-embedding-nominal",
}


def _from_scenario(name: str):
    """(loop, start, phase, run options) of the scenario ``name``: its
    controller table; set points from one stride of its start if it names a
    gait (no gait search here)."""
    sc = scenarios.load(name)
    plant = sc.build_model()
    cfg = {k: float(v) if isinstance(v, bool) else v for k, v in sc.controller.items()}
    cls = CONTROLLERS[cfg.pop("type")]
    y = sc.initial_state(plant)
    if sc.gaits:
        stride = simulate(plant, y, phase=sc.phase, stop_at="apex", dt_sample=1e-3)
        controller = cls.for_gait(plant, stride, **cfg)
    else:
        controller = cls.for_plant(plant, **cfg)
    loop = close_loop(plant, controller)
    disable = tuple(sc.run.get("disable", ()))
    return loop, loop.state(**plant.named(y)), sc.phase, {"disable": disable}


def _event_lqr():
    """The touchdown-angle LQR of the SLIP gait of S §4.1.4 (slip-event-lqr)."""
    plant = SLIP(alpha_TD=0.3011)
    apex = ReturnMap(plant, "apex")
    fp = find_fixed_point(apex, {"xd_c": 2.26, "z_c": 0.9169}, hold=["z_c"])
    section = plant.energy_section(float(energy(0, apex.lift(fp.x), plant.pack())))
    design = design_event_lqr(ReturnMap(plant, section, inputs=("alpha_TD",)), fp.x[:1])
    loop = close_loop(plant, EventLQRController.for_design(plant, design, section))
    return loop, ReturnMap(loop, section).lift(fp.x[:1] + 0.01), "flight", {}


CASES = {**{c: (lambda s=s: _from_scenario(s)) for c, s in SCENARIOS.items()},
         "event-lqr": _event_lqr}  # fmt: skip


@pytest.fixture(scope="module")
def runs():
    out = {}
    for name, make in CASES.items():
        loop, y0, phase, opts = make()
        out[name] = (loop, *(
            simulate(loop, y0, phase=phase, t_end=T_END, dt_sample=1e-3, backend=b, **opts)
            for b in ("compiled", "reference")
        ))  # fmt: skip
    return out


def test_every_registered_controller_has_a_case():
    assert set(CASES) == set(CONTROLLERS)


@pytest.mark.parametrize("name", sorted(CONTROLLERS))
def test_layout_resolves_inside_the_closed_loop(runs, name):
    loop = runs[name][0]
    ctrl, plant = loop.controller, loop.plant
    at = resolve(ctrl.layout, plant, len(ctrl.pack()), ctrl.name)
    assert at == loop.layout
    lay, slots = ctrl.layout, ctrl.layout.slots
    assert len(at) == slots.tail + 1
    n_y, n_p = loop.system.n, len(loop.pack()) + len(loop.discrete_names)
    groups = {
        "state": n_y, "memory": n_y, "plant": len(plant.pack()), "param": n_p, "discrete": n_p,
        "phase": len(plant.system.phases), "guard": len(plant.system.guards),
    }  # fmt: skip
    for kind, bound in groups.items():
        for pos in getattr(slots, kind):
            assert 0 <= at[pos] < bound, (kind, pos, at[pos])
    assert tuple(loop.state_names[at[p]] for p in slots.state) == lay.reads
    assert tuple(loop.state_names[at[p]] for p in slots.memory) == lay.memory
    assert loop.discrete_names == lay.discrete


@pytest.mark.parametrize("name", sorted(CONTROLLERS))
def test_compiled_and_reference_paths_agree(runs, name):
    _, compiled, reference = runs[name]
    assert compiled.events, f"{name}: no event within {T_END} s"
    assert compiled.outcome.status == reference.outcome.status
    assert [e.guard for e in compiled.events] == [e.guard for e in reference.events]
    dt, dy = max_event_difference(compiled, reference)
    assert dt < 1e-8 and dy < 1e-6, (dt, dy)
    for a, b in zip(compiled.events, reference.events, strict=True):
        np.testing.assert_allclose(a.z_after, b.z_after, rtol=1e-6, atol=1e-8)


@pytest.mark.parametrize("name", sorted(CONTROLLERS))
def test_inputs_are_finite(runs, name):
    loop, compiled, reference = runs[name]
    for traj in (compiled, reference):
        assert_finite(traj)
        u = loop.inputs(traj.y, traj.mode, traj.t, traj.z)
        assert u.shape == (len(traj.t), len(loop.controller.input_names))
        assert np.all(np.isfinite(u))


@pytest.mark.parametrize("name", sorted(CONTROLLERS))
def test_discrete_state_held_between_events(runs, name):
    loop, traj, _ = runs[name]
    n_z = len(loop.discrete_names)
    assert traj.z.shape == (len(traj.t), n_z)
    held = loop.discrete_state(traj.y_start)
    for ev in traj.events:
        assert ev.z_before.shape == ev.z_after.shape == (n_z,)
        np.testing.assert_array_equal(ev.z_before, held)  # nothing moved it since
        held = ev.z_after
    if n_z:  # the update writes them (the first stride's targets, gains or inputs)
        assert any(not np.array_equal(e.z_before, e.z_after) for e in traj.events)
    # every sample carries the value of the last event at or before it
    times = np.array([e.t for e in traj.events])
    values = [loop.discrete_state(traj.y_start), *(e.z_after for e in traj.events)]
    for t, z in zip(traj.t, traj.z, strict=True):
        before = int(np.searchsorted(times, t, side="left"))  # events strictly before t
        at_t = int(np.searchsorted(times, t, side="right"))  # and at t
        candidates = [values[k] for k in range(before, at_t + 1)]
        assert any(np.array_equal(z, c) for c in candidates), (t, z)


@pytest.mark.parametrize("name", sorted(CONTROLLERS))
def test_closed_loop_sections_reduce_and_lift_back(runs, name):
    """The loop's sections (the plant's plus the controller's continuous
    states): a state the run reaches there, reduced, lifted and reduced again
    gives the same point."""
    loop, traj, _ = runs[name]
    names = loop.state_names
    checked = 0
    for sec in loop.sections().values():
        assert sec.coords[len(sec.coords) - len(loop.controller.state_names) :] == (
            loop.controller.state_names
        )
        hits = [e for e in traj.events if e.guard == sec.guard]
        if not hits:
            continue
        y = hits[0].y_after if sec.after else hits[0].y_before
        x = sec.reduce(names, y)
        x_again = sec.reduce(names, ReturnMap(loop, sec).lift(x), reference=x)
        np.testing.assert_allclose(x_again, x, rtol=0, atol=1e-12)
        checked += 1
    assert checked or not loop.plant.sections(), f"{name}: the run reaches no section"
