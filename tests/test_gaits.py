"""Periodic gaits of S §4.1.4, §4.2.3, §4.3.2 found as fixed points of the apex
return map, compared with the thesis's multipliers and Appendix A tables."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hopsim import SLIP, BodySLIP, PitchingSLIP, simulate
from hopsim.analysis import ReturnMap, find_fixed_point, stability
from hopsim.params import ParameterError
from hopsim.report import run_scenario
from hopsim.scenarios import load


@pytest.fixture(scope="module")
def summaries(tmp_path_factory):
    out = {}
    for name in ("slip-unstable-gait", "pitching-slip-gaits", "body-slip-gaits"):
        folder = tmp_path_factory.mktemp(name)
        out[name] = run_scenario(load(name), folder, figures=False).summary
    return out


def test_slip_unstable_gait_multipliers(summaries):
    """S §4.1.4: α_TD = 0.3011, z held at 0.9169 m: multipliers 1 and 3.0842."""
    (gait,) = summaries["slip-unstable-gait"]["gaits"]
    assert gait["converged"] and gait["residual"] < 1e-10
    assert gait["reduced_state"]["xd_c"] == pytest.approx(2.26, abs=5e-3)  # 3 digits quoted
    assert gait["max_abs_without_trivial"] == pytest.approx(3.0842, abs=5e-5)
    assert gait["trivial_multiplier"][0] == pytest.approx(1.0, abs=1e-6)
    assert not gait["stable"]


def test_pitching_tables_12_to_14(summaries):
    """Every entry of Tables 12–14 (Table 13 with its copied entries corrected,
    CONVENTIONS.md). The tables' own gaits are converged to about 1e-4: their
    AP, TD+ and LO⁻ α̇ differ by up to 7e-4 although eq. (30) keeps α̇ constant
    in flight, so 'within the rounding' means 1e-4 relative (or absolute for
    entries below 1)."""
    gaits = summaries["pitching-slip-gaits"]["gaits"]
    assert [g["stable"] for g in gaits] == [False, True, False]
    for g in gaits:
        assert g["converged"], g["message"]
        assert g["stability_as_thesis"]
        assert g["reduced_state"]["alpha"] == pytest.approx(math.pi, abs=1e-8)
        for row in g["comparison"]:
            tol = 1e-4 * max(1.0, abs(row["thesis"]))
            assert row["abs_diff"] <= tol, (g["label"], row)


def test_pitching_multipliers_fig_28(summaries):
    """Fig. 28 (the §4.2.2 gait = Table 14): one multiplier at 1, one at 0, two
    real outside the unit circle. Table 13: a complex pair inside it."""
    _, t13, t14 = summaries["pitching-slip-gaits"]["gaits"]
    # exact Jacobian (variational equations): the multipliers at 1 and 0 to 1e-7
    lam = np.array([complex(*v) for v in t14["multipliers"]])
    assert np.sum(np.abs(lam - 1.0) < 1e-7) == 1
    assert np.sum(np.abs(lam) < 1e-7) == 1
    outside = lam[np.abs(lam) > 1.0 + 1e-7]
    outside = outside[np.abs(outside - 1.0) > 1e-7]
    assert len(outside) == 2 and np.all(np.abs(outside.imag) < 1e-9)
    lam13 = np.array([complex(*v) for v in t13["multipliers"]])
    pair = lam13[np.abs(lam13.imag) > 1e-3]
    assert len(pair) == 2 and np.all(np.abs(pair) < 1.0)


def test_body_slip_tables_15_16(summaries):
    """All body-SLIP gaits unstable with μ_TD = 0; the tables are not fully
    converged (CONVENTIONS.md), so their entries match to 0.5 %."""
    for g in summaries["body-slip-gaits"]["gaits"]:
        assert g["converged"] and not g["stable"]
        for row in g["comparison"]:
            if row["thesis"] == 0.0:  # mu_TD at touchdown
                assert row["abs_diff"] < 1e-9, row
            else:
                assert row["rel_diff"] < 5e-3, (g["label"], row)


def test_fixed_point_outcomes():
    rm = ReturnMap(PitchingSLIP(), "apex")
    # leg pointing up, no rotation: the COM lands first; an outcome with advice
    fp = find_fixed_point(rm, {"xd_c": 1.0, "z_c": 0.3, "alpha": math.pi, "alphad": 0.0})
    assert not fp.converged and "does not return" in fp.message
    with pytest.raises(ParameterError, match="exactly the reduced coordinates"):
        find_fixed_point(rm, {"xd_c": 1.0})
    with pytest.raises(ParameterError, match="not a reduced coordinate"):
        find_fixed_point(rm, rm.section.lift(rm.model.state_names, [1, 1, 1, 1])[:4], hold=("r",))


def test_touchdown_section_gives_the_same_multipliers():
    """The multipliers of a gait do not depend on the section: the apex map and
    the TD⁺ map (reduced (α, α̇, ṙ)) of the Table 12 gait share the non-zero ones."""
    m = PitchingSLIP()
    apex = ReturnMap(m, "apex")
    fp = find_fixed_point(
        apex, {"xd_c": 13.1966, "z_c": 0.2003, "alpha": math.pi, "alphad": -44.1199}, hold=("xd_c",)
    )
    lam_apex = stability(apex, fp.x, conservative=True).multipliers
    td = ReturnMap(m, "touchdown")
    tr = simulate(m, apex.lift(fp.x), stop_at="touchdown", dt_sample=0.0)
    x_td = td.section.reduce(m.state_names, tr.events[-1].y_after)
    assert np.max(np.abs(td(x_td).x - x_td)) < 1e-9  # the gait is periodic at TD⁺ too
    lam_td = stability(td, x_td, conservative=True).multipliers
    big = lambda lam: np.sort(lam[np.abs(lam) > 1e-4].real)  # noqa: E731
    # both from the exact Jacobians
    np.testing.assert_allclose(big(lam_td), big(lam_apex), atol=1e-7)


def test_body_slip_gaits_form_a_family():
    """The body-SLIP loses m J_c μ_TD²/(2(J_c + m r0²)) at touchdown: quadratic in
    μ_TD, which is 0 on a passive gait, so its gaits also come in a family with a
    multiplier 1 (found to 1e-9 by the exact Jacobian), set apart as trivial."""
    m = BodySLIP()
    rm = ReturnMap(m, "apex")
    fp = find_fixed_point(
        rm, {"xd_c": 8.6373, "z_c": 0.2303, "alpha": math.pi, "alphad": -28.9829}, hold=("xd_c",)
    )
    st = stability(rm, fp.x, conservative=m.gait_families)
    assert not m.conservative and m.gait_families
    assert abs(st.multipliers[st.trivial] - 1.0) < 1e-9
    assert st.max_abs == pytest.approx(5.4829, abs=1e-4)


def test_slip_stable_gait_is_stable():
    """S §4.1.2/4.1.3: the gait the SLIP converges to from (3, 0.26) is stable."""
    m = SLIP(alpha_TD=0.35)
    rm = ReturnMap(m, "apex")
    fp = find_fixed_point(rm, {"xd_c": 3.09, "z_c": 0.2315}, hold=("z_c",))
    st = stability(rm, fp.x, conservative=True)
    assert fp.converged and st.stable
