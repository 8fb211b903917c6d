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
        "δẋ = +0.9 m/s: SLIP embedding rejects it (1 = yes)",
        "δẋ = −1.4 m/s: the saturated RTM rejects it (1 = yes)",  # P's saturation not printed
    },
    "enlarged-basin": {
        "largest rejected δθ < 0, (4.67)–(4.68) minus (4.75)–(4.76) [deg] (> 0: the enlarged rule "
        "rejects more)"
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
