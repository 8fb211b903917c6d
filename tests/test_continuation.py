"""Families of gaits by pseudo-arclength continuation (S §4.2.3 Fig. 29–31,
§4.3.2 Fig. 39, Appendix A Tables 12–16)."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from hopsim import SLIP, BodySLIP, PitchingSLIP
from hopsim.analysis import ReturnMap, find_fixed_point
from hopsim.analysis.continuation import continue_family, stride_events
from hopsim.models.slip import touchdown_loss
from hopsim.params import ParameterError
from hopsim.studies.slip_surface import fixed_angle_slices, touchdown_angles

T12 = {"xd_c": 13.1966, "z_c": 0.2003, "alpha": math.pi, "alphad": -44.1199}
T15 = {"xd_c": 8.6373, "z_c": 0.2303, "alpha": math.pi, "alphad": -28.9829}
# S Table 13, corrected (CONVENTIONS.md errata): the printed AP z_c is copied from
# Table 12; the table's own lift-off column gives the apex height.
T13_Z_AP = 0.1836 + 0.3989**2 / (2.0 * 9.81)
BOX = {"xd_c": (0.0, 25.0)}


@pytest.fixture(scope="module")
def pitching():
    return continue_family(PitchingSLIP(), T12, "xd_c", bounds=BOX, max_points=400)


@pytest.fixture(scope="module")
def body():
    return continue_family(BodySLIP(), T15, "xd_c", bounds=BOX, max_points=400)


def test_family_passes_the_fold_both_ways(pitching):
    fam = pitching
    # both ends reach the box: continuation went up and down in ẋ and round the fold
    assert [e.status for e in fam.ends] == ["box", "box"], fam.message
    assert fam.values("xd_c")[0] == pytest.approx(25.0) and fam.values("xd_c")[-1] == 25.0
    folds = np.flatnonzero(fam.fold)
    assert folds.size == 1
    k = int(folds[0])
    assert fam.n_branches == 2 and fam.branch[k - 1] == 0 and fam.branch[k + 1] == 1
    # beyond the fold there is no gait: natural-parameter continuation in ẋ must stop
    assert fam.at("xd_c", fam.points[k, 0] - 0.01) == []
    # every point is a gait with α = π at the apex (CONVENTIONS.md)
    assert np.max(fam.residual) < 1e-8  # tol 1e-10 relative to |x| (α̇ up to 85 rad/s)
    assert np.allclose(fam.values("alpha"), math.pi, atol=1e-8)
    # one trivial multiplier 1 everywhere (a family of fixed points)
    lam1 = fam.multipliers[np.arange(len(fam)), fam.trivial]
    assert np.allclose(lam1, 1.0, atol=1e-5)


def test_fold_speed_regression(pitching):
    """Regression: our own value (the fold of the pitching-SLIP family at
    ẋ = 3.72189 m/s, produced by continue_family from Table 12 and located
    exactly by its turning-point refinement), not a thesis number: S Fig. 29
    shows where the left branch ends but prints no speed. 1e-4 is far above the
    continuation's 1e-10 corrector tolerance, so only a change of the model or
    of the fold search moves it."""
    (k,) = np.flatnonzero(pitching.fold)
    assert pitching.points[k, 0] == pytest.approx(3.72189, abs=1e-4)


def test_highest_apex(pitching):
    # S §4.2.3: the branches merge at the gait of maximum apex height 1.768 m
    g = pitching.extremum("z_c")
    k = int(np.argmax(pitching.values("z_c")))
    assert "z_c" in pitching.turning[k].split(",")  # located exactly, not a sampled point
    assert g.named()["z_c"] == pytest.approx(1.768, rel=5e-3)
    # the thesis splits its branches there: two branches again, and the same verdicts
    by_z = pitching.branches("z_c")
    assert set(by_z.tolist()) == {0, 1}
    assert len(set(by_z[pitching.stable].tolist())) == 1


def test_two_gaits_at_15(pitching):
    gaits = pitching.at("xd_c", 15.0)
    assert len(gaits) == 2
    assert sorted(g.branch for g in gaits) == [0, 1]
    for g in gaits:
        assert g.refined and g.residual < 1e-9 and g.named()["xd_c"] == 15.0
    assert sorted(g.stable for g in gaits) == [False, True]


def test_stable_gaits_on_one_branch(pitching):
    assert np.any(pitching.stable)
    assert len(set(pitching.branch[pitching.stable].tolist())) == 1
    assert np.all(pitching.max_abs[pitching.stable] < 1.0)


def table_gait(family, xd, z):
    """The family's gait at apex speed xd nearest to apex height z."""
    return min(family.at("xd_c", xd), key=lambda g: abs(g.named()["z_c"] - z))


@pytest.mark.parametrize(
    ("xd", "z", "alphad", "stable", "z_tol"),
    [
        (13.1966, 0.2003, -44.1199, False, 5e-5),  # Table 12, "unstable"
        (18.1294, T13_Z_AP, -61.1913, True, 1e-4),  # Table 13 (corrected z), "stable"
        (3.9925, 0.5722, -9.6476, False, 5e-5),  # Table 14, "very unstable"
    ],
)
def test_tables_12_to_14(pitching, xd, z, alphad, stable, z_tol):
    """Stivala (2023) Tables 12–14: the family passes each table's apex (ẋ_c,
    z_c, α̇) and its stability is the table caption's. z_c to the printed
    4-decimal rounding, 5e-5 (1e-4 for Table 13's apex height, which is derived
    from its lift-off column). α̇ to 1e-3: the thesis fixes it only to about
    that, since one gait's AP and TD+ α̇ differ by up to 7e-4 in print (Table
    12: −44.1199 and −44.1206) although α̇ is constant in flight (eq. (30));
    ours differ from the printed AP values by 4.8e-4, 3.8e-4 and 8e-5."""
    g = table_gait(pitching, xd, z)
    assert g.named()["z_c"] == pytest.approx(z, abs=z_tol)
    assert g.named()["alphad"] == pytest.approx(alphad, abs=1e-3)
    assert g.stable == stable
    assert (g.max_abs < 1.0) == stable


@pytest.mark.parametrize(
    ("xd", "z", "max_abs"),
    [(13.1966, 0.2003, 1.511702), (18.1294, T13_Z_AP, 0.889134), (3.9925, 0.5722, 5.576377)],
)
def test_tables_12_to_14_multipliers_regression(pitching, xd, z, max_abs):
    """Regression: our own values (the largest non-trivial |multiplier| of the
    continuation's gaits at Tables 12–14; the exact-Jacobian multipliers of
    tests/test_variational.py agree to the 6 decimals kept), not thesis numbers:
    S prints no multiplier for these gaits. rel 1e-4 leaves room for the
    fixed-point tolerance and catches any change of the model or the map."""
    assert table_gait(pitching, xd, z).max_abs == pytest.approx(max_abs, rel=1e-4)


def test_body_slip_family_all_unstable(body):
    fam = body
    assert len(fam) > 50 and fam.n_branches == 2
    assert not np.any(fam.stable)  # S §4.3.2, Fig. 39
    # the family ends where a stride would need the leg to pull on the ground
    assert any("contact_lost" in e.message for e in fam.ends)
    # Table 16 lies on the family; the thesis's body-SLIP gaits are not fully
    # converged, up to about 0.3 % off (CONVENTIONS.md)
    g = min(fam.at("xd_c", 12.8641), key=lambda g: abs(g.named()["z_c"] - 0.2046))
    assert g.named()["z_c"] == pytest.approx(0.2046, rel=3e-3)
    assert g.named()["alphad"] == pytest.approx(-43.9146, rel=3e-3)
    # μ_TD = 0 at the gaits: no energy lost at touchdown (S §4.3.2)
    model = BodySLIP()
    for k in np.linspace(0, len(fam) - 1, 5).astype(int):
        ev = stride_events(model, "apex", fam.points[k])
        assert touchdown_loss(ev["touchdown"].y_before, model.pack()) < 1e-9


def test_slip_continuation_in_alpha_td_meets_the_pitching_gait():
    """S Fig. 31: the pitching-SLIP gait with touchdown angle α is a SLIP gait
    at α_TD = α; the SLIP family in α_TD at the same apex height passes it."""
    pm = PitchingSLIP()
    fp = find_fixed_point(ReturnMap(pm, "apex"), T12, hold=("xd_c",))
    a_td = stride_events(pm, "apex", fp.x)["touchdown"].y_after[4]
    assert a_td == pytest.approx(0.6461, abs=1e-4)  # Table 12, TD+
    z = float(fp.x[1])
    fam = continue_family(
        SLIP(alpha_TD=0.6),
        {"xd_c": 13.5, "z_c": z},
        "alpha_TD",
        hold=("z_c",),
        bounds={"alpha_TD": (0.5, 0.9), "xd_c": (0.0, 30.0)},
    )
    assert fam.parameter == "alpha_TD" and [e.status for e in fam.ends] == ["box", "box"]
    assert np.allclose(fam.values("z_c"), z)
    (g,) = fam.at("alpha_TD", a_td)
    assert g.named()["xd_c"] == pytest.approx(13.1966, abs=1e-6)
    # the family's gaits are SLIP gaits at their own α_TD
    k = len(fam) // 3
    sm = SLIP(alpha_TD=float(fam.parameter_values[k]))
    check = find_fixed_point(ReturnMap(sm, "apex"), fam.points[k], hold=("z_c",))
    assert check.converged and check.x[0] == pytest.approx(fam.points[k, 0], rel=1e-8)
    assert np.all(fam.trivial >= 0)  # the SLIP is conservative


def test_fixed_angle_slices_hold_the_curve(pitching):
    slices = fixed_angle_slices(pitching, angles=[0.55, 0.65], max_points=60)
    assert len(slices) == 2
    for s in slices:
        a = s.params["alpha_TD"]
        assert s.model == "slip" and len(s) > 10
        # a pitching-SLIP gait with this touchdown angle is on the slice
        (g,) = pitching.at("td_alpha", a, refine=False)[:1]
        xd, z = g.named()["xd_c"], g.named()["z_c"]
        near = np.interp(
            xd, *np.array(sorted(zip(s.values("xd_c"), s.values("z_c"), strict=True))).T
        )
        assert near == pytest.approx(z, rel=2e-2)


def test_smallest_touchdown_angle_regression(pitching):
    """Regression: our own value (the smallest touchdown angle, 0.47092 rad,
    over the points of the pitching-SLIP family that continue_family computes
    from Table 12), not a thesis number: S Fig. 31 plots α_TD but prints none.
    abs 1e-3, because it is the minimum over computed points, not a located
    extremum, so the continuation's step size moves it a little."""
    assert np.nanmin(touchdown_angles(pitching)) == pytest.approx(0.47092, abs=1e-3)


def test_stop_conditions_and_bad_input():
    pm = PitchingSLIP()
    few = continue_family(pm, T12, "xd_c", max_points=7)
    assert len(few) == 7 and all(e.status == "max_points" for e in few.ends)
    up = continue_family(pm, T12, "xd_c", direction="up", max_points=5)
    assert len(up) == 5 and np.all(np.diff(up.values("xd_c")) > 0)
    with pytest.raises(ParameterError, match="neither a reduced coordinate"):
        continue_family(pm, T12, "nope")
    gait = find_fixed_point(ReturnMap(pm, "apex"), T12, hold=("xd_c",)).x
    with pytest.raises(ParameterError, match="isolated"):  # the apex height fixes the gait
        continue_family(pm, gait, "xd_c", hold=("z_c",))
    with pytest.raises(ParameterError, match="hold 1 more"):
        continue_family(pm, T12, "K_r")
    with pytest.raises(ParameterError, match="bounds on"):
        continue_family(pm, T12, "xd_c", bounds={"r0": (0, 1)})
    bad = continue_family(pm, {**T12, "z_c": 3.0, "alphad": 0.0}, "xd_c")
    assert len(bad) == 0 and bad.ends[0].status == "start_failed"
    assert "guess" in bad.ends[0].message or "try" in bad.ends[0].message


def test_two_hundred_gaits_in_seconds():
    pm = PitchingSLIP()
    continue_family(pm, T12, "xd_c", max_points=3)  # compiled already; warm caches
    t = time.perf_counter()
    fam = continue_family(pm, T12, "xd_c", max_points=200, ds_max=0.05)
    dt = time.perf_counter() - t
    assert len(fam) == 200
    assert dt < 10.0, f"200 gaits took {dt:.2f} s"
