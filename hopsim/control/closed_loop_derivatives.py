"""Exact first derivatives of a closed loop, for the variational equations of
its return maps (:mod:`hopsim.analysis.variational`).

With the closed-loop state y = (plant state y_p, controller memory y_m), the
law u = u(y) and the memory rates ẏ_m = r(y) (:mod:`.base`),

    ∂f/∂y = [ ∂f_p/∂y_p + ∂f_p/∂u ∂u/∂y_p ,  ∂f_p/∂u ∂u/∂y_m ]
            [ ∂r/∂y                                           ],

    ∂g/∂y = [∂g/∂y_p, 0] + ∂g/∂u ∂u/∂y     (u of the phase the guard watches),

and an event's jump is the plant's reset (memory unchanged),
``dRdy`` = blockdiag(∂R_p/∂y_p, I), followed by the controller's update U,
``dupdate`` = ∂U/∂y (the variational equations chain them). A closed-form
phase (the law gives no inputs there) holds the memory: blockdiag(∂flow_p, I).
The plant declares ∂f_p/∂y_p, ∂f_p/∂u, ∂g/∂y_p, ∂g/∂u with inputs
(:class:`~hopsim.hybrid.derivatives.ActuatedDerivatives`), the controller
∂u/∂y, ∂r/∂y and ∂U/∂y (:class:`~.base.ControlFunctions`); without either
the closed loop has no exact derivatives. With the law's ∂u/∂p in the
controller's named parameters (``dudp``) the loop also has derivatives in
them (``Derivatives.params``): ∂f/∂p = ∂f_p/∂u ∂u/∂p, ∂g/∂p = ∂g/∂u ∂u/∂p
(resets, memory rates and closed-form phases do not read them).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..hybrid.derivatives import ActuatedDerivatives, Derivatives

if TYPE_CHECKING:
    from .closed_loop import ClosedLoop


def closed_loop_derivatives(loop: ClosedLoop) -> Derivatives | None:
    """The :class:`Derivatives` of ``loop`` (module docstring), or ``None``."""
    plant_der = getattr(loop.plant, "actuated_derivatives", None)
    fns = loop.controller.functions
    if not isinstance(plant_der, ActuatedDerivatives) or None in (fns.dudy, fns.dupdate):
        return None
    if loop.controller.guards:  # no derivatives of a controller's own guards
        return None
    if loop.controller.state_names and fns.drates is None:
        return None
    n_p, n = len(loop.plant.state_names), loop.system.n
    at = loop.layout
    guard_mode = loop.plant.system.tables()["g_phase"]
    law, dudy, drates, dupdate = fns.law, fns.dudy, fns.drates, fns.dupdate

    def inputs(mode, t, y, p):
        return law(int(mode), float(t), y, p, at)

    def dfdy(mode, t, y, p):
        u = inputs(mode, t, y, p)
        A = np.zeros((n, n))
        A[:n_p, :n_p] = plant_der.dfdy(mode, t, y, p, u)
        A[:n_p] += np.asarray(plant_der.dfdu(mode, t, y, p, u)) @ dudy(int(mode), t, y, p, at)
        if n > n_p:
            A[n_p:] = drates(int(mode), t, y, p, at)
        return A

    def dgdy(k, t, y, p):
        mode = int(guard_mode[k])
        u = inputs(mode, t, y, p)
        g = np.zeros(n)
        g[:n_p] = plant_der.dgdy(k, t, y, p, u)
        return g + np.asarray(plant_der.dgdu(k, t, y, p, u)) @ dudy(mode, t, y, p, at)

    def dRdy(k, t, y, p):
        jump = np.eye(n)
        jump[:n_p, :n_p] = plant_der.dRdy(k, t, y, p)
        return jump

    dflow = None
    if plant_der.dflow is not None:

        def dflow(mode, tau, y0, p):
            out = np.eye(n)
            out[:n_p, :n_p] = plant_der.dflow(mode, tau, y0, p)
            return out

    def update(k, t, y, p):
        """∂U/∂y of the controller's update at event ``k``."""
        return np.asarray(dupdate(int(k), t, y, p.copy(), at))

    if fns.dudp is None:
        return Derivatives(dfdy, dgdy, dRdy, dflow, dupdate=update)
    dudp, m = fns.dudp, len(loop.controller.param_names)

    def dfdp(mode, t, y, p):
        out = np.zeros((n, m))
        u = inputs(mode, t, y, p)
        out[:n_p] = np.asarray(plant_der.dfdu(mode, t, y, p, u)) @ dudp(int(mode), t, y, p, at)
        return out

    def dgdp(k, t, y, p):
        mode = int(guard_mode[k])
        u = inputs(mode, t, y, p)
        return np.asarray(plant_der.dgdu(k, t, y, p, u)) @ dudp(mode, t, y, p, at)

    def dRdp(k, t, y, p):
        return np.zeros((n, m))

    def dflowdp(mode, tau, y0, p):
        return np.zeros((n, m))

    return Derivatives(dfdy, dgdy, dRdy, dflow, params=loop.controller.param_names, dfdp=dfdp,
                       dgdp=dgdp, dRdp=dRdp, dflowdp=dflowdp, dupdate=update)  # fmt: skip
