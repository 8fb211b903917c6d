"""Every scenario run at full length: every thesis-vs-ours row gets a verdict,
and each row either reproduces the thesis or differs for a reason it names.

The rows that differ, explained, are listed here: a row that starts to
reproduce, or one that needs a new explanation, fails this test and is looked at.
"""

from __future__ import annotations

import pytest

from hopsim import scenarios
from hopsim.claims import DIFFERS, EXPLAINED, REPRODUCES
from hopsim.runs.summary import rows_of

STEPS = "steps before the fall"
EXPLAINED_ROWS = {
    "body-slip-closed-loop-1": {"residual peak |f| at the last step [N]"},  # unconverged table
    "body-slip-closed-loop-2": {"distance to the nominal gait at the last apex"},
    "body-slip-gaits": {  # Tables 15–16: asymmetric, not fully converged; Table 15 BOT α̇ copied
        "BOT rd [m/s]",
        "BOT alpha [rad]",
        "BOT alphad [rad/s]",
        "LO- zd_c [m/s]",
    },
    "pitching-slip-gaits": {"AP z_c [m]", "l_f at TD+ [kg m²/s]"},  # Table 13's copied entries
    "pitching-slip-open-loop": {STEPS},  # the start's digits
    "slip-unstable": {STEPS},
    "monopod-passive-gaits": {
        "steps before the fall, approximate gait (1.520, 0.213, -0.887)",
        "steps before the fall, numerical gait (1.530, 0.202, -0.946)",
    },
    "raibert-constant-speed": {"forward speed at the last apex [m/s]"},  # S contradicts itself
    # our SLIP-embedding orbit leaves 5 N of F^N at lift-off (P's is not printed)
    "slip-embedding-vs-rtm-pitch": {"SLIP embedding rejects δθ = −6° (1 = yes)"},
    "table-4-2": {
        "δθ = −3°: SLIP embedding rejects it (1 = yes)",  # our first touchdown pulls
        "δẋ = +0.9 m/s: SLIP embedding rejects it (1 = yes)",
        "δẋ = −1.4 m/s: the saturated RTM rejects it (1 = yes)",  # P's saturation not printed
    },
    "enlarged-basin": {
        "largest rejected δθ < 0, (4.67)–(4.68) minus (4.75)–(4.76) [deg] (> 0: the enlarged rule "
        "rejects more)"
    },
    # the stand-in Thumper orbit: goal A of its design only (hopsim.studies.thumper_orbit)
    "thumper-nominal": {
        "forward speed of the nominal orbit [m/s] (P §6.6: more than 1.2 m/s)",
        "peak |u_LA| on the nominal orbit [N m] (Fig. 6.11: never above 15 N m)",
        "largest |F^T|/F^N inside stance on the nominal orbit (P §6.6: static friction 0.7)",
        "torso pitch range over the nominal stride [rad] (P §6.6: kept small)",
    },
    "thumper-multipliers": {"largest |λ| with the outer loop (6.80)"},  # stand-in parameters
    "thumper-fast-orbit": {  # the design's samples miss the first ms; (6.81) too large
        "largest |F^T|/F^N inside stance on the orbit, every 1 ms (P §6.6: static friction 0.7)",
        "largest |λ| with the outer loop (6.80)",
        "largest fraction of (6.81) the outer loop rejects (1 = the whole)",
        "largest fraction of (6.81) rejected within both motor limits (1 = the whole)",
        "largest fraction of (6.81) rejected with the motors saturated at their limits "
        "(ours; 1 = the whole)",
    },
    "thumper-fast-recovery": {  # the stand-in orbit: cone in the first stance, pitch range
        "(6.81), saturated: smallest torque of the hard stop on the motor in flight [N m] (the "
        "flight model (5.16) holds the spring on its stop)",
        "(6.81), saturated: largest |F^T|/F^N outside the first and last 5 % of each stance "
        "(Fig. 6.15: within 0.7 except at the very start and end)",
        "(6.81), saturated: torso pitch peak to peak [deg] (Fig. 6.14: about 10°)",
        "(6.81) unsaturated: peak |u_LA| [N m] (Fig. 6.16: within 32.781 N m)",
        "largest |λ| with this outer loop (6.80)",
        "(6.81) unsaturated: largest |y| or |ẏ| of the outputs just after an event's update "
        "(zero at every phase entry)",
        "(6.81), saturated: largest |y| or |ẏ| of the outputs just after an event's update "
        "(zero at every phase entry)",
    },
    "thumper-recovery": {
        "(6.81): the outer loop runs 30 strides (1 = yes)",
        "half (6.81): largest |F^T|/F^N inside stance (Fig. 6.15: within the 0.7 cone)",
        "half (6.81): peak |u_LA| [N m] (Fig. 6.16: within 32.781 N m)",
        "half (6.81): torso pitch peak to peak [deg] (Fig. 6.14: about 10°)",
        "largest fraction of (6.81) rejected within both motor limits (1 = the whole)",
        "the same with the motors saturated at their limits (ours; 1 = the whole)",
        "the same with β fixed (ours; 1 = the whole)",
        "half (6.81): largest |F^T|/F^N outside the first and last 5 % of each stance "
        "(Fig. 6.15: within 0.7 except at the very start and end)",
    },
    # P does not print its dlqr weights, units or coordinate order (P_NOTES D3)
    "rtm-nominal": {
        f"LQR gain K on {c} in P's coordinates (φ, θ, l̇, φ̇, θ̇) (4.74)"
        for c in ("φ", "θ", "l̇", "φ̇", "θ̇")
    },
}


def with_rows() -> list[str]:
    """The scenarios that hold thesis rows (a basin scan holds none)."""
    return [name for name in scenarios.names() if scenarios.load(name).claims()]


def test_explained_rows_name_existing_scenarios():
    assert set(EXPLAINED_ROWS) <= set(with_rows())


@pytest.mark.parametrize("name", with_rows())
def test_every_row_reproduces_or_is_explained(scenario_report, name):
    summary = scenario_report(name).summary
    rows = rows_of(summary)
    assert rows
    unexplained = [r for r in rows if r["verdict"] == DIFFERS]
    assert not unexplained, unexplained
    explained = [r for r in rows if r["verdict"] == EXPLAINED]
    assert {r["quantity"] for r in explained} == EXPLAINED_ROWS.get(name, set())
    assert all(r["reason"] for r in explained)
    counts = {REPRODUCES: len(rows) - len(explained), EXPLAINED: len(explained), DIFFERS: 0}
    assert summary["verdicts"] == counts
