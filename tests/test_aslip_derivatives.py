"""Exact first derivatives of the passive ASLIP (hopsim.models.aslip:
∂f/∂y, ∂g/∂y, ∂R/∂y, ∂flow/∂y0, from the generated partials of P (3.7) and
the kinematics (3.6)) against central differences of the njit functions, and
the exact Jacobian of the apex return map (variational equations) against the
central-difference Jacobian."""

from __future__ import annotations

import math

import numpy as np
import pytest
from checks import central

from hopsim.analysis.return_map import ReturnMap
from hopsim.analysis.stability import jacobian
from hopsim.analysis.variational import exact_jacobian
from hopsim.models import aslip as a
from hopsim.models.aslip import ASLIP

SMOOTH = {"J": 10.0, "L": 0.05, "mu_s": 5.0}  # as tests/test_aslip.py: several strides


def close(exact, fd):
    np.testing.assert_allclose(exact, fd, atol=2e-6 * max(1.0, np.abs(fd).max()))


def stance_states(model, n=6, seed=5):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        th = math.pi / 2 + rng.uniform(-0.3, 0.3)
        psi = rng.uniform(-0.5, 0.5)
        leg = model.params.l_nat * rng.uniform(0.75, 0.98)
        out.append(model.stance_state(leg, psi - th, th, *rng.uniform(-2.0, 2.0, 3)))
    return out


def flight_state(model):
    """A flight state off the guards' kinks: the leg held off the spring's
    rest length, so u1 ≠ 0 in the ground-force guards."""
    y = model.state()
    y[a.DY], y[a.DTH], y[a.LEG] = -1.2, 0.4, 0.86
    return y


def vector_field(mode, p):
    def f(y):
        dy = np.zeros(10)
        a.vector_field(mode, 0.0, y, p, dy)
        return dy

    return f


def test_dfdy_in_both_phases():
    model = ASLIP()
    p = model.pack()
    for y in stance_states(model):
        close(a.dfdy(a.STANCE, 0.0, y, p), central(vector_field(a.STANCE, p), y))
    y = flight_state(model)
    close(a.dfdy(a.FLIGHT, 0.0, y, p), central(vector_field(a.FLIGHT, p), y))


@pytest.mark.parametrize("changes", [{}, {"unloaded_liftoff": 0.0}, {"extended_liftoff": 1.0}])
def test_dgdy_of_every_guard(changes):
    model = ASLIP(**changes)
    p = model.pack()
    states = [*stance_states(model, n=3), flight_state(model)]
    for k in range(len(a.GUARDS)):
        for y in states:
            fd = central(lambda v, k=k: a.guard(k, 0.0, v, p), y)[0]
            close(a.dgdy(k, 0.0, y, p), fd)


def test_dRdy_of_the_resets():
    model = ASLIP()
    p = model.pack()

    def reset(k):
        def f(y):
            out = np.zeros(10)
            a.reset(k, 0.0, y, p, out)
            return out

        return f

    y = flight_state(model)  # the touchdown map is defined off its guard too
    close(a.dRdy(a.TOUCHDOWN, 0.0, y, p), central(reset(a.TOUCHDOWN), y))
    for y in stance_states(model, n=3):
        for k in (a.UNLOADED, a.LIFTOFF, a.EXTENDED, a.APEX):
            close(a.dRdy(k, 0.0, y, p), central(reset(k), y))


def test_dflow_of_the_closed_form_flight():
    model = ASLIP()
    p, y0 = model.pack(), flight_state(model)

    def flow(y):
        out = np.zeros(10)
        a.flow(a.FLIGHT, 0.21, y, p, out)
        return out

    close(a.dflow(a.FLIGHT, 0.21, y0, p), central(flow, y0))


def test_exact_apex_map_jacobian_matches_central_differences():
    """One passive stride apex → touchdown → stance → unloaded lift-off →
    apex: the variational equations with the saltation matrices against
    central differences of the compiled map (accurate to about rtol^(2/3))."""
    model = ASLIP(**SMOOTH)
    rmap = ReturnMap(model, "apex")
    x = rmap.section.reduce(model.state_names, model.state())
    assert rmap(x).ok
    exact = exact_jacobian(rmap, x)
    fd = jacobian(rmap, x)
    np.testing.assert_allclose(exact, fd, atol=1e-6 * np.abs(fd).max())
