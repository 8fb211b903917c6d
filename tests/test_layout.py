"""Controllers on a declared layout (hopsim.control.layout): names resolved to
offsets when the loop is closed, unknown names refused with the known ones."""

from __future__ import annotations

import numpy as np
import pytest

from hopsim.control import RaibertController, close_loop
from hopsim.control.energy import EnergyRegulator
from hopsim.control.layout import Layout, resolve
from hopsim.models import get_model
from hopsim.models.monopod import Monopod
from hopsim.params import ParameterError

MODELS = ("hopper1d", "slip", "monopod")


def test_positions_follow_the_declared_names():
    lay = Layout(reads=("x_c", "r"), plant_params=("g",), phases=("stance",),
                 guards=("liftoff",), memory=("l",), params=("k1", "k2"),
                 discrete=("z1",))  # fmt: skip
    L = lay.slots
    assert (L.state.x_c, L.state.r, L.plant.g, L.phase.stance, L.guard.liftoff) == (0, 1, 2, 3, 4)
    assert (L.memory.l, L.param.k1, L.param.k2, L.discrete.z1, L.tail) == (5, 6, 7, 8, 9)
    assert lay.size == 10


def test_resolution_on_the_monopod():
    """Plant slots by name; own states after the plant's state, own parameters
    after the plant's parameters, discrete states after the packed array."""
    plant = Monopod()
    lay = Layout(reads=("alpha", "rd"), plant_params=("K_h",), phases=("flight",),
                 guards=("touchdown",), memory=("s",), params=("a", "b"),
                 discrete=("z",))  # fmt: skip
    at = resolve(lay, plant, 5, "test")
    n_y, n_p = len(plant.state_names), len(plant.pack())
    assert at == (
        plant.state_names.index("alpha"),
        plant.state_names.index("rd"),
        plant.param_slots.index("K_h"),
        plant.system.phase_index("flight"),
        plant.system.guard_index("touchdown"),
        n_y,
        n_p,
        n_p + 1,
        n_p + 5,
        n_p + 2,
    )


@pytest.mark.parametrize("name", MODELS)
def test_param_slots_name_the_packed_array(name):
    """Every model names each entry of its parameter array, and the names that
    are parameters hold their values."""
    model = get_model(name)()
    p = model.pack()
    assert len(model.param_slots) == len(p)
    values = model.params.__dict__
    for i, slot in enumerate(model.param_slots):
        if slot in values:
            assert p[i] == values[slot], slot


@pytest.mark.parametrize(
    ("layout", "message"),
    [
        (Layout(reads=("x_c", "theta")), "unknown state coordinate.*theta; known: x_c, xd_c"),
        (Layout(plant_params=("mass",)), "unknown plant parameter.*mass; known: m, J_l"),
        (Layout(phases=("support",)), "unknown phase.*support; known: flight, stance"),
        (Layout(guards=("impact",)), "unknown guard.*impact; known: touchdown, apex"),
    ],
)
def test_unknown_names_raise_with_the_known_ones(layout, message):
    with pytest.raises(ParameterError, match=message):
        resolve(layout, Monopod(), 0, "test")


def test_declared_names_are_checked():
    with pytest.raises(ValueError, match="declared twice"):
        Layout(reads=("x_c", "x_c"))
    with pytest.raises(ValueError, match="identifiers"):
        Layout(params=("not a name",))


def test_a_controller_on_a_plant_without_its_slots():
    """The hopper's energy regulator reads q̇ (the hopper's joint rate): on the
    monopod, which has none, closing the loop says which slot is missing."""
    ctrl = EnergyRegulator(gamma_E=1.0, targets=[0.3], E_targets=[1.0])
    with pytest.raises(ParameterError, match=r"energy on monopod: unknown state coordinate.*qd"):
        close_loop(Monopod(), ctrl)
    with pytest.raises(ParameterError, match=r"drives the monopod.*unknown state"):
        RaibertController.for_plant(get_model("hopper1d")())


def test_controller_names_come_from_the_layout():
    assert RaibertController.param_names == RaibertController.layout.params
    assert RaibertController.state_names == RaibertController.layout.memory
    assert np.all(np.isfinite(RaibertController().pack()))
