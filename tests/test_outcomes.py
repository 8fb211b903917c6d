"""Every way a run can end is a value with a reason (no exception, no hang)."""

from __future__ import annotations

import numpy as np
import pytest

from hopsim import SLIP, Status, simulate
from hopsim.hybrid.compiled import build_section_map
from hopsim.hybrid.outcomes import REMEDY


@pytest.mark.parametrize("backend", ["compiled", "reference"])
def test_no_touchdown_when_flight_outlasts_its_limit(backend):
    """With g = 1e-5 m/s² the fall from 0.26 m to touchdown height takes
    sqrt(2 (0.26 − r0 cos 0.35) / g) ≈ 93 s, beyond the 60 s flight limit."""
    model = SLIP(g=1e-5)
    tr = simulate(
        model, model.state(xd_c=0.1, z_c=0.26), t_end=100.0, dt_sample=0.5, backend=backend
    )
    assert tr.outcome.status == Status.NO_TOUCHDOWN
    assert tr.outcome.reason.startswith("no_touchdown at t = 60 s")
    assert REMEDY[Status.NO_TOUCHDOWN] in tr.outcome.reason
    assert not tr.events


def test_event_budget_ends_the_run():
    model = SLIP()
    tr = simulate(model, model.state(xd_c=3.0, z_c=0.26), max_events=5, t_end=50.0)
    assert tr.outcome.status == Status.COMPLETED
    assert [e.guard for e in tr.events] == ["touchdown", "bottom", "liftoff", "apex", "touchdown"]


def test_step_limit_is_an_outcome():
    model = SLIP()
    tr = simulate(model, model.state(xd_c=3.0, z_c=0.26), max_steps=3, t_end=5.0)
    assert tr.outcome.status == Status.STEP_LIMIT
    assert "too many steps" in tr.outcome.reason


def test_section_map_reports_no_return():
    model = SLIP()
    section_map = build_section_map(model.system, "apex", disable=("bottom",))
    y0 = model.state(xd_c=3.0, z_c=0.26)
    status, t, _, _ = section_map(y0, 0, model.pack(), 0.1, 1e-11, 1e-12)
    assert Status(status) == Status.NO_RETURN and t == pytest.approx(0.1)
    status, t, yb, y1 = section_map(y0, 0, model.pack(), 10.0, 1e-11, 1e-12)
    assert Status(status) == Status.COMPLETED and y1[3] == pytest.approx(0.0, abs=1e-12)
    # the same map through simulate()
    tr = simulate(model, y0, stop_at="apex", disable=("bottom",), dt_sample=0.0)
    assert t == pytest.approx(tr.events[-1].t, abs=1e-14)
    np.testing.assert_allclose(y1, tr.events[-1].y_after, atol=1e-14)
    np.testing.assert_allclose(yb, tr.events[-1].y_before, atol=1e-14)


def test_stop_at_unknown_guard_lists_known():
    model = SLIP()
    with pytest.raises(ValueError, match="known guards: touchdown, apex"):
        simulate(model, stop_at="peak")
