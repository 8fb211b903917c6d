"""The energy-stabilised SLIP of Poulakakis (2009) §4.2, eq. (4.14)–(4.24).

The energy law dE/dt = −K_P^E ṙ² (E − Ē) along stance (P_NOTES B2), pointwise
and integrated along a simulated stance; E constant in flight; the
touchdown and lift-off maps against their closed forms (4.15), (4.21)–(4.22);
compiled against reference engine; with K_P^E = 0 a multiplier 1 whose left
eigenvector is the energy gradient (B3); with P's gains K_P^E = 2, K_ẋ = 0.2
(§4.6.3) a gait with every |λ| < 1 (B4) on our nominal parameters; gaits
followed along the energy set point by continuation.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hopsim import simulate
from hopsim.analysis.continuation import continue_family
from hopsim.analysis.fixed_points import find_fixed_point
from hopsim.analysis.return_map import ReturnMap
from hopsim.analysis.stability import jacobian, stability
from hopsim.models import MODELS
from hopsim.models import es_slip as es
from hopsim.models.es_slip import ESSLIP

NOMINAL = {"xd_c": 2.402410503915, "z_c": 1.15 * math.cos(0.2), "zd_c": 1.2}
TIGHT = {"rtol": 1e-12, "atol": 1e-13}


def perturbed(model: ESSLIP) -> np.ndarray:
    """A flight state after a lift-off, off the gait in speed and energy."""
    return model.flight_state(NOMINAL["xd_c"] + 0.1, 1.2, 0.6)


@pytest.fixture(scope="module")
def run():
    m = ESSLIP()
    return simulate(m, perturbed(m), phase="flight", stop_at="liftoff", stop_count=3,
                    t_end=10.0, dt_sample=2e-4, **TIGHT)  # fmt: skip


def test_registered_with_named_slots():
    m = ESSLIP()
    assert MODELS["es-slip"] is ESSLIP
    assert len(m.param_slots) == len(m.pack())
    assert m.pack()[m.param_slots.index("K_E")] == 2.0  # P §4.6.3
    assert m.pack()[m.param_slots.index("K_xd")] == 0.2


def test_energy_law_pointwise(run):
    """dE/dt = v · m(a + g ẑ) − k (r0 + Δr − r) ṙ = u^M ṙ = −K_P^E ṙ² (E − Ē)
    at every stance sample, from the vector field (4.17)."""
    p = ESSLIP().pack()
    obs, st = run.observables, run.mode == es.STANCE
    y = run.y[st]
    rd, r = y[:, es.DR], y[:, es.R]
    dE = y[:, es.DXC] * obs["F_x"][st] + y[:, es.DZC] * obs["F_z"][st]
    dE -= p[es.P_K] * (p[es.P_R0] + p[es.P_DR] - r) * rd
    law = -p[es.P_KE] * rd**2 * (obs["E_total"][st] - p[es.P_EBAR])
    assert np.max(np.abs(law)) > 1.0  # the start is off the energy set point
    np.testing.assert_allclose(dE, law, rtol=0, atol=1e-9 * np.max(np.abs(law)))
    np.testing.assert_allclose(obs["u_M"][st] * rd, law, rtol=1e-12, atol=1e-12)


def test_energy_law_integrated_and_flight_conserves(run):
    """Along each stance ln((E − Ē)(t)/(E − Ē)(t0)) = −K_P^E ∫ ṙ² dt: E − Ē keeps
    its sign and decays; in flight E is constant."""
    p = ESSLIP().pack()
    E = run.observables["E_total"] - p[es.P_EBAR]
    stances = run.phase_intervals("stance")
    assert len(stances) == 3
    for a, b in stances:
        i = (run.t >= a) & (run.t <= b) & (run.mode == es.STANCE)
        rd2 = run.y[i, es.DR] ** 2
        integral = np.concatenate(
            [[0.0], np.cumsum(0.5 * (rd2[1:] + rd2[:-1]) * np.diff(run.t[i]))]
        )
        assert np.all(np.sign(E[i]) == np.sign(E[i][0]))
        np.testing.assert_allclose(np.log(E[i] / E[i][0]), -p[es.P_KE] * integral, atol=1e-6)
    flight = run.mode == es.FLIGHT
    assert np.ptp(run.observables["E_total"][flight & (run.t < stances[0][0])]) < 1e-9


def test_touchdown_and_liftoff_maps_closed_form(run):
    """Touchdown at z = r0 cos ψ after the ballistic flight time, the COM state
    unchanged, (r, ṙ, α̇) its polar form about the toe x_c + r0 sin ψ; lift-off
    at r = r0 with the COM state from the polar one and ψ of (4.15)."""
    m = ESSLIP()
    pr, g = m.params, m.params.g
    lo, td = run.events_of("liftoff"), run.events_of("touchdown")
    t_lo, y_lo = run.t_start, run.y_start
    for k, e in enumerate(td):
        yb, ya = e.y_before, e.y_after
        psi = y_lo[es.AL]
        t_f = (
            y_lo[es.DZC]
            + math.sqrt(y_lo[es.DZC] ** 2 + 2 * g * (y_lo[es.ZC] - pr.r0 * math.cos(psi)))
        ) / g
        assert e.t - t_lo == pytest.approx(t_f, abs=1e-10)
        assert yb[es.ZC] == pytest.approx(pr.r0 * math.cos(psi), abs=1e-12)
        np.testing.assert_array_equal(ya[[es.XC, es.DXC, es.ZC, es.DZC, es.AL]],
                                      yb[[es.XC, es.DXC, es.ZC, es.DZC, es.AL]])  # fmt: skip
        s, c = math.sin(psi), math.cos(psi)
        assert ya[es.R] == pr.r0
        assert ya[es.DR] == pytest.approx(-s * yb[es.DXC] + c * yb[es.DZC], abs=1e-14)
        assert ya[es.DAL] == pytest.approx(-(c * yb[es.DXC] + s * yb[es.DZC]) / pr.r0, abs=1e-14)
        foot = run.observables  # the toe stays where it landed through the stance
        st = (run.t > e.t) & (run.t < lo[k].t)
        np.testing.assert_allclose(foot["x_foot"][st], yb[es.XC] + pr.r0 * s, atol=1e-12)
        # lift-off
        ly, la = lo[k].y_before, lo[k].y_after
        assert ly[es.R] == pytest.approx(pr.r0, abs=1e-12)
        a, da, dr = ly[es.AL], ly[es.DAL], ly[es.DR]
        assert la[es.DXC] == pytest.approx(-dr * math.sin(a) - pr.r0 * da * math.cos(a), abs=1e-12)
        assert la[es.DZC] == pytest.approx(dr * math.cos(a) - pr.r0 * da * math.sin(a), abs=1e-12)
        assert la[es.AL] == pytest.approx(
            pr.psi_bar + pr.K_xd * (la[es.DXC] - pr.xd_bar), abs=1e-15
        )
        t_lo, y_lo = lo[k].t, la


def test_compiled_and_reference_paths_agree():
    m = ESSLIP()
    y0 = perturbed(m)
    kw = {"phase": "flight", "stop_at": "liftoff", "stop_count": 2, "t_end": 5.0, **TIGHT}
    a = simulate(m, y0, dt_sample=0.0, **kw)
    b = simulate(m, y0, dt_sample=0.0, backend="reference", **kw)
    assert [e.guard for e in a.events] == [e.guard for e in b.events]
    for ea, eb in zip(a.events, b.events, strict=True):
        assert abs(ea.t - eb.t) < 1e-9
        np.testing.assert_allclose(ea.y_after, eb.y_after, atol=1e-8)


def test_conservative_slip_has_multiplier_one_in_the_energy_direction():
    """P_NOTES B3: with K_P^E = 0 the section map conserves E, so a multiplier
    is 1 and its left eigenvector is ∇E on the section: ∇E · DP = ∇E."""
    m = ESSLIP(K_E=0.0)
    rmap = ReturnMap(m, "liftoff")
    fp = find_fixed_point(rmap, NOMINAL, hold=("zd_c",))
    assert fp.converged
    J = jacobian(rmap, fp.x)
    lam = np.linalg.eigvals(J)
    assert np.min(np.abs(lam - 1.0)) < 1e-6
    p = m.pack()

    def energy(x):
        return es.energy(es.FLIGHT, rmap.lift(x), p)

    h = 1e-6
    grad = np.array([(energy(fp.x + h * e) - energy(fp.x - h * e)) / (2 * h) for e in np.eye(3)])
    np.testing.assert_allclose(grad @ J, grad, rtol=0, atol=1e-5 * np.max(np.abs(grad)))


@pytest.fixture(scope="module")
def gait():
    rmap = ReturnMap(ESSLIP(), "liftoff")
    fp = find_fixed_point(rmap, NOMINAL)
    return rmap, fp, stability(rmap, fp.x, conservative=False)


def test_gait_with_P_gains_is_exponentially_stable(gait):
    """P_NOTES B4 with K_P^E = 2, K_ẋ = 0.2 (§4.6.3) on our nominal parameters:
    the gait is the conservative SLIP's with E = Ē and ψ = ψ̄ (u^M ≡ 0), and every
    multiplier lies inside the unit circle; the one along the ballistic arc is 0
    (the flight forgets where on its arc the lift-off was)."""
    rmap, fp, st = gait
    assert fp.converged
    m = rmap.model
    p = m.pack()
    y = rmap.lift(fp.x)
    assert es.energy(es.FLIGHT, y, p) == pytest.approx(m.params.E_bar, abs=1e-8)
    assert y[es.AL] == pytest.approx(m.params.psi_bar, abs=1e-10)
    assert fp.x[0] == pytest.approx(m.params.xd_bar, abs=1e-9)
    lam = np.sort(np.abs(st.multipliers))
    assert st.stable and lam[-1] < 0.6
    assert lam[0] < 1e-5
    np.testing.assert_allclose(lam[1:], [0.3971, 0.5593], atol=1e-3)  # ours, recorded


def test_apex_section_has_the_two_nonzero_multipliers(gait):
    """The apex map (ẋ_c, z_c) is the lift-off map without its zero direction
    (to the accuracy of central differences, about 3e-6 here)."""
    _, _, st = gait
    rmap = ReturnMap(ESSLIP(), "apex")
    fp = find_fixed_point(rmap, {"xd_c": NOMINAL["xd_c"], "z_c": 1.15 * math.cos(0.2) + 0.0734})
    assert fp.converged
    lam = np.sort(np.abs(stability(rmap, fp.x, conservative=False).multipliers))
    np.testing.assert_allclose(lam, np.sort(np.abs(st.multipliers))[1:], atol=1e-5)


def test_gaits_continue_along_the_energy_set_point():
    """The existing continuation follows the ES-SLIP's gaits as Ē varies: each
    is a fixed point with E = Ē."""
    m = ESSLIP()
    fam = continue_family(m, NOMINAL, along="E_bar", section="liftoff", direction="up",
                          max_points=4, method="fd", bounds={"E_bar": (390.0, 410.0)})  # fmt: skip
    assert len(fam) >= 3, fam.message
    values = fam.parameter_values
    assert max(values) > m.params.E_bar + 0.5
    assert np.all(fam.stable)
    for E_bar, x in zip(values, fam.points, strict=True):
        model = ESSLIP(E_bar=float(E_bar))
        y = model.sections()["liftoff"].lift(model.state_names, x)
        assert es.energy(es.FLIGHT, y, model.pack()) == pytest.approx(E_bar, abs=1e-6)
