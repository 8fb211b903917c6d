"""Exact passive gaits of the planar monopod at the touchdown section (after the
impact), started from the approximate gait of S §5.3.1, eq. (69)–(78)."""

from __future__ import annotations

import numpy as np
import pytest

from hopsim.analysis import ReturnMap, find_fixed_point, stability
from hopsim.models.monopod import Monopod


@pytest.fixture(scope="module")
def gait():
    model = Monopod()
    rmap = ReturnMap(model, "touchdown")
    start = model.approximate_passive_gait(1.530, 0.202, -0.946)
    x0 = rmap.section.reduce(model.state_names, start)
    # the gaits form a family (the touchdown loss is quadratic in μ_TD): hold α
    fp = find_fixed_point(rmap, dict(zip(rmap.coords, x0, strict=True)), hold=("alpha",))
    return model, rmap, fp


def test_numerical_gait_of_fig_61(gait):
    """S §5.3.1: the numerical gait (ẋ0, α0, ż0) = (1.530, 0.202, −0.946). Ours,
    an exact full-state fixed point at α0 = 0.202, lies within 0.5 % of it (the
    thesis's gait is near-periodic only, CONVENTIONS.md)."""
    model, rmap, fp = gait
    assert fp.converged, fp.message
    y = rmap.lift(fp.x)
    xd, zd = y[model.state_names.index("xd_c")], y[model.state_names.index("zd_c")]
    assert abs(xd / 1.530 - 1.0) < 5e-3
    assert abs(zd / -0.946 - 1.0) < 5e-3


def test_passive_gait_is_unstable(gait):
    """S Fig. 62: at least one multiplier outside the unit circle; the family's
    multiplier 1 is set apart."""
    model, rmap, fp = gait
    st = stability(rmap, fp.x, conservative=model.gait_families)
    assert abs(st.multipliers[st.trivial] - 1.0) < 1e-5
    assert st.max_abs > 1.0 and not st.stable
    assert np.sum(np.abs(st.multipliers) > 1.0 + 1e-5) >= 1
