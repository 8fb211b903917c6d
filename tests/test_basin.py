"""SLIP auto-stabilisation (S §4.1.3): the compiled basin iteration against
simulate() and the Python return map, the task's columns, and the figures."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from hopsim import SLIP, ParameterError, Status, simulate
from hopsim.analysis import ReturnMap
from hopsim.studies.slip_basin import (
    COLUMNS,
    INVALID_START,
    basin_batch,
    basin_task,
    gait_surface,
    iterate_return_map,
    run_basin,
    summarize,
)
from hopsim.viz.basin import save_basin_figures

RTOL, ATOL = 1e-12, 1e-13
# (alpha_TD, xd0, z0): S §4.1.2 start, two more that converge, one that falls,
# one that runs out of strides, one with the foot below the ground
POINTS = [
    (0.35, 3.0, 0.26),
    (0.4, 4.0, 0.30),
    (0.3, 2.6, 0.30),
    (0.35, 2.0, 0.40),
    (0.35, 2.75, 0.275),
    (0.3, 3.0, 0.22),
]


@pytest.fixture(scope="module")
def cols():
    pts = [{"alpha_TD": a, "xd0": x, "z0": z, "rtol": RTOL, "atol": ATOL} for a, x, z in POINTS]
    return basin_batch(pts)


def test_categories(cols):
    assert set(cols) == set(COLUMNS)
    assert cols["converged"].tolist() == [True, True, True, False, False, False]
    assert cols["fell"].tolist() == [False, False, False, True, False, False]
    assert cols["status"].tolist() == [0, 0, 0, int(Status.FELL), 0, INVALID_START]
    assert cols["strides"][4] == 30 and not cols["converged"][4]  # ran out of strides
    assert cols["strides"][5] == 0 and cols["xd"][5] == 3.0  # nothing iterated
    assert np.all(cols["delta"][:3] <= 1e-8)


def test_section_4_1_2_start_settles_on_a_stable_gait(cols):
    """Stivala (2023) §4.1.2: from the apex (ẋ, z) = (3 m/s, 0.26 m) with
    α_TD = 0.35 rad the SLIP converges to a stable periodic gait; S §4.1.4 says
    the unstable gait (2.26 m/s, 0.9169 m) "jumps higher while advancing at a
    lower horizontal speed" than this one. S prints no number for the gait
    reached. The SLIP is "energy conservative" (S §4.1.4), so the apex energy
    per unit mass, g z + ẋ²/2, is that of the start (to 1e-9: the integrator's
    rtol 1e-12 over 20 strides)."""
    assert cols["converged"][0] and not cols["fell"][0]
    assert cols["xd"][0] > 2.26 and cols["z"][0] < 0.9169
    g = SLIP(alpha_TD=0.35).params.g
    assert g * cols["z"][0] + 0.5 * cols["xd"][0] ** 2 == pytest.approx(
        g * 0.26 + 0.5 * 3.0**2, abs=1e-9
    )


def test_section_4_1_2_start_regression(cols):
    """Regression: our own value (the apex (3.09181, 0.231493) produced by
    basin_batch at rtol 1e-12 from the §4.1.2 start, and equal to simulate()'s,
    test_against_simulate), not a thesis number. Held to 1e-5: the values are
    kept to 5–6 decimals, and the run repeats itself to 1e-9."""
    assert cols["xd"][0] == pytest.approx(3.09181, abs=1e-5)
    assert cols["z"][0] == pytest.approx(0.231493, abs=1e-5)


@pytest.mark.parametrize("i", range(5))
def test_against_simulate(cols, i):
    """A continuous run over the same number of strides ends at the same apex."""
    a, xd0, z0 = POINTS[i]
    model = SLIP(alpha_TD=a)
    y0 = model.state(xd_c=xd0, z_c=z0, alpha=a)
    n = int(cols["strides"][i])
    stop = n + 1 if cols["fell"][i] else n  # a fall comes before the next apex
    tr = simulate(
        model,
        y0,
        stop_at="apex",
        stop_count=stop,
        disable=("bottom",),
        dt_sample=0.0,
        t_end=60.0,
        rtol=RTOL,
        atol=ATOL,
    )
    apexes = [e for e in tr.events if e.guard == "apex"]
    if cols["fell"][i]:
        assert tr.outcome.status == Status(int(cols["status"][i]))
        assert len(apexes) == n
        return
    assert tr.outcome.ok and len(apexes) == n
    y = apexes[-1].y_after
    assert abs(y[1] - cols["xd"][i]) < 1e-9 and abs(y[2] - cols["z"][i]) < 1e-9
    assert cols["T"][i] == pytest.approx(apexes[-1].t - apexes[-2].t, abs=1e-9)


def test_invalid_start_is_what_simulate_rejects():
    model = SLIP(alpha_TD=0.3)
    with pytest.raises(ParameterError, match="below the ground"):
        simulate(model, model.state(xd_c=3.0, z_c=0.22, alpha=0.3), t_end=1.0)


def test_equals_python_return_map_bitwise(cols):
    for i in (0, 1, 4):
        a, xd0, z0 = POINTS[i]
        rm = ReturnMap(SLIP(alpha_TD=a), "apex", rtol=RTOL, atol=ATOL)
        x = np.array([xd0, z0])
        for _ in range(int(cols["strides"][i])):
            x = rm(x).x
        assert (x[0], x[1]) == (cols["xd"][i], cols["z"][i])
        it = iterate_return_map(rm, [[xd0, z0]], strides=int(cols["strides"][i]), tol=0.0)
        assert it.x[0].tolist() == x.tolist()


def test_task_equals_batch(cols):
    a, xd0, z0 = POINTS[3]
    one = basin_task({"alpha_TD": a, "xd0": xd0, "z0": z0, "rtol": RTOL, "atol": ATOL})
    assert set(one) == set(COLUMNS)
    for k in COLUMNS:
        assert one[k] == cols[k][3] or (np.isnan(one[k]) and np.isnan(cols[k][3]))


def test_bad_points_raise():
    with pytest.raises(ParameterError, match="unknown name"):
        basin_batch([{"alpha_TD": 0.35, "xd0": 3.0, "z0": 0.26, "stiffness": 1.0}])
    with pytest.raises(ParameterError, match="needs z0"):
        basin_batch([{"alpha_TD": 0.35, "xd0": 3.0}])
    with pytest.raises(ParameterError, match="K_r"):
        run_basin([0.35], [3.0], [0.26], "unused", params={"K_r": -1.0})


def test_small_sweep_summary_and_figures(tmp_path):
    res = run_basin(
        [0.3, 0.35],
        np.linspace(2.4, 4.0, 9),
        np.linspace(0.22, 0.4, 7),
        tmp_path / "b",
        chunk_size=40,
        workers=1,
        progress=False,
    )
    tab = res.table
    assert tab.num_rows == 2 * 9 * 7 and len(res.computed) == 4
    s = summarize(tab)
    json.dumps(s)
    assert s["points"] == 126
    assert s["converged"] + s["fell"] + s["not_converged"] + s["invalid_start"] == 126
    assert s["converged"] > 10 and s["fell"] > 10
    surf = gait_surface(tab)
    assert surf["xd_AP"].size == s["converged"]
    assert set(np.unique(surf["alpha_TD"])) == {0.3, 0.35}
    paths = save_basin_figures(tab, tmp_path / "figs")
    names = {p.name for p in paths}
    assert names == {
        "auto_stabilisation.png",
        "basin_alpha_0.3.png",
        "basin_alpha_0.35.png",
        "gait_surface.png",
    }
    for p in paths:
        with Image.open(p) as im:
            assert im.format == "PNG" and min(im.size) > 300
        assert p.stat().st_size > 10_000
