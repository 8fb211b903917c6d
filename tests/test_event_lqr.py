"""Event-based LQR, Poulakakis (2009) (4.73)–(4.74), (6.73)
(hopsim.analysis.event_lqr, hopsim.control.event_lqr): the gain solves the
discrete Riccati equation and minimises the cost (scalar closed form); on the
unstable SLIP gait of S §4.1.4 (α_TD = 0.3011, multiplier 3.0842), updating
only the touchdown angle once per stride makes the closed-loop multiplier
|λ| < 1; the closed loop's Jacobian by central differences of its own return
map (the compiled update applied at the section event) equals A − B K with
the exact A, B to 1e-6; simulated, the update writes β = β̄ − K (x − x̄) at
every apex and the gait comes back."""

from __future__ import annotations

import numpy as np
import pytest

from hopsim import SLIP, ParameterError, simulate
from hopsim.analysis import ReturnMap, find_fixed_point, jacobian
from hopsim.analysis.event_lqr import design_event_lqr, dlqr
from hopsim.control import CONTROLLERS, close_loop
from hopsim.control.event_lqr import EventLQRController
from hopsim.models.slip import energy

ALPHA = 0.3011
CL_TOL = 1e-6  # exact vs central differences, relative to max(1, max |A|)


def test_dlqr_scalar_closed_form():
    """Scalar a, b, q, r: s solves s = q + a² r s / (r + b² s), i.e.
    b² s² + (r − a² r − q b²) s − q r = 0, and k = a b s / (r + b² s)."""
    a, b, q, r = 3.0842, -16.16, 1.0, 0.5
    K, S = dlqr(np.array([[a]]), np.array([[b]]), np.array([[q]]), np.array([[r]]))
    c1 = r - a * a * r - q * b * b
    s = (-c1 + np.sqrt(c1 * c1 + 4.0 * b * b * q * r)) / (2.0 * b * b)
    assert S[0, 0] == pytest.approx(s, rel=1e-12)
    assert K[0, 0] == pytest.approx(a * b * s / (r + b * b * s), rel=1e-12)
    assert abs(a - b * K[0, 0]) < 1.0


def test_dlqr_riccati_residual_and_optimality():
    rng = np.random.default_rng(3)
    A = rng.normal(size=(3, 3)) * 1.5
    B = rng.normal(size=(3, 2))
    Q, R = np.diag([1.0, 2.0, 0.5]), np.diag([0.3, 1.0])
    K, S = dlqr(A, B, Q, R)
    residual = A.T @ S @ A - A.T @ S @ B @ np.linalg.solve(R + B.T @ S @ B, B.T @ S @ A) + Q - S
    assert np.max(np.abs(residual)) < 1e-9 * np.max(np.abs(S))
    assert np.max(np.abs(np.linalg.eigvals(A - B @ K))) < 1.0

    def cost(gain, x0, steps=400):
        x, total = x0.copy(), 0.0
        for _ in range(steps):
            u = -gain @ x
            total += x @ Q @ x + u @ R @ u
            x = A @ x + B @ u
        return total

    x0 = np.array([1.0, -0.5, 0.2])
    assert cost(K, x0) == pytest.approx(x0 @ S @ x0, rel=1e-9)  # the optimal cost
    for dK in (1e-3 * rng.normal(size=K.shape) for _ in range(5)):
        assert cost(K + dK, x0) > cost(K, x0)


def test_unstabilisable_raises():
    A, B = np.diag([2.0, 0.5]), np.array([[0.0], [1.0]])
    with pytest.raises(ParameterError, match="not stabilisable"):
        dlqr(A, B, np.eye(2), np.eye(1))


@pytest.fixture(scope="module")
def slip_design():
    model = SLIP(alpha_TD=ALPHA)
    apex = ReturnMap(model, "apex")
    fp = find_fixed_point(apex, {"xd_c": 2.26, "z_c": 0.9169}, hold=["z_c"])
    E = float(energy(0, apex.lift(fp.x), model.pack()))
    section = model.energy_section(E)
    rmap = ReturnMap(model, section, inputs=("alpha_TD",))
    design = design_event_lqr(rmap, fp.x[:1])
    loop = close_loop(model, EventLQRController.for_design(model, design, section))
    return model, section, rmap, design, loop


def test_design_on_the_unstable_slip_gait(slip_design):
    _, _, rmap, design, _ = slip_design
    assert design.method == "exact"
    assert abs(design.open_loop_multipliers[0]) == pytest.approx(3.0842, abs=5e-5)
    assert design.max_abs < 1.0
    assert design.beta_bar.tolist() == [ALPHA]
    A_fd = jacobian(rmap, design.x_bar)  # the energy-level map in x alone
    np.testing.assert_allclose(design.A, A_fd, rtol=0, atol=CL_TOL * max(1.0, abs(A_fd).max()))
    s = design.summary()
    assert s["max_abs"] == design.max_abs and s["inputs"] == ["alpha_TD"]


def test_closed_loop_jacobian_exact_against_central_differences(slip_design):
    """FD of the closed loop's own return map (its compiled update at the
    section event) against A − B K with A, B from the variational equations."""
    _, section, _, design, loop = slip_design
    rmap = ReturnMap(loop, section)
    assert rmap.event_update and rmap.coords == ("xd_c",)
    J_fd = jacobian(rmap, design.x_bar)
    J = design.A - design.B @ design.K
    scale = max(1.0, float(np.abs(design.A).max()))
    assert np.max(np.abs(J_fd - J)) <= CL_TOL * scale
    assert np.max(np.abs(np.linalg.eigvals(J_fd))) < 1.0


def test_update_writes_the_gain_law_and_the_gait_returns(slip_design):
    model, section, _, design, loop = slip_design
    start = ReturnMap(loop, section).lift(design.x_bar + 0.02)
    for backend in ("compiled", "reference"):
        tr = simulate(loop, start, stop_at="apex", stop_count=12, dt_sample=0.0, backend=backend)
        assert tr.outcome.ok
        apexes = tr.events_of("apex")
        for ev in apexes:
            x = np.array([ev.y_before[1]])
            beta = design.control(x)
            assert ev.z_after[0] == pytest.approx(beta[0], abs=1e-15)
            assert ev.y_after[4] == ev.z_after[0]  # the leg placed at the new angle
        assert apexes[0].z_before[0] == ALPHA  # β̄ until the first update
        assert abs(apexes[-1].y_before[1] - design.x_bar[0]) < 1e-9
    open_loop = simulate(model, start, stop_at="apex", stop_count=12, dt_sample=0.0)
    assert not open_loop.outcome.ok or abs(open_loop.events[-1].y_before[1] - 2.26) > 0.1


def test_registered_and_misuse(slip_design):
    model, section, _, design, _ = slip_design
    assert CONTROLLERS["event-lqr"] is EventLQRController
    with pytest.raises(ParameterError, match="not 'apex'"):
        EventLQRController.for_design(model, design, model.sections()["apex"])
    with pytest.raises(ParameterError, match="no event inputs"):
        design_event_lqr(ReturnMap(model, section), design.x_bar)
