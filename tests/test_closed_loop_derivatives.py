"""Exact Jacobians of closed loops (hopsim.control.closed_loop_derivatives):
the plant's derivatives with inputs (hopsim.models.slip.derivatives: ∂f/∂y
and ∂g/∂y with u held, ∂f/∂u, ∂g/∂u, ∂E/∂y, ∂l_f/∂y) and the law's ∂u/∂y
(hopsim.control.momentum) against central differences of the jitted
functions; then the return maps of the S §4.2.4 closed loop (the regulator
on the pitching-SLIP's Table 12 gait and on the body-SLIP, with and without
the tracked set point of eq. (45)–(47)) by the variational equations against
central differences, to 1e-6 (relative to max(1, max |J|)), on the apex and
TD⁺ sections (the integral's reset at touchdown is the controller's update),
in the state and in the regulator's set points and gains."""

from __future__ import annotations

import numpy as np
import pytest
from checks import central

from hopsim import BodySLIP, PitchingSLIP, simulate
from hopsim.analysis import ReturnMap, find_fixed_point, jacobian
from hopsim.analysis.event_lqr import design_event_lqr
from hopsim.analysis.stability import input_jacobians
from hopsim.analysis.variational import exact_input_jacobian, exact_jacobian
from hopsim.control import EnergyMomentumController, close_loop
from hopsim.models.slip import derivatives as sd
from hopsim.models.slip import equations as slip

MAP_TOL = 1e-6
GAITS = {
    "pitching-slip": (PitchingSLIP, {"xd_c": 13.1966, "z_c": 0.2003, "alpha": np.pi,
                                     "alphad": -44.1199}),
    "body-slip": (BodySLIP, {"xd_c": 8.6373, "z_c": 0.2303, "alpha": np.pi, "alphad": -28.9829}),
}  # fmt: skip


def stance_state(p):
    al, dal, r, dr = 0.3, -4.0, 0.2, -1.5
    s, c = np.sin(al), np.cos(al)
    return np.array([0.1, -dr * s - r * dal * c, r * c, dr * c - r * dal * s, al, dal, r, dr])


@pytest.mark.parametrize("model", [PitchingSLIP(), BodySLIP()])
def test_plant_pieces_with_inputs(model):
    p = model.pack()
    y, u = stance_state(p), np.array([3.0, -0.4])
    st = slip.STANCE

    def field(v, uu=u):
        dy = np.empty(8)
        slip.dynamics(st, 0.0, v, p, (uu[0], uu[1]), dy)
        return dy

    tol = dict(rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(sd.dfdy_u(st, 0.0, y, p, (u[0], u[1])), central(field, y), **tol)
    np.testing.assert_allclose(sd.dfdu(st, 0.0, y, p, (u[0], u[1])),
                               central(lambda w: field(y, w), u), **tol)  # fmt: skip
    k = slip.CONTACT_LOST

    def g(v, uu=u):
        return np.array([slip.actuated_guard(k, 0.0, v, p, (uu[0], uu[1]))])

    np.testing.assert_allclose(sd.dgdy_u(k, 0.0, y, p, (u[0], u[1])), central(g, y)[0], **tol)
    np.testing.assert_allclose(sd.dgdu(k, 0.0, y, p, (u[0], u[1])),
                               central(lambda w: g(y, w), u)[0], **tol)  # fmt: skip
    for mode in (slip.FLIGHT, st):
        for fn, dfn in ((slip.energy, sd.denergy), (slip.foot_momentum, sd.dfoot_momentum)):
            want = central(lambda v, fn=fn, mode=mode: np.array([fn(mode, v, p)]), y)[0]
            np.testing.assert_allclose(dfn(mode, y, p), want, **tol)


@pytest.fixture(scope="module", params=[(m, t) for m in GAITS for t in (False, True)],
                ids=lambda v: f"{v[0]}-{'tracking' if v[1] else 'constant'}")  # fmt: skip
def loop_and_point(request):
    name, tracking = request.param
    cls, guess = GAITS[name]
    plant = cls()
    apex = ReturnMap(plant, "apex")
    fp = find_fixed_point(apex, guess, hold=["xd_c"])
    stride = simulate(plant, apex.lift(fp.x), stop_at="apex")
    ctrl = EnergyMomentumController.for_gait(plant, stride, gamma_E=3.0, D_l=6.0,
                                             tracking=tracking)  # fmt: skip
    loop = close_loop(plant, ctrl)
    return loop, np.concatenate([fp.x, [0.0]]) * (1.0 + 1e-3)


def test_law_gradient(loop_and_point):
    loop = loop_and_point[0]
    fns, at, p = loop.controller.functions, loop.layout, loop.pack()
    y = np.concatenate([stance_state(p), [0.05]])
    st = slip.STANCE
    want = central(lambda v: np.array(fns.law(st, 0.0, v, p, at)), y)
    np.testing.assert_allclose(fns.dudy(st, 0.0, y, p, at), want, rtol=1e-6, atol=1e-6)
    assert np.all(fns.dudy(slip.FLIGHT, 0.0, y, p, at) == 0.0)


@pytest.mark.parametrize("section", ["apex", "touchdown"])
def test_closed_loop_map_exact_against_central_differences(loop_and_point, section):
    loop, x_apex = loop_and_point
    disable = ("contact_lost",)
    rmap = ReturnMap(loop, section, disable=disable)
    assert loop.derivatives is not None and rmap.event_update
    x = x_apex
    if section == "touchdown":
        tr = simulate(loop, ReturnMap(loop, "apex").lift(x_apex), stop_at="touchdown",
                      dt_sample=0.0, disable=disable)  # fmt: skip
        x = rmap.section.reduce(loop.state_names, tr.events[-1].y_after)
    J, J_fd = exact_jacobian(rmap, x), jacobian(rmap, x)
    assert np.all(np.isfinite(J))
    assert np.max(np.abs(J - J_fd)) <= MAP_TOL * max(1.0, float(np.abs(J).max()))
    if section == "touchdown" or not loop.controller.params["tracking"]:
        assert np.all(J[:, -1] == 0.0)  # l_int is reset before it acts


SET_POINTS = ("E_des", "l_f_des", "gamma_E", "D_l")


@pytest.mark.parametrize("section", ["apex", "touchdown"])
def test_closed_loop_input_jacobian_in_the_set_points(loop_and_point, section):
    """∂P/∂β with β the regulator's set points and gains (∂f/∂p = ∂f/∂u ∂u/∂p
    through the law's dudp), exact against central differences."""
    loop, x_apex = loop_and_point
    disable = ("contact_lost",)
    rmap = ReturnMap(loop, section, inputs=SET_POINTS, disable=disable)
    x = x_apex
    if section == "touchdown":
        tr = simulate(loop, ReturnMap(loop, "apex").lift(x_apex), stop_at="touchdown",
                      dt_sample=0.0, disable=disable)  # fmt: skip
        x = rmap.section.reduce(loop.state_names, tr.events[-1].y_after)
    A, B = exact_input_jacobian(rmap, x)
    A_fd, B_fd = input_jacobians(rmap, x)
    assert np.max(np.abs(B)) > 0.1  # the set points act within one stride
    for J, J_fd in ((A, A_fd), (B, B_fd)):
        assert np.max(np.abs(J - J_fd)) <= MAP_TOL * max(1.0, float(np.abs(J).max()))
    np.testing.assert_array_equal(A, exact_jacobian(rmap, x))


def test_event_lqr_on_the_set_points():
    """Per-stride updates of E_des and l_f,des on top of the regulator of
    S §4.2.4 on the Table 12 gait (a design only: no controller writes another
    controller's parameters yet): the closed loop's multipliers shrink."""
    cls, guess = GAITS["pitching-slip"]
    plant = cls()
    apex = ReturnMap(plant, "apex")
    fp = find_fixed_point(apex, guess, hold=["xd_c"])
    stride = simulate(plant, apex.lift(fp.x), stop_at="apex")
    loop = close_loop(plant, EnergyMomentumController.for_gait(plant, stride, gamma_E=3.0, D_l=6.0))
    rmap = ReturnMap(loop, "apex", inputs=("E_des", "l_f_des"), disable=("contact_lost",))
    design = design_event_lqr(rmap, np.concatenate([fp.x, [0.0]]))
    assert design.method == "exact"
    regulator = float(np.max(np.abs(design.open_loop_multipliers)))
    assert 0.8 < regulator < 0.9  # the regulator alone
    assert design.max_abs < 0.6
