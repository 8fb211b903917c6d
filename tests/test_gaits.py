"""Periodic gaits of S §4.1.4, §4.2.3, §4.3.2 found as fixed points of the apex
return map, compared with the thesis's multipliers and Appendix A tables."""

from __future__ import annotations

import math

import numpy as np
import pytest
from thesis_tables import COLUMNS, TABLES

from hopsim import SLIP, BodySLIP, PitchingSLIP, simulate
from hopsim.analysis import ReturnMap, find_fixed_point, stability
from hopsim.claims import EXPLAINED, REPRODUCES
from hopsim.params import ParameterError
from hopsim.runs.gaits import gait_summary
from hopsim.scenarios import load


@pytest.fixture(scope="module")
def summaries(scenario_report):
    names = ("slip-unstable-gait", "pitching-slip-gaits", "body-slip-gaits")
    return {name: scenario_report(name).summary for name in names}


def our_tables(name: str) -> dict[int, dict[str, tuple[float, ...]]]:
    """Our gaits of a gaits scenario laid out as S App. A: every state at AP,
    TD+, BOT and LO- of one stride, keyed by the table number in the label."""
    sc = load(name)
    out = {}
    for spec in sc.gaits:
        _, traj = gait_summary(sc, spec)
        first = {k: traj.events_of(k)[0] for k in ("touchdown", "bottom", "liftoff")}
        cols = (traj.y[0], first["touchdown"].y_after, first["bottom"].y_after)
        cols += (first["liftoff"].y_before,)
        number = int(spec.label.split()[1])
        out[number] = {n: tuple(float(c[i]) for c in cols) for i, n in enumerate(traj.state_names)}
    return out


def compare_table(number, ours, tolerance, allowances):
    """Every entry of S Table ``number`` against ours: within ``tolerance(v)``
    of the printed v, or within the allowance listed for that entry."""
    misses = []
    for name, printed in TABLES[number].items():
        for col, v, o in zip(COLUMNS, printed, ours[number][name], strict=True):
            tol = allowances.get((number, col, name), tolerance(v))
            if abs(o - v) > tol:
                misses.append((number, col, name, v, o, tol))
    return misses


def test_slip_unstable_gait_multipliers(summaries):
    """S §4.1.4: α_TD = 0.3011, z held at 0.9169 m: multipliers 1 and 3.0842."""
    (gait,) = summaries["slip-unstable-gait"]["gaits"]
    assert gait["converged"] and gait["residual"] < 1e-10
    assert gait["reduced_state"]["xd_c"] == pytest.approx(2.26, abs=5e-3)  # 3 digits quoted
    assert gait["max_abs_without_trivial"] == pytest.approx(3.0842, abs=5e-5)
    assert gait["trivial_multiplier"][0] == pytest.approx(1.0, abs=1e-6)
    assert not gait["stable"]


def test_pitching_tables_12_to_14(summaries):
    """The scenario rows of Tables 12–14: the printed entries reproduce; the
    entries Table 13 copies from Table 12 (CONVENTIONS.md) differ, explained,
    with ours on the corrected value."""
    gaits = summaries["pitching-slip-gaits"]["gaits"]
    assert [g["stable"] for g in gaits] == [False, True, False]
    for g in gaits:
        assert g["converged"], g["message"]
        assert g["stability_as_thesis"]
        assert g["reduced_state"]["alpha"] == pytest.approx(math.pi, abs=1e-8)
        for row in g["comparison"]:
            expected = EXPLAINED if "corrected" in row else REPRODUCES
            assert row["verdict"] == expected, (g["label"], row)
            target = row.get("corrected", row["thesis"])
            assert abs(row["ours"] - target) <= 1e-4 * max(1.0, abs(target)), (g["label"], row)


def test_pitching_tables_every_entry():
    """All 96 entries of Tables 12–14. The tables' gaits are converged to about
    1e-4: their AP, TD+ and LO- α̇ differ by up to 7e-4 although eq. (30) keeps
    α̇ constant in flight, so 1e-4 relative (absolute below 1) plus half a unit
    of the printed fourth decimal. Allowed otherwise:
    * BOT ṙ: 0 defines our bottom event; Tables 12–13 print ±0.0005 there
      while α = 0 and ż_c = 0, which these symmetric gaits reach with ṙ = 0.
    * Table 13 AP z_c and TD+ ẋ_c are copied from Table 12 (CONVENTIONS.md):
      checked against the values the table's own columns give."""
    ours = our_tables("pitching-slip-gaits")

    def tolerance(v):
        return 1e-4 * max(1.0, abs(v)) + 5e-5

    allowances = {(n, "BOT", "rd"): 5e-4 + 5e-5 for n in (12, 13, 14)}
    allowances[(13, "AP", "z_c")] = allowances[(13, "TD+", "xd_c")] = math.inf
    misses = [m for n in (12, 13, 14) for m in compare_table(n, ours, tolerance, allowances)]
    assert not misses, misses
    t13, g = TABLES[13], 9.81
    apex = t13["z_c"][1] + t13["zd_c"][1] ** 2 / (2 * g)  # the TD+ column flown to the apex
    assert ours[13]["z_c"][0] == pytest.approx(apex, abs=2e-4)
    assert ours[13]["xd_c"][1] == pytest.approx(t13["xd_c"][0], abs=1e-4)  # ẋ_c is ballistic
    assert abs(ours[13]["z_c"][0] - t13["z_c"][0]) > 5e-3  # the printed copy is wrong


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
    """The scenario rows of Tables 15–16: every row reproduces at 1 %, except
    the ones the tables' non-convergence or an erratum explains."""
    for g in summaries["body-slip-gaits"]["gaits"]:
        assert g["converged"] and not g["stable"]
        for row in g["comparison"]:
            assert row["verdict"] in (REPRODUCES, EXPLAINED), (g["label"], row)
            if row["verdict"] == EXPLAINED:
                assert "unconverged" in row["reason"] or "erratum" in row["reason"], row


def test_body_slip_tables_every_entry():
    """All 64 entries of Tables 15–16. The tables' gaits are not fully
    converged (CONVENTIONS.md): exact fixed points at the same apex speed
    differ by up to 0.3 %, so 0.5 % plus half a unit of the printed fourth
    decimal. Our exact gaits are symmetric (LO- mirrors TD+, α = ṙ = 0 at the
    bottom); the tables' are not, and where they are not the allowance is the
    table's own asymmetry:
    * LO- ż_c misses by 1.24 % (Table 15) and 1.38 % (Table 16): the printed
      |ż_c| at TD+ and LO- differ by 1.2–1.3 %, which a converged passive gait
      cannot; allowed: that difference plus the 0.5 %.
    * BOT ṙ and BOT α (0.0235/−0.0028, 0.0359/−0.0029): ours 0; allowed: the
      printed value.
    * Table 15 BOT α̇ (−28.9824) is copied from its TD+ column (erratum,
      CONVENTIONS.md); Table 16's bottom rate, not copied, reproduces."""
    ours = our_tables("body-slip-gaits")

    def tolerance(v):
        return 5e-3 * abs(v) + 5e-5

    allowances = {(15, "BOT", "alphad"): math.inf}
    for n in (15, 16):
        zd = TABLES[n]["zd_c"]
        allowances[(n, "LO-", "zd_c")] = abs(abs(zd[1]) - abs(zd[3])) + tolerance(zd[3])
        for name in ("rd", "alpha"):
            allowances[(n, "BOT", name)] = abs(TABLES[n][name][2]) + 5e-5
            assert abs(ours[n][name][2]) < 1e-9
    misses = [m for n in (15, 16) for m in compare_table(n, ours, tolerance, allowances)]
    assert not misses, misses
    for n in (15, 16):  # the LO- ż_c misses are beyond 0.5 %, as the audit found
        lo_miss = abs(ours[n]["zd_c"][3] / TABLES[n]["zd_c"][3] - 1.0)
        assert 0.01 < lo_miss < 0.015
    t15 = TABLES[15]["alphad"]
    assert t15[2] == t15[1] and abs(ours[15]["alphad"][2] - t15[2]) > 10.0  # the copy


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
    st = stability(rm, _table_15_gait(rm).x, conservative=m.gait_families)
    assert not m.conservative and m.gait_families
    assert abs(st.multipliers[st.trivial] - 1.0) < 1e-9
    assert st.max_abs > 1.0  # S §4.3.2: all body-SLIP gaits are unstable


def _table_15_gait(rm: ReturnMap):
    guess = {"xd_c": 8.6373, "z_c": 0.2303, "alpha": math.pi, "alphad": -28.9829}
    return find_fixed_point(rm, guess, hold=("xd_c",))


def test_body_slip_table_15_multiplier_regression():
    """Regression, not a thesis number (S prints no multiplier of the
    body-SLIP): our own max |λ| of the Table 15 gait from the exact Jacobian,
    5.4829 as computed at the commit that added the variational equations."""
    rm = ReturnMap(BodySLIP(), "apex")
    st = stability(rm, _table_15_gait(rm).x, conservative=True)
    assert st.max_abs == pytest.approx(5.4829, abs=1e-4)


def test_slip_stable_gait_is_stable():
    """S §4.1.2/4.1.3: the gait the SLIP converges to from (3, 0.26) is stable."""
    m = SLIP(alpha_TD=0.35)
    rm = ReturnMap(m, "apex")
    fp = find_fixed_point(rm, {"xd_c": 3.09, "z_c": 0.2315}, hold=("z_c",))
    st = stability(rm, fp.x, conservative=True)
    assert fp.converged and st.stable
