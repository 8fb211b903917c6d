"""Thumper's parameters: the named set ``standin`` (THUMPER.md §5).

P's parameter figure (Fig. 5.2, right) is lost and Table B.1 lists only names,
so every value carries its provenance in its description: **G** given by
Poulakakis (2009) (with where), **SI** a documented stand-in (and why). A user's
own robot replaces the stand-ins with ``ThumperParams(...)`` or
``Thumper(m_Th=..., ...)``; the bounds keep every set physical (positive
masses and inertias, links longer than their COM offsets are not enforced).
"""

from __future__ import annotations

import dataclasses

from ...params import (
    MAX_FRICTION,
    MAX_GRAVITY,
    MAX_INERTIA,
    MAX_LENGTH,
    MAX_MASS,
    MAX_RATIO,
    MAX_STIFFNESS,
    MAX_TORQUE,
    Params,
    param,
)


@dataclasses.dataclass(frozen=True)
class ThumperParams(Params):
    """Thumper, Poulakakis (2009) §5.2–5.3 and App. B, with the stand-ins of
    THUMPER.md §5 where P's table is lost."""

    m_Tor: float = param(
        27.0, "kg", "torso mass; SI: Table 4.1, 'roughly Thumper' (4.6.1)", max=MAX_MASS
    )
    J_Tor: float = param(
        1.0, "kg m^2", "torso inertia about its COM; SI: Table 4.1", max=MAX_INERTIA
    )
    L_T: float = param(
        0.25, "m", "hip to torso COM, on the torso axis; SI: Table 4.1", max=MAX_LENGTH
    )
    m_Th: float = param(
        2.0, "kg", "thigh mass; SI: legs 'relatively light' but not massless", max=MAX_MASS
    )
    J_Th: float = param(
        0.04, "kg m^2", "thigh inertia about its COM; SI: about m d^2/12", max=MAX_INERTIA
    )
    c_Th: float = param(0.15, "m", "hip to thigh COM along the thigh; SI", max=MAX_LENGTH)
    m_Sh: float = param(1.0, "kg", "shin mass; SI: legs 'relatively light'", max=MAX_MASS)
    J_Sh: float = param(
        0.02, "kg m^2", "shin inertia about its COM; SI: about m d^2/12", max=MAX_INERTIA
    )
    c_Sh: float = param(0.15, "m", "knee to shin COM along the shin; SI", max=MAX_LENGTH)
    d: float = param(0.5, "m", "thigh = shin length (5.3); SI: 2d > l_nat = 0.91 m", max=MAX_LENGTH)
    J_LA: float = param(0.06, "kg m^2", "transmission inertia on q_LA (B.3); SI", max=MAX_INERTIA)
    J_LS: float = param(0.01, "kg m^2", "transmission inertia on q_LS (B.3); SI", max=MAX_INERTIA)
    J_mLS: float = param(
        5e-4,
        "kg m^2",
        "leg-shape motor inertia on q_mLS (B.3); SI: mu^2 J_mLS ~ 0.5 in flight",
        max=MAX_INERTIA,
    )
    k_T: float = param(
        90.0,
        "N m/rad",
        "series spring (5.5); SI: the energy of k_A = 7578 N/m over l 0.9->0.8",
        max=MAX_STIFFNESS,
    )
    mu1: float = param(5.196, "-", "spring deflection per q_LS (5.4); G (5.4), §5.2", max=MAX_RATIO)
    mu2: float = param(
        0.1646, "-", "spring deflection per q_mLS (5.4); G (5.4), §5.2", max=MAX_RATIO
    )
    n_LA: float = param(
        10.0, "-", "leg-angle reduction, u_LA acts as n_LA u_LA on q_LA; SI", max=MAX_RATIO
    )
    g: float = param(
        9.81, "m/s^2", "gravitational acceleration; SI: P never states g", max=MAX_GRAVITY
    )
    mu_s: float = param(0.7, "-", "static friction coefficient (5.59); G §6.6", max=MAX_FRICTION)
    u_LA_max: float = param(
        32.781, "N m", "leg-angle motor torque limit; G §6.6, p.149", max=MAX_TORQUE
    )
    u_LS_max: float = param(
        62.130, "N m", "leg-shape motor torque limit; G §6.6, p.149", max=MAX_TORQUE
    )


PARAMETER_SETS: dict[str, ThumperParams] = {"standin": ThumperParams()}
"""Named parameter sets; ``standin`` is THUMPER.md's documented stand-in."""
