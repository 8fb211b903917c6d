"""Controllers on a declared layout (hopsim.control.layout): names resolved to
offsets when the loop is closed, unknown names refused with the known ones;
discrete controller states held between events, recorded before and after."""

from __future__ import annotations

import numpy as np
import pytest

from hopsim import simulate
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


# --------------------------------------------------------------------------- discrete states


@pytest.fixture(scope="module")
def raibert_run():
    plant = Monopod(K_h=0.0)
    loop = close_loop(plant, RaibertController.for_plant(plant))
    y0 = loop.state(**plant.named(plant.stance_state(0.1672, -4.2451, -0.2363, -0.0023, -1.3493)))
    return simulate(loop, y0, phase="stance", t_end=1.0, dt_sample=1e-3)


def test_discrete_states_do_not_grow_the_state(raibert_run):
    """Raibert's five event-held targets are discrete: the integrated state
    (and so the variational system) stays the monopod's."""
    loop = raibert_run.model
    assert loop.system.n == len(loop.plant.state_names) == raibert_run.y.shape[1]
    assert loop.discrete_names == ("z_des", "xd_des", "alpha_des", "T_s", "t_TD")
    assert raibert_run.z.shape == (len(raibert_run.t), 5)
    assert len(raibert_run.params) == len(loop.pack()) + 5  # the final z ends p


def test_discrete_states_recorded_before_and_after_events(raibert_run, tmp_path):
    """z is held between events (each event starts from the previous one's
    z after), written by the updates only (t_TD at touchdown, T_s at lift-off),
    and recorded in the samples and the event CSV."""
    tr = raibert_run
    assert len(tr.events_of("liftoff")) >= 3
    z_prev = tr.model.discrete_state(tr.y[0])
    for e in tr.events:
        np.testing.assert_array_equal(e.z_before, z_prev)
        z_prev = e.z_after
        if e.guard == "touchdown":
            assert tr.event_value(e, "t_TD", after=True) == e.t
        if e.guard == "liftoff":
            T_s = e.t - tr.event_value(e, "t_TD", after=False)
            assert tr.event_value(e, "T_s", after=True) == T_s
            assert tr.event_value(e, "T_s", after=False) != T_s
    # samples carry the z of their interval
    for a, b in zip(tr.events[:-1], tr.events[1:], strict=True):
        inside = (tr.t > a.t) & (tr.t < b.t)
        assert np.all(tr.z[inside] == a.z_after)
    csv = tr.events_to_csv(tmp_path / "events.csv").read_text().splitlines()
    assert "T_s_before" in csv[0].split(",") and "T_s_after" in csv[0].split(",")


def test_discrete_states_by_name(raibert_run):
    loop = raibert_run.model
    y = raibert_run.y[0]
    z = loop.discrete_state(y, alpha_des=0.2)
    assert z[loop.discrete_names.index("alpha_des")] == 0.2
    with pytest.raises(ParameterError, match=r"alpha_des: pass to discrete_state\(\)"):
        loop.state(alpha_des=0.2)
    with pytest.raises(ParameterError, match=r"unknown discrete state.*x_c"):
        loop.discrete_state(y, x_c=0.0)
    with pytest.raises(ParameterError, match="pass them as z"):
        loop.inputs(raibert_run.y, raibert_run.mode)


def test_reference_path_records_the_same_discrete_states():
    plant = Monopod(K_h=0.0)
    loop = close_loop(plant, RaibertController.for_plant(plant))
    y0 = loop.state(**plant.named(plant.stance_state(0.1672, -4.2451, -0.2363, -0.0023, -1.3493)))
    runs = [
        simulate(loop, y0, phase="stance", t_end=0.4, dt_sample=0.0, backend=b)
        for b in ("compiled", "reference")
    ]
    assert [e.guard for e in runs[0].events] == [e.guard for e in runs[1].events]
    for a, b in zip(runs[0].events, runs[1].events, strict=True):
        np.testing.assert_allclose(a.z_before, b.z_before, rtol=1e-7, atol=1e-9)
        np.testing.assert_allclose(a.z_after, b.z_after, rtol=1e-7, atol=1e-9)
