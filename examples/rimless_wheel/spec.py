"""The rimless wheel's Lagrangian, contact points and contact sets (sympy).

A hub of mass m and inertia J about its centre carries spokes of length L,
2α apart; the ground is the x axis and gravity is tilted by the slope γ, so
that the wheel rolls downhill towards +x. Coordinates q = (x, y, θ): the hub
and the angle of the stance spoke from the downward vertical (the foot ahead
of the hub when θ > 0; rolling forward, θ falls from α to −α). An ankle torque
u acts on θ. Only this file needs sympy: the model imports the generated
``equations`` module.

Regenerate ``equations.py`` with ``python examples/rimless_wheel/spec.py``
(``--check`` only compares).
"""

from __future__ import annotations

import sys
from pathlib import Path

import sympy as sp

from hopsim.mechanics.generate import write
from hopsim.mechanics.lagrange import LagrangianSpec


def spec() -> LagrangianSpec:
    x, y, theta = q = sp.symbols("x y theta", real=True)
    xd, yd, thetad = qd = sp.symbols("xd yd thetad", real=True)
    m, J, L, g, gamma, alpha = params = sp.symbols("m J L g gamma alpha", positive=True)
    u = sp.Symbol("u", real=True)

    def spoke(angle):  # the foot of the spoke at ``angle`` from the downward vertical
        return (x + L * sp.sin(angle), y - L * sp.cos(angle))

    kin_trans, kin_rot = m * (xd**2 + yd**2) / 2, J * thetad**2 / 2
    grav = m * g * (y * sp.cos(gamma) - x * sp.sin(gamma))  # the slope tilts gravity
    return LagrangianSpec(
        name="rimless_wheel",
        source="a rimless wheel with a massive hub (McGeer 1990), examples/rimless_wheel",
        spec="examples/rimless_wheel/spec.py",
        q=q,
        qd=qd,
        params=params,
        T=kin_trans + kin_rot,
        V=grav,
        inputs=(u,),
        Q=(sp.S.Zero, sp.S.Zero, u),  # the ankle torque on the wheel
        points={"hub": (x, y), "foot": spoke(theta), "next_foot": spoke(theta + 2 * alpha)},
        module="rimless_wheel.equations",
        energies={"kin_trans": kin_trans, "kin_rot": kin_rot, "grav": grav},
        contacts={"stance": ("foot",), "strike": ("next_foot",)},
        regenerate="python examples/rimless_wheel/spec.py",
    )


if __name__ == "__main__":
    check = "--check" in sys.argv[1:]
    same = write(spec(), Path(__file__).with_name("equations.py"), check=check)
    print("equations.py", "is up to date" if same else ("is OUT OF DATE" if check else "written"))
    sys.exit(1 if check and not same else 0)
