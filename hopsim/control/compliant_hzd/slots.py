"""The compliant HZD controller's layout (:class:`~hopsim.control.layout.Layout`):
what it reads of Thumper and what it owns, by name, Poulakakis (2009) §6.2–6.5.

Parameters (constants of one design, the nominal orbit's): the free Bézier
coefficients of the stance constraints (6.4), (6.7) after the C² ties
(6.9)–(6.10) — α_s,(2,1), α_s,(3,1) on the torso, ᾱ_s,(−1,2) (the motor's
held position in compression) and α_s,(3,2) on the motor — and β_s,Tor,
β_s,mLS; the nominal θ̄^min, θ̄_mLS^min of the correction polynomial (6.54);
``set_range`` = 0.7 (θ̄^max − θ̄^min) of (6.71)–(6.72); the flight
coefficients α_f,(2…5,1), β_f (6.16), α_f,(2…6,2) and ℓ^max (6.17); the
gains K_P, K_V, ε of (6.29) (scalars, the same for both outputs);
``saturate`` (0: P's law; 1: the motors saturated at the plant's limits
u_LA_max, u_LS_max, :func:`.outputs.saturated`, our extension).

Discrete states (written only at events, :mod:`.updates`): the phase index κ
of (6.19) (0 sc, 1 si, 2 sd, 3 f), θ_Tor^min (6.59), β_s,set (6.72),
α_s,(0,1), α_s,(1,1) (6.60), the correction coefficients α_corr,0…4 (6.61)
and the angle θ where the correction ends (6.63), θ_mLS^min (6.66),
x_cm^f+ (6.15) and α_f,(0,1), α_f,(1,1), α_f,(0,2), α_f,(1,2) (6.69)–(6.70).

The outer loop Γ^β (6.73): the parameters β_s,Tor, β_s,mLS and β_f above are
the nominal β̄_LQR; the values in force, β_LQR, are discrete states written at
touchdown, β_LQR = β̄_LQR − K (x − x̄) on the touchdown section's point x
(:data:`OUTER_COORDS`, TD⁺ where P takes x_f⁻ just before the impact: the
same orbit, our section), with the gain K (3 × 7, row by row) and x̄ as
parameters (zero by default: β fixed).
"""

from __future__ import annotations

from ..layout import Layout

M_ORDER = 6  # P (6.5): every Bézier polynomial of the controller has order 6
COORDS = ("q_LA", "q_LS", "q_mLS", "q_Tor", "x_cm", "y_cm")
RATES = tuple(c + "d" for c in COORDS)
FLIGHT_TOE = ("alpha_f21", "alpha_f31", "alpha_f41", "alpha_f51")
FLIGHT_SHAPE = ("alpha_f22", "alpha_f32", "alpha_f42", "alpha_f52", "alpha_f62")
CORRECTION = ("corr0", "corr1", "corr2", "corr3", "corr4")
SC, SI, SD, F = range(4)  # P (6.19)
OUTER_COORDS = ("q_LA", "q_LS", "q_Tor", "q_LAd", "q_LSd", "q_mLSd", "q_Tord")  # TD⁺
OUTER_ANGLES = ("q_LA", "q_Tor")  # compared to the nearest whole turn, as the section does
OUTER_INPUTS = ("beta_Tor", "beta_mLS", "beta_f")  # β_LQR of (6.73), nominal values
OUTER_GAIN = tuple(f"K_{b}_{c}" for b in OUTER_INPUTS for c in OUTER_COORDS)
OUTER_X_BAR = tuple(f"x_bar_{c}" for c in OUTER_COORDS)
OUTER_BETA = tuple(f"{b}_lqr" for b in OUTER_INPUTS)  # the values in force (discrete)

LAYOUT = Layout(
    reads=(*COORDS, *RATES),
    plant_params=("u_LA_max", "u_LS_max"),
    phases=("flight", "stance"),
    guards=("touchdown", "stopper", "unloaded", "max_compression", "injection_end"),
    params=(
        "alpha_Tor2",
        "alpha_Tor3",
        "beta_Tor",
        "alpha_mLS_hold",
        "alpha_mLS3",
        "beta_mLS",
        "theta_min_bar",
        "theta_mLS_min_bar",
        "set_range",
        *FLIGHT_TOE,
        "beta_f",
        *FLIGHT_SHAPE,
        "l_max",
        "K_P",
        "K_V",
        "eps",
        "saturate",
        *OUTER_GAIN,
        *OUTER_X_BAR,
    ),
    discrete=(
        "kappa",
        "theta_Tor_min",
        "beta_set",
        "alpha_Tor0",
        "alpha_Tor1",
        *CORRECTION,
        "theta_corr_end",
        "theta_mLS_min",
        "x_cm_f",
        "alpha_f01",
        "alpha_f11",
        "alpha_f02",
        "alpha_f12",
        *OUTER_BETA,
    ),
)
L = LAYOUT.slots
S, Q, Z, G, PH, PL = L.state, L.param, L.discrete, L.guard, L.phase, L.plant
# the outer loop's slots, consecutive in the layout (indices into ``at``)
GAIN0, X_BAR0, BETA0 = (getattr(Q, OUTER_GAIN[0]), getattr(Q, OUTER_X_BAR[0]),
                        getattr(Z, OUTER_BETA[0]))  # fmt: skip
BETA_BAR = tuple(getattr(Q, b) for b in OUTER_INPUTS)
assert [getattr(Q, n) for n in OUTER_GAIN] == list(range(GAIN0, GAIN0 + len(OUTER_GAIN)))
assert [getattr(Q, n) for n in OUTER_X_BAR] == list(range(X_BAR0, X_BAR0 + len(OUTER_X_BAR)))
assert [getattr(Z, n) for n in OUTER_BETA] == list(range(BETA0, BETA0 + len(OUTER_BETA)))
