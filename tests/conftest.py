"""Shared pieces of the engine and model tests.

* A model-independent hybrid system, the bouncing ball, declared with
  :class:`hopsim.hybrid.system.HybridSystem` and integrated by both engines (it
  offers no closed form), so engine tests do not rely on the SLIP family.
* The apex starts of the Stivala (2023) §4 runs and the gaits of Appendix A
  (corrected where CONVENTIONS.md lists an erratum).
* Small helpers that turn event logs into energies and compare two runs.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from numba import njit

from hopsim import SLIP, BodySLIP, PitchingSLIP
from hopsim.hybrid.system import Guard, HybridSystem, Phase
from hopsim.models.base import Model
from hopsim.params import Params, param

# --------------------------------------------------------------------------- bouncing ball

# state (z, v); parameters p = (g, e, offset)
B_G, B_E, B_OFFSET = range(3)
IMPACT, IMPACT_B, TOP = range(3)


@njit
def ball_vector_field(mode, t, y, p, dy):
    dy[0] = y[1]
    dy[1] = -p[B_G]


@njit
def ball_guard(k, t, y, p):
    if k == IMPACT:
        return y[0]
    if k == IMPACT_B:  # the impact seen ``offset`` metres higher (tie-rule tests)
        return y[0] - p[B_OFFSET]
    return y[1]  # TOP: v = 0 going down


@njit
def ball_reset(k, t, y, p, out):
    out[:] = y
    if k != TOP:  # impact or impact_b
        out[0] = 0.0
        out[1] = -p[B_E] * y[1]


BALL_SYSTEM = HybridSystem(
    name="bouncing-ball",
    state_names=("z", "v"),
    phases=(Phase("air"),),
    guards=(
        Guard("impact", "air", -1, "air", description="z = 0"),
        Guard("impact_b", "air", -1, "air", description="z = offset"),
        Guard("top", "air", -1, "air", description="v = 0"),
    ),
    vector_field=ball_vector_field,
    guard=ball_guard,
    reset=ball_reset,
)


@dataclasses.dataclass(frozen=True)
class BallParams(Params):
    g: float = param(9.81, "m/s^2", "gravitational acceleration")
    e: float = param(0.5, "", "coefficient of restitution", strict=False)
    offset: float = param(0.0, "m", "offset of the second impact guard", strict=False)


class Ball(Model):
    """A point mass bouncing on the ground; v ↦ −e v at each impact."""

    name = "ball"
    title = "bouncing ball"
    source = "test system"
    ParamsType = BallParams
    system = BALL_SYSTEM
    initial_phase = "air"

    def pack(self) -> np.ndarray:
        pr = self.params
        return np.array([pr.g, pr.e, pr.offset])

    def default_state(self) -> dict[str, float]:
        return {"z": 1.0, "v": 0.0}

    def observables(self, y: np.ndarray, mode: np.ndarray) -> dict[str, np.ndarray]:
        return {"E_total": 0.5 * y[:, 1] ** 2 + self.params.g * y[:, 0]}


def ball_impact_times(z0: float, e: float, n: int, g: float = 9.81) -> np.ndarray:
    """Closed-form times of the first ``n`` impacts of a ball dropped from rest
    at height z0: t1 = sqrt(2 z0/g), t_{k+1} = t_k + 2 e^k v1/g."""
    v1 = math.sqrt(2.0 * g * z0)
    t = [math.sqrt(2.0 * z0 / g)]
    for k in range(1, n):
        t.append(t[-1] + 2.0 * e**k * v1 / g)
    return np.array(t)


@pytest.fixture(scope="session")
def ball_cls():
    return Ball


# --------------------------------------------------------------------------- SLIP family starts

ALPHA_AP = math.pi  # somersault gaits have their apex at alpha = pi (CONVENTIONS.md)
# S Table 13, corrected (CONVENTIONS.md errata): the printed AP z_c is copied from
# Table 12; the table's own lift-off column gives the apex height.
T13_Z_AP = 0.1836 + 0.3989**2 / (2.0 * 9.81)

STARTS = {
    # S §4.1.2: stable SLIP run
    "slip-stable": (SLIP, {}, {"x_c": 0.0, "xd_c": 3.0, "z_c": 0.26, "alpha": 0.35}),
    # S §4.1.4: unstable SLIP gait
    "slip-unstable": (
        SLIP,
        {"alpha_TD": 0.3011},
        {"x_c": 0.0, "xd_c": 2.26, "z_c": 0.9169, "alpha": 0.3011},
    ),
    # S Table 12 (unstable somersault gait)
    "pitch-T12": (
        PitchingSLIP,
        {},
        {"alpha": ALPHA_AP, "alphad": -44.1199, "xd_c": 13.1966, "z_c": 0.2003},
    ),
    # S Table 13 (stable gait), apex height corrected (see above)
    "pitch-T13": (
        PitchingSLIP,
        {},
        {"alpha": ALPHA_AP, "alphad": -61.1913, "xd_c": 18.1294, "z_c": T13_Z_AP},
    ),
    # S Table 14 / §4.2.2 ("very unstable" gait)
    "pitch-T14": (
        PitchingSLIP,
        {},
        {"alpha": ALPHA_AP, "alphad": -9.6476, "xd_c": 3.9925, "z_c": 0.5722},
    ),
    # S §4.2.4.2 open-loop start (Table 12 rounded to three digits)
    "pitch-4242": (
        PitchingSLIP,
        {},
        {"alpha": ALPHA_AP, "alphad": -44.120, "xd_c": 13.197, "z_c": 0.200},
    ),
    # S §4.3.3.1, gait 1 (Table 15)
    "body-T15": (BodySLIP, {}, {"alpha": ALPHA_AP, "alphad": -28.98, "xd_c": 8.637, "z_c": 0.2303}),
    # S Table 16, gait 2
    "body-T16": (
        BodySLIP,
        {},
        {"alpha": ALPHA_AP, "alphad": -43.9146, "xd_c": 12.8641, "z_c": 0.2046},
    ),
}


def make_start(key: str, **param_changes: float):
    """(model, y0) of a named start."""
    cls, params, state = STARTS[key]
    model = cls(**{**params, **param_changes})
    return model, model.state(**state)


@pytest.fixture(scope="session")
def start():
    return make_start


# --------------------------------------------------------------------------- helpers


def event_observables(tr, name: str):
    """Observable ``name`` just before and just after every event of ``tr``."""
    model, system = tr.model, tr.model.system
    if not tr.events:
        return np.zeros(0), np.zeros(0)
    yb = np.array([e.y_before for e in tr.events])
    ya = np.array([e.y_after for e in tr.events])
    mb = np.array([system.phase_index(e.phase_before) for e in tr.events], dtype=np.int64)
    ma = np.array([system.phase_index(e.phase_after) for e in tr.events], dtype=np.int64)
    return model.observables(yb, mb)[name], model.observables(ya, ma)[name]


def phase_segments(tr):
    """For each phase between two events (and the first and last one): the
    phase name and the array of its samples (t, y) including the states just
    after the event that opened it and just before the one that closed it."""
    bounds = [(tr.t[0], tr.model.system.phases[int(tr.mode[0])].name, None)]
    for e in tr.events:
        bounds.append((e.t, e.phase_after, e))
    segs = []
    for i, (t_a, ph, e_open) in enumerate(bounds):
        e_close = tr.events[i] if i < len(tr.events) else None
        t_b = e_close.t if e_close is not None else tr.t[-1]
        inside = (tr.t > t_a) & (tr.t < t_b)
        ys = [tr.y[0] if e_open is None else e_open.y_after]
        ys += list(tr.y[inside])
        if e_close is not None:
            ys.append(e_close.y_before)
        segs.append((ph, np.array(ys)))
    return segs


def max_event_difference(a, b) -> tuple[float, float]:
    """Largest event-time and event-state (before and after) difference of two
    runs with the same event sequence."""
    dt = max((abs(x.t - y.t) for x, y in zip(a.events, b.events, strict=True)), default=0.0)
    dy = max(
        (
            max(np.max(np.abs(x.y_before - y.y_before)), np.max(np.abs(x.y_after - y.y_after)))
            for x, y in zip(a.events, b.events, strict=True)
        ),
        default=0.0,
    )
    return float(dt), float(dy)


def assert_finite(tr) -> None:
    assert np.all(np.isfinite(tr.y)), f"non-finite sample in {tr.model.name}"
    for e in tr.events:
        assert np.all(np.isfinite(e.y_before)) and np.all(np.isfinite(e.y_after))
        assert math.isfinite(e.t)


# --------------------------------------------------------------------------- scenario runs


@pytest.fixture(scope="session")
def scenario_report(tmp_path_factory):
    """``scenario_report(name)``: the scenario run at full length without figures
    or animation, once per test session (several test files read the same runs);
    treat the report as read-only."""
    from hopsim.report import run_scenario
    from hopsim.scenarios import load

    cache = {}

    def run(name: str):
        if name not in cache:
            folder = tmp_path_factory.mktemp(name)
            cache[name] = run_scenario(load(name), folder, figures=False, animation=False)
        return cache[name]

    return run
