"""Guards are declared once: a model's index constants follow its declaration,
and a terminal guard carries the remedy of the outcome it ends a run with."""

from __future__ import annotations

import sys
from types import SimpleNamespace

import pytest

from hopsim.hybrid.outcomes import REMEDY, Status
from hopsim.hybrid.simulate import _outcome
from hopsim.hybrid.system import Guard, indices
from hopsim.models import MODELS


def _equations(cls):
    """The module whose functions define ``cls``'s hybrid system."""
    return sys.modules[cls.system.guard.py_func.__module__]


@pytest.mark.parametrize("name", sorted(MODELS))
def test_index_constants_follow_the_declaration(name):
    """Every phase and guard constant of a model's equations module (FLIGHT,
    TOUCHDOWN, ...) is the position of that name in the declaration."""
    cls = MODELS[name]
    module, system = _equations(cls), cls.system
    checked = 0
    for k, g in enumerate(system.guards):
        value = getattr(module, g.name.upper(), None)
        if isinstance(value, int):
            assert value == k, f"{module.__name__}.{g.name.upper()} = {value}, declared {k}"
            checked += 1
    for k, ph in enumerate(system.phases):
        assert getattr(module, ph.name.upper()) == k
    assert checked > 0  # (a model built on another's equations imports only those it reads)


def test_indices_look_up_by_name():
    guards = (Guard("a", "flight", -1, None), Guard("b", "flight", +1, None))
    assert indices(guards, "b", "a") == (1, 0)
    with pytest.raises(ValueError, match="not declared: c; declared: a, b"):
        indices(guards, "a", "c")


def test_a_guard_declares_the_remedy_of_its_ending():
    """The reason of a run a guard ended names the guard and its own remedy;
    another status (or a guard without one) keeps the status's remedy."""
    cls = MODELS["monopod"]
    k = cls.system.guard_index("body_ground")
    g = cls.system.guards[k]
    assert g.remedy and g.remedy != REMEDY[Status.FELL]
    run = SimpleNamespace(status=Status.FELL, t=1.5, k_end=k, e_k=[k], e_t=[1.5])
    reason = _outcome(cls.system, run).reason
    assert reason.startswith("fell: body end") and reason.endswith(g.remedy)
    assert g.remedy_for(Status.STEP_FAILED) == REMEDY[Status.STEP_FAILED]
    plain = cls.system.guards[cls.system.guard_index("leg_horizontal")]
    assert plain.remedy_for(Status.FELL) == REMEDY[Status.FELL]


WITHOUT_INPUTS = [
    (name, g.name)
    for name in sorted(MODELS)
    for g in MODELS[name].system.guards
    if not g.uses_input
]


@pytest.mark.parametrize(("name", "guard"), WITHOUT_INPUTS)
def test_a_guard_declared_without_inputs_does_not_read_them(name, guard):
    """A guard declared ``uses_input=False`` (a closed loop then evaluates it
    with u = 0, without its law) has the same value under random inputs at
    the model's default state."""
    import numpy as np

    cls = MODELS[name]
    k = cls.system.guard_index(guard)
    model = cls()
    y, p = model.state(), model.pack()
    rng = np.random.default_rng(0)
    at_zero = cls.actuated_guard(k, 0.0, y, p, (0.0,) * len(cls.input_names))
    for _ in range(3):
        u = tuple(50.0 * rng.standard_normal(len(cls.input_names)))
        assert cls.actuated_guard(k, 0.0, y, p, u) == at_zero


def test_the_inputs_change_the_guards_declared_with_them():
    """Thumper's guards on the ground force and the stop's torque are declared
    with the inputs, and do change with them (so the test above has teeth);
    the others are declared without."""
    import numpy as np

    from hopsim.models.thumper import Thumper
    from hopsim.models.thumper import dynamics as dyn

    model = Thumper()
    p = model.pack()
    flight = model.state()
    stance = model.stance_state((-0.3, -0.45, -0.45 * model.mu, 0.0), (1.0, 0.5, 2.0, 0.0))
    for name, y in (("stop_releases", flight), ("unloaded", stance), ("friction_cone", stance)):
        k = model.system.guard_index(name)
        assert model.system.guards[k].uses_input
        values = {dyn.actuated_guard(k, 0.0, y, p, u) for u in ((0.0, 0.0), (5.0, -3.0))}
        assert len(values) == 2, name
    assert ("thumper", "touchdown") in WITHOUT_INPUTS
    assert np.isfinite(dyn.actuated_guard(dyn.TOUCHDOWN, 0.0, flight, p, (5.0, -3.0)))
