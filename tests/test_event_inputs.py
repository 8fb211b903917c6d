"""Return maps with event inputs, P(x, β) (P (4.73)), and return maps of
closed loops (hopsim.analysis.return_map): the inputs' own values give the
map without inputs bit for bit; P(x, β) is the map of the model with the
parameter set to β; ∂P/∂x and ∂P/∂β by central differences agree with the
variational equations (hopsim.analysis.variational, the parameter appended to
the state as a constant) to 1e-6 on every model with exact derivatives in
the input (the SLIP's touchdown angle, on its apex and TD⁺ sections); a
closed loop is mapped from the state at the section event before its
controller's update."""

from __future__ import annotations

import numpy as np
import pytest

from hopsim import SLIP, ParameterError, PitchingSLIP, simulate
from hopsim.analysis import ReturnMap, find_fixed_point, jacobian
from hopsim.analysis.stability import input_jacobians
from hopsim.analysis.variational import exact_input_jacobian, stride_sensitivity
from hopsim.control import EnergyMomentumController, close_loop

ALPHA = 0.3011  # S §4.1.4, the unstable gait
MAP_TOL = 1e-6  # exact vs central differences, relative to max(1, max |J|)
GAIT_12 = {"xd_c": 13.1966, "z_c": 0.2003, "alpha": np.pi, "alphad": -44.1199}  # S Table 12


def assert_close(actual, expected, tol=MAP_TOL):
    scale = max(1.0, float(np.max(np.abs(expected))))
    np.testing.assert_allclose(actual, expected, rtol=0.0, atol=tol * scale)


@pytest.fixture(scope="module")
def slip_gait():
    model = SLIP(alpha_TD=ALPHA)
    rmap = ReturnMap(model, "apex", inputs=("alpha_TD",))
    fp = find_fixed_point(rmap, {"xd_c": 2.26, "z_c": 0.9169}, hold=["z_c"])
    assert fp.converged
    return model, rmap, fp.x


def test_own_input_values_give_the_plain_map_bit_for_bit(slip_gait):
    model, rmap, x = slip_gait
    plain = ReturnMap(model, "apex")
    assert rmap.input_values().tolist() == [ALPHA]
    X = x + np.array([[0.0, 0.0], [0.01, -0.002], [-0.02, 0.001]])
    assert np.array_equal(rmap.batch(X).x, plain.batch(X).x)
    assert np.array_equal(rmap.batch(X, np.full((3, 1), ALPHA)).x, plain.batch(X).x)


@pytest.mark.parametrize("section", ["apex", "touchdown"])
def test_input_is_the_parameter_of_the_model(slip_gait, section):
    """P(x, β) of the SLIP is the map of the SLIP with α_TD = β: the leg angle
    tied to α_TD on the section is lifted with β too."""
    x = slip_gait[2] if section == "apex" else np.array([-9.0, -0.9])
    beta = 0.305
    with_input = ReturnMap(SLIP(alpha_TD=ALPHA), section, inputs=("alpha_TD",))(x, [beta])
    other = ReturnMap(SLIP(alpha_TD=beta), section)(x)
    assert with_input.ok and np.array_equal(with_input.x, other.x)
    assert with_input.y[4] == other.y[4]  # the state on the section: α = β


@pytest.mark.parametrize("section", ["apex", "touchdown"])
def test_input_jacobians_exact_against_central_differences(slip_gait, section):
    model = slip_gait[0]
    rmap = ReturnMap(model, section, inputs=("alpha_TD",))
    points = [slip_gait[2], slip_gait[2] + [0.05, -0.01]] if section == "apex" else [
        np.array([-9.0, -0.9]), np.array([-8.5, -0.7])]  # fmt: skip
    for x in points:
        A_fd, B_fd = input_jacobians(rmap, x)
        A, B = exact_input_jacobian(rmap, x)
        assert B.shape == (2, 1) and np.all(np.abs(B) > 1.0)  # the input acts
        assert_close(A, A_fd)
        assert_close(B, B_fd)
        assert_close(A, jacobian(rmap, x))  # the Jacobian in x is the one without inputs


def test_the_unstable_gait_and_its_input(slip_gait):
    """The open-loop multipliers of S §4.1.4 (1 and 3.0842) from the exact A;
    B = ∂P/∂α_TD is what the event-based controller acts through."""
    _, rmap, x = slip_gait
    A, B = exact_input_jacobian(rmap, x)
    assert abs(B[0, 0]) > 10.0  # ∂ẋ_c⁺/∂α_TD: the touchdown angle moves the next apex
    lam = np.sort(np.abs(np.linalg.eigvals(A)))
    assert lam[0] == pytest.approx(1.0, abs=1e-7)
    assert lam[1] == pytest.approx(3.0842, abs=5e-5)


def test_misuse_raises(slip_gait):
    model = slip_gait[0]
    with pytest.raises(ParameterError, match="reduced coordinate"):
        ReturnMap(model, "apex", inputs=("xd_c",))
    with pytest.raises(ParameterError, match="no parameter"):
        ReturnMap(model, "apex", inputs=("gain",))
    rmap = ReturnMap(model, "apex", inputs=("alpha_TD",))
    with pytest.raises(ParameterError, match="rows"):
        rmap.batch(np.zeros((2, 2)) + slip_gait[2], np.zeros((1, 1)))
    with pytest.raises(ParameterError, match="no exact derivatives in 'm'"):
        exact_input_jacobian(ReturnMap(model, "apex", inputs=("m",)), slip_gait[2])


@pytest.fixture(scope="module")
def pitching_loop():
    """The Table 12 gait under the regulator of S §4.2.4 (γ_E = 3, D_l = 6)."""
    plant = PitchingSLIP()
    fp = find_fixed_point(ReturnMap(plant, "apex"), GAIT_12, hold=["xd_c"])
    stride = simulate(plant, ReturnMap(plant, "apex").lift(fp.x), stop_at="apex")
    loop = close_loop(plant, EnergyMomentumController.for_gait(plant, stride, gamma_E=3.0, D_l=6.0))
    return loop, fp.x


def test_closed_loop_sections_carry_the_controller_states(pitching_loop):
    loop, _ = pitching_loop
    secs = loop.sections()
    assert set(secs) == set(loop.plant.sections())
    for name, sec in secs.items():
        assert sec.coords == (*loop.plant.sections()[name].coords, "l_int")
        x = np.arange(1.0, len(sec.coords) + 1.0)
        y = sec.lift(loop.state_names, x)
        assert np.array_equal(sec.reduce(loop.state_names, y), x)


def test_closed_loop_map_stabilises_the_gait(pitching_loop):
    """The regulator of S §4.2.4 makes the Table 12 gait a stable fixed point
    of the closed loop's apex map (open loop: max |λ| ≈ 1.51); the integral
    l_int is reset at touchdown, so the next point does not depend on it."""
    loop, x_open = pitching_loop
    rmap = ReturnMap(loop, "apex", disable=("contact_lost",))
    assert rmap.event_update
    x = np.concatenate([x_open, [0.0]])
    J = jacobian(rmap, x)
    assert np.all(J[:, -1] == 0.0)
    lam = np.abs(np.linalg.eigvals(J))
    assert lam.max() < 0.9
    open_lam = np.abs(np.linalg.eigvals(jacobian(ReturnMap(loop.plant, "apex"), x_open)))
    assert open_lam.max() > 1.5
    # the map of the loop is the loop's simulation from the lifted point
    r = rmap(x)
    tr = simulate(loop, rmap.lift(x), stop_at="apex", disable=rmap.disable,
                  rtol=rmap.rtol, atol=rmap.atol, dt_sample=0.0)  # fmt: skip
    assert r.ok and np.array_equal(r.y, tr.events[-1].y_before)
    with pytest.raises(ParameterError, match="updates a controller"):
        stride_sensitivity(rmap, x)
