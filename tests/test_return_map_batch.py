"""ReturnMap in compiled code (issue 9 part 4): the single call and the batch
give what lifting, running the raw section map and reducing in Python gave,
bit for bit, with the same outcomes; the batch equals N single calls; the
central-difference Jacobian through the batch equals the column-by-column one."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hopsim import SLIP, ParameterError, PitchingSLIP
from hopsim.analysis import MapBatch, ReturnMap, jacobian
from hopsim.analysis.return_map import MapResult
from hopsim.hybrid.outcomes import REMEDY, Outcome, Status

T12 = {"xd_c": 13.1966, "z_c": 0.2003, "alpha": math.pi, "alphad": -44.1199}


def python_call(rmap: ReturnMap, x: np.ndarray) -> MapResult:
    """The map as ReturnMap.__call__ computed it before the compiled lift and
    reduce: Section.lift, the raw section map, Section.reduce, the outcome."""
    x = np.asarray(x, dtype=float)
    y0 = rmap.lift(x)
    status, t, y_before, y_after = rmap.section_map(
        y0, rmap.mode0, rmap.p.copy(), rmap.t_max, rmap.rtol, rmap.atol
    )
    status = Status(status)
    y = y_after if rmap.section.after else y_before
    x1 = rmap.section.reduce(rmap.model.state_names, y, reference=x)
    if status == Status.COMPLETED:
        return MapResult(x1, float(t), Outcome(status, "returned to the section"), y)
    reason = f"{status.name.lower()} before returning to {rmap.section.name} (t = {t:.6g} s)"
    return MapResult(x1, float(t), Outcome(status, f"{reason}; {REMEDY[status]}"), y)


def python_jacobian(rmap: ReturnMap, x: np.ndarray) -> np.ndarray:
    """The central-difference Jacobian as stability.jacobian computed it
    before the batch: two single calls per column."""
    h_rel = max(rmap.rtol, 1e-15) ** (1.0 / 3.0)
    n = len(x)
    J = np.empty((n, n))
    for j in range(n):
        h = h_rel * max(1.0, abs(x[j]))
        e = np.zeros(n)
        e[j] = h
        plus, minus = rmap(x + e), rmap(x - e)
        J[:, j] = (plus.x - minus.x) / (2.0 * h) if plus.ok and minus.ok else np.nan
    return J


def assert_same(a: MapResult, b: MapResult) -> None:
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.y, b.y)
    assert a.T == b.T and a.outcome == b.outcome


def spread(x0: np.ndarray, scale: np.ndarray, n: int, seed: int) -> np.ndarray:
    return x0 + scale * np.random.default_rng(seed).standard_normal((n, len(x0)))


@pytest.fixture(scope="module")
def maps():
    pm = PitchingSLIP()
    x_apex = np.array([T12[c] for c in ("xd_c", "z_c", "alpha", "alphad")])
    slip_points = np.vstack(
        [
            spread(np.array([3.0, 0.26]), np.array([0.05, 0.005]), 6, 0),
            [[3.0, 0.05], [3.0, 0.2], [8.0, 0.26]],  # these fall
        ]
    )
    apex = ReturnMap(pm, "apex")
    td = ReturnMap(pm, "touchdown")
    y_td = td.section_map(apex.lift(x_apex), apex.mode0, pm.pack(), 60.0, 1e-12, 1e-13)[3]
    x_td = td.section.reduce(pm.state_names, y_td)
    return {
        "slip apex": (ReturnMap(SLIP(alpha_TD=0.35), "apex"), slip_points),
        # the Table 12 somersault: α wraps by whole turns; α = 0 at apex falls
        "pitching apex": (
            apex,
            np.vstack([spread(x_apex, 1e-3, 4, 1), [[1.0, 0.3, math.pi, 0.0]]]),
        ),
        # a section whose lift completes coordinates in Python (COM from α)
        "pitching touchdown": (td, spread(x_td, 1e-3, 4, 2)),
    }


def test_the_sections_of_a_system_share_one_compiled_map(maps):
    """The pitching SLIP's apex and touchdown maps (different guards, angles,
    lifts and watched guards) run on one compiled section map and one
    compiled return map: what differs is passed at run time (each module
    compiled would compile the event loop into itself again); both still
    equal the Python pipeline (the test below)."""
    apex, td = maps["pitching apex"][0], maps["pitching touchdown"][0]
    assert apex.section_map.stop != td.section_map.stop and apex._plan[10] != td._plan[10]
    assert apex.section_map.compiled is td.section_map.compiled
    assert apex._compiled is td._compiled
    other = ReturnMap(PitchingSLIP(), "apex", disable=("leg_collapsed",))
    assert other._compiled is apex._compiled and not np.array_equal(
        other.section_map.enabled, apex.section_map.enabled
    )


@pytest.mark.parametrize("name", ["slip apex", "pitching apex", "pitching touchdown"])
def test_single_and_batch_equal_the_python_pipeline(maps, name):
    rmap, X = maps[name]
    batch = rmap.batch(X)
    assert isinstance(batch, MapBatch) and len(batch) == len(X)
    for i, x in enumerate(X):
        expected = python_call(rmap, x)
        assert_same(rmap(x), expected)
        assert_same(batch[i], expected)
    np.testing.assert_array_equal(batch.ok, [o.ok for o in batch.outcomes()])


def test_failed_strides_keep_their_outcomes(maps):
    rmap, X = maps["slip apex"]
    batch = rmap.batch(X)
    assert batch.ok[:6].all() and not batch.ok[6:].any()
    fell = rmap(X[6]).outcome
    assert fell.status == Status.FELL
    assert fell.reason.startswith("fell before returning to apex (t = ")
    assert fell.reason.endswith(REMEDY[Status.FELL])
    assert rmap(X[0]).outcome == Outcome(Status.COMPLETED, "returned to the section")
    short = ReturnMap(rmap.model, "apex", t_max=1e-3)  # ends before the apex comes back
    assert short(X[0]).outcome.status == Status.NO_RETURN
    assert_same(short(X[0]), python_call(short, X[0]))
    assert_same(short.batch(X[:1])[0], python_call(short, X[0]))
    pitching, Xp = maps["pitching apex"]
    assert not pitching(Xp[-1]).ok and not pitching.batch(Xp).ok[-1]


@pytest.mark.parametrize("name", ["slip apex", "pitching apex", "pitching touchdown"])
def test_jacobian_through_the_batch_equals_the_column_loop(maps, name):
    rmap, X = maps[name]
    np.testing.assert_array_equal(jacobian(rmap, X[0]), python_jacobian(rmap, X[0]))


def test_batch_shapes(maps):
    rmap, _ = maps["slip apex"]
    empty = rmap.batch(np.zeros((0, 2)))
    assert empty.x.shape == (0, 2) and empty.y.shape == (0, 8) and empty.outcomes() == []
    td, _ = maps["pitching touchdown"]
    assert td.batch(np.zeros((0, 3))).y.shape == (0, td.model.system.n)
    with pytest.raises(ParameterError, match="2 reduced coordinates"):
        rmap.batch(np.zeros((3, 3)))
    with pytest.raises(ParameterError, match="2 reduced coordinates"):
        rmap(np.zeros(3))
    with pytest.raises(ParameterError, match="2 reduced coordinates"):
        rmap(np.zeros((1, 2)))
