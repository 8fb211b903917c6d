"""The gait atlas (Parquet + JSON sidecar), its queries, the ``gaits`` command
line and the family figures."""

from __future__ import annotations

import argparse
import datetime as dt
import json
import math
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from hopsim import PitchingSLIP, __version__
from hopsim.analysis.continuation import continue_family
from hopsim.cli_gaits import number, register
from hopsim.params import ParameterError
from hopsim.store import Atlas, derive_point
from hopsim.studies.slip_surface import fixed_angle_slices
from hopsim.viz.gaits import (
    plot_family,
    plot_multipliers,
    plot_root_locus,
    plot_slip_surface,
    save_family_figures,
)

T12 = {"xd_c": 13.1966, "z_c": 0.2003, "alpha": math.pi, "alphad": -44.1199}


@pytest.fixture(scope="module")
def stored(tmp_path_factory):
    root = tmp_path_factory.mktemp("atlas")
    fam = continue_family(PitchingSLIP(), T12, "xd_c", bounds={"xd_c": (0.0, 25.0)})
    atlas = Atlas(root)
    path = atlas.save(fam, name="pitching-T12", source_command="pytest")
    return atlas, fam, path


def _parser():
    ap = argparse.ArgumentParser(prog="hopsim")
    register(ap.add_subparsers(dest="command", required=True))
    return ap


def _run(capsys, *argv):
    args = _parser().parse_args(list(argv))
    rc = args.func(args)
    return rc, json.loads(capsys.readouterr().out)


def test_round_trip(stored):
    atlas, fam, path = stored
    assert path.exists() and path.with_suffix(".json").exists()
    back = Atlas(atlas.root).load("pitching-T12")
    for name in (
        "points",
        "multipliers",
        "trivial",
        "max_abs",
        "stable",
        "branch",
        "fold",
        "s",
        "T",
        "residual",
    ):
        assert np.array_equal(getattr(back, name), getattr(fam, name)), name
    assert list(back.turning) == list(fam.turning)
    assert back.coords == fam.coords and back.along == fam.along and back.hold == fam.hold
    assert back.params == fam.params and back.parameter is None
    assert [(e.status, e.message) for e in back.ends] == [(e.status, e.message) for e in fam.ends]
    assert set(back.extra) == set(fam.extra)
    for k, v in fam.extra.items():
        assert np.array_equal(back.extra[k], v, equal_nan=True), k
    assert back.name == "pitching-T12" and back.bounds == fam.bounds


def test_metadata_and_columns(stored):
    atlas, fam, path = stored
    meta = json.loads(path.with_suffix(".json").read_text())
    assert meta["model"] == "pitching-slip" and meta["params"]["K_r"] == 2000.0
    assert meta["section"] == "apex" and meta["coords"] == ["xd_c", "z_c", "alpha", "alphad"]
    assert meta["along"] == "xd_c" and meta["source_command"] == "pytest"
    assert meta["hopsim_version"] == __version__
    assert dt.datetime.fromisoformat(meta["created"]).year >= 2024
    assert meta["n_points"] == len(fam) and meta["n_branches"] == 2
    table = pq.read_table(path)
    assert table.num_rows == len(fam)
    assert json.loads(table.schema.metadata[b"hopsim"])["name"] == "pitching-T12"
    for col in (
        "xd_c",
        "z_c",
        "lambda0_re",
        "lambda3_im",
        "max_abs",
        "stable",
        "branch",
        "apex_E_total",
        "td_E_total",
        "td_l_f",
        "td_alpha",
        "lo_alpha",
        "td_loss",
    ):
        assert col in table.column_names, col
    # conservative: the same energy at the apex and after touchdown, nothing lost
    e_ap, e_td = fam.extra["apex_E_total"], fam.extra["td_E_total"]
    assert np.allclose(e_ap, e_td, rtol=1e-9) and np.allclose(fam.extra["td_loss"], 0, atol=1e-8)
    assert atlas.names("pitching-slip") == ["pitching-T12"] and atlas.names("slip") == []


def test_query_at_15_gives_both_branches(stored):
    atlas, _, _ = stored
    gaits = atlas.query(model="pitching-slip", xd_c=15.0)
    assert len(gaits) == 2
    assert sorted(g.branch for g in gaits) == [0, 1]
    assert all(g.refined and g.named()["xd_c"] == 15.0 and g.residual < 1e-9 for g in gaits)
    assert sorted(g.stable for g in gaits) == [False, True]
    rough = atlas.query(model="pitching-slip", xd_c=15.0, refine=False)
    assert len(rough) == 2 and not any(g.refined for g in rough)
    for a, b in zip(
        sorted(gaits, key=lambda g: g.branch), sorted(rough, key=lambda g: g.branch), strict=True
    ):
        assert a.named()["z_c"] == pytest.approx(b.named()["z_c"], rel=1e-2)
    # a derived column can be queried too (interpolated)
    assert len(atlas.query(model="pitching-slip", td_alpha=0.6)) >= 1


def test_query_table_12_quantities(stored):
    """E and l_f of S Table 12 (with eq. (37) corrected, CONVENTIONS.md)."""
    atlas, _, _ = stored
    gaits = atlas.query(model="pitching-slip", xd_c=13.1966)
    assert len(gaits) == 2 and not any(g.stable for g in gaits)
    g = min(gaits, key=lambda g: abs(g.named()["z_c"] - 0.2003))
    d = derive_point(PitchingSLIP(), "apex", g.x)
    assert g.named()["z_c"] == pytest.approx(0.2003, abs=5e-5)  # printed to 4 decimals
    assert d["apex_E_total"] == pytest.approx(89.6633, rel=1e-4)
    assert d["td_l_f"] == pytest.approx(-2.3757, rel=1e-3)
    assert d["td_alpha"] == pytest.approx(0.6461, abs=1e-4)
    assert d["td_rd"] == pytest.approx(-8.3884, rel=1e-3)
    assert d["bot_z_c"] == pytest.approx(0.1807, abs=1e-4)


def test_bad_queries(stored, tmp_path):
    atlas, _, _ = stored
    with pytest.raises(ParameterError, match=r"unknown query column 'speed'.*known:.*xd_c"):
        atlas.query(model="pitching-slip", speed=15.0)
    with pytest.raises(ParameterError, match=r"unknown model.*known"):
        atlas.query(model="hopper9", xd_c=15.0)
    with pytest.raises(ParameterError, match="one column at a time"):
        atlas.query(model="pitching-slip", xd_c=15.0, z_c=0.2)
    with pytest.raises(ParameterError, match="finite"):
        atlas.query(model="pitching-slip", xd_c=math.nan)
    with pytest.raises(ParameterError, match="no families of body-slip"):
        atlas.query(model="body-slip", xd_c=10.0)
    with pytest.raises(ParameterError, match="unknown parameter"):
        atlas.query(model="pitching-slip", params={"Kr": 1.0}, xd_c=15.0)
    with pytest.raises(ParameterError, match="no family 'nope'"):
        atlas.load("nope")
    with pytest.raises(ParameterError, match="may only hold"):
        atlas.path("pitching-slip", "../evil")
    assert atlas.query(model="pitching-slip", xd_c=99.0) == []  # outside the family


def _find_table_12(capsys):
    return _run(
        capsys,
        "gaits",
        "find",
        "pitching-slip",
        "--guess",
        "xd_c=13.1966,z_c=0.2003,alpha=pi,alphad=-44.1199",
        "--hold",
        "xd_c",
    )


def test_cli_find_multiplier_regression(capsys):
    """Regression: our own value (the largest non-trivial multiplier 1.511702 of
    the Table 12 gait, as `hopsim gaits find` reports it; the exact-Jacobian
    value of tests/test_variational.py), not a thesis number: S prints no
    multiplier for this gait. rel 1e-4 leaves room for the fixed-point tolerance
    and catches any change of the model or the map."""
    rc, out = _find_table_12(capsys)
    assert rc == 0 and out["converged"]
    assert out["max_abs_without_trivial"] == pytest.approx(1.511702, rel=1e-4)


def test_cli_find_continue_query(capsys, tmp_path, stored):
    """`hopsim gaits find` reaches the Table 12 gait, "unstable" with the
    printed apex height (Stivala (2023) Table 12, to its 4-decimal rounding);
    then `continue` and `query` on the family it spans."""
    rc, out = _find_table_12(capsys)
    assert rc == 0 and out["converged"] and not out["stable"]
    assert out["gait"]["z_c"] == pytest.approx(0.2003, abs=5e-5)
    root = tmp_path / "atlas"
    rc, out = _run(
        capsys,
        "gaits",
        "continue",
        "pitching-slip",
        "--from",
        "xd_c=13.1966,z_c=0.2003,alpha=pi,alphad=-44.1199",
        "--along",
        "xd_c",
        "--box",
        "xd_c=0:25",
        "--max-points",
        "300",
        "--out",
        str(root),
        "--name",
        "cli-family",
    )
    assert rc == 0 and out["n_branches"] == 2
    assert out["max_apex_height"]["z_c"] == pytest.approx(1.768, rel=5e-3)
    assert all(p.endswith(".png") for p in out["figures"]) and len(out["figures"]) == 3
    meta = json.loads(Path(out["metadata"]).read_text())
    assert meta["source_command"].startswith("hopsim gaits continue pitching-slip --along xd_c")
    rc, out = _run(capsys, "gaits", "query", "pitching-slip", "--xd_c", "15", "--atlas", str(root))
    assert rc == 0 and out["n_gaits"] == 2
    assert {g["branch"] for g in out["gaits"]} == {0, 1}
    rc, out = _run(capsys, "gaits", "list", "--atlas", str(root))
    assert rc == 0 and [f["name"] for f in out["families"]] == ["cli-family"]
    # a failed search: exit code 1 and a message
    rc, out = _run(
        capsys,
        "gaits",
        "find",
        "pitching-slip",
        "--guess",
        "xd_c=13,z_c=3,alpha=pi,alphad=0",
        "--hold",
        "xd_c",
    )
    assert rc == 1 and not out["converged"] and out["message"]


def test_cli_bad_input_raises_parameter_error(tmp_path):
    ap = _parser()
    for argv in (
        ["gaits", "find", "pitching-slip", "--set", "Kr=1", "--guess", "xd_c=1"],
        ["gaits", "find", "pitching-slip", "--guess", "speed=1"],
        ["gaits", "find", "pitching-slip", "--guess", "xd_c=fast"],
        ["gaits", "find", "nobody", "--guess", "xd_c=1"],
        [
            "gaits",
            "continue",
            "pitching-slip",
            "--from",
            "xd_c=13",
            "--along",
            "xd_c",
            "--box",
            "xd_c=0-25",
            "--out",
            str(tmp_path),
        ],
        ["gaits", "query", "pitching-slip", "--xd_c", "15", "--atlas", str(tmp_path / "none")],
    ):
        args = ap.parse_args(argv)
        with pytest.raises(ParameterError):
            args.func(args)
    assert number("-pi/2") == pytest.approx(-math.pi / 2)


def test_figures(stored, tmp_path):
    _, fam, _ = stored
    files = save_family_figures(fam, tmp_path, prefix="f")
    assert [p.name for p in files] == ["f_locus.png", "f_root_locus.png", "f_multipliers.png"]
    assert all(p.stat().st_size > 10_000 for p in files)
    fig = plot_family([fam])
    assert len(fig.axes) == 3  # two loci and the colour bar
    assert len(plot_root_locus(fam).axes) == 2
    assert len(plot_multipliers(fam.gait(0)).axes) == 1
    slices = fixed_angle_slices(fam, n=3, max_points=40)
    assert len(slices) == 3
    fig = plot_slip_surface(slices, fam)
    fig.savefig(tmp_path / "surface.png")
    assert (tmp_path / "surface.png").stat().st_size > 10_000
