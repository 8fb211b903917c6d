"""Energy regulation of the 1D hopper, Stivala (2023) §3.2, eq. (13)–(22).

In stance the joint force is

    f = −γ_E (E − E_des) q̇                                   eq. (13), "plain"

so that, with Ė = f q̇ in stance (eq. (14), no damping there),

    Ė + γ_E q̇² (E − E_des) = 0                                eq. (15).

Two variants avoid the false landings of S §3.2 (N_z⁺ < 0, eq. (19)):

* "saturated", eq. (20)–(21): f = sat(−γ_E (E − E_des) q̇), sat(x) = max(x, 0),
  so the leg only pushes;
* "force-margin", eq. (22): f = max(−γ_E (E − E_des) q̇, −β (m2 g − F_el)) with
  β ∈ [0, 1) and F_el the spring force, so N_z = m2 g − F_el + f stays at least
  (1 − β)(m2 g − F_el); β = 0 is the saturated law.

In flight f = 0. The set point comes from a desired apex height z_des by
eq. (16)–(18) (:func:`hopsim.models.hopper1d.desired_energy`). The schedule of
apex targets (one per jump, the last one held) is an event-based update: at
every apex the jump index advances and (z_des, E_des) take the next target, so
the stance after apex k aims at target k + 1 and every sample carries the E_des
it is regulated to (S Fig. 9–10). The controller's discrete states are
(z_des, E_des, jump); at the k-th apex their values before the event hold the
target of the jump that just ended.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np
from numba import njit

from ..models.hopper1d import energy_of, spring_force_of
from ..params import ParameterError
from .base import ControlFunctions, Controller
from .layout import Layout

VARIANTS = ("plain", "saturated", "force-margin")  # eq. (13), (20), (22)

# After the named parameters the packed array holds the number of targets,
# the targets and their energies (``tail`` onwards).
LAYOUT = Layout(
    reads=("z_b", "zd_b", "q", "qd"),
    plant_params=("m0", "m1", "m2", "K_r", "r0", "l", "g"),
    phases=("stance",),
    guards=("apex",),
    discrete=("z_des", "E_des", "jump"),
    params=("gamma_E", "variant", "beta"),
)
L = LAYOUT.slots
Y, PL = L.state, L.plant


@njit(inline="always")
def _masses(p, at):
    """(m0, m1, m2, K_r, r0, l) read through the layout."""
    return (p[at[PL.m0]], p[at[PL.m1]], p[at[PL.m2]], p[at[PL.K_r]], p[at[PL.r0]],
            p[at[PL.l]])  # fmt: skip


@njit
def law(mode, t, y, p, at):
    """Stance: eq. (13), (20)–(21) or (22) by the variant code; flight: 0."""
    if mode != at[L.phase.stance]:
        return (0.0,)
    m0, m1, m2, K_r, r0, link = _masses(p, at)
    g, q = p[at[PL.g]], y[at[Y.q]]
    E = energy_of(m0, m1, m2, K_r, r0, link, g, y[at[Y.z_b]], y[at[Y.zd_b]], q, y[at[Y.qd]])
    f = -p[at[L.param.gamma_E]] * (E - p[at[L.discrete.E_des]]) * y[at[Y.qd]]
    variant = p[at[L.param.variant]]
    if variant == 1.0:  # eq. (20)–(21)
        f = max(f, 0.0)
    elif variant == 2.0:  # eq. (22)
        weight = m2 * g
        f = max(f, -p[at[L.param.beta]] * (weight - spring_force_of(m0, m1, m2, K_r, r0, link, q)))
    return (f,)


@njit
def update(k, t, y, p, at):
    """At an apex: the next jump's target, the last one held."""
    if k == at[L.guard.apex]:
        p[at[L.discrete.jump]] += 1.0
        n = int(p[at[L.tail]])
        j = min(int(p[at[L.discrete.jump]]), n - 1)
        z0 = at[L.tail] + 1
        p[at[L.discrete.z_des]] = p[z0 + j]
        p[at[L.discrete.E_des]] = p[z0 + n + j]


class EnergyRegulator(Controller):
    name = "energy"
    title = "energy regulation"
    source = "Stivala (2023) §3.2, eq. (13)–(22)"
    input_names = ("f",)
    layout = LAYOUT
    state_units: ClassVar[dict[str, str]] = {"z_des": "m", "E_des": "J", "jump": "-"}
    # controller state -> the quantity it is the target of (S Fig. 9, 10)
    target_of: ClassVar[dict[str, str]] = {"z_des": "z_c", "E_des": "E_total"}
    functions = ControlFunctions(law, update)

    def __init__(
        self,
        gamma_E: float,
        targets: Sequence[float],
        E_targets: Sequence[float],
        variant: str | float = "saturated",
        beta: float = 0.0,
    ) -> None:
        if isinstance(variant, str):
            if variant not in VARIANTS:
                raise ParameterError(
                    f"variant must be one of {', '.join(VARIANTS)}, got {variant!r}"
                )
            code = float(VARIANTS.index(variant))
        else:
            code = float(variant)
            if code not in (0.0, 1.0, 2.0):
                raise ParameterError(f"variant code must be 0, 1 or 2 ({', '.join(VARIANTS)})")
        self.targets = np.array(targets, dtype=float).ravel()
        self.E_targets = np.array(E_targets, dtype=float).ravel()
        super().__init__(gamma_E=gamma_E, variant=code, beta=beta)

    @classmethod
    def for_plant(
        cls,
        plant,
        gamma_E: float,
        targets: Sequence[float],
        variant: str | float = "saturated",
        beta: float = 0.0,
    ) -> EnergyRegulator:
        """Apex targets z_des per jump (the last one held) with E_des from the
        plant's parameters by eq. (16)–(18)."""
        z = [float(v) for v in np.atleast_1d(np.asarray(targets, dtype=float))]
        return cls(gamma_E, z, [plant.desired_energy(v) for v in z], variant, beta)

    @property
    def variant(self) -> str:
        return VARIANTS[int(self.params["variant"])]

    def validate(self) -> None:
        if self.params["gamma_E"] < 0:
            raise ParameterError("gamma_E must be >= 0 (S eq. (13): a positive gain)")
        if not 0.0 <= self.params["beta"] < 1.0:
            raise ParameterError(f"beta must lie in [0, 1) (S eq. (22)), got {self.params['beta']}")
        n = self.targets.size
        if n == 0 or self.E_targets.size != n:
            raise ParameterError(
                f"need at least one apex target and one E_des per target; got {n} targets "
                f"and {self.E_targets.size} energies"
            )
        if not (np.all(np.isfinite(self.targets)) and np.all(np.isfinite(self.E_targets))):
            raise ParameterError("apex targets and their energies must be finite")

    def pack(self) -> np.ndarray:
        n = self.targets.size
        return np.concatenate([super().pack(), [float(n)], self.targets, self.E_targets])

    def initial_memory(self, plant_state: np.ndarray, plant: Any = None) -> dict[str, float]:
        return {"z_des": float(self.targets[0]), "E_des": float(self.E_targets[0]), "jump": 0.0}

    def describe(self) -> dict[str, Any]:
        return {
            "controller": self.name,
            "gamma_E": self.params["gamma_E"],
            "variant": self.variant,
            "beta": self.params["beta"],
            "targets": self.targets.tolist(),
            "E_targets": self.E_targets.tolist(),
        }
