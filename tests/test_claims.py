"""Thesis-vs-ours rows (hopsim.claims): every claim kind judged, misuse refused,
and every number in the thesis column of a scenario file printed in a seed."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from hopsim import scenarios
from hopsim.claims import DIFFERS, EXPLAINED, REPRODUCES, Compare
from hopsim.params import ParameterError

SEEDS = Path(__file__).resolve().parents[2] / "shared" / "seeds"
WORDS = [
    "zero",
    "one",
    "two",
    "three",
    "four",
    "five",
    "six",
    "seven",
    "eight",
    "nine",
    "ten",
    "eleven",
    "twelve",
]


def row(**kw) -> Compare:
    return Compare.parse({"quantity": "q", "ours": "steps", **kw}, "test")


@pytest.mark.parametrize(
    "kw, value, verdict",
    [
        ({"thesis": 2.0}, 2.019, REPRODUCES),  # default: 1 % relative
        ({"thesis": 2.0}, 2.021, DIFFERS),
        ({"thesis": 1.11, "tol": 0.01}, 1.1199, REPRODUCES),
        ({"thesis": 1.11, "tol": 0.01}, 1.1201, DIFFERS),
        ({"thesis": 3.0, "rtol": 1e-4}, 3.0004, DIFFERS),
        ({"thesis": 0.3, "claim": "upper"}, 0.29, REPRODUCES),
        ({"thesis": 0.3, "claim": "upper"}, 0.31, DIFFERS),
        ({"thesis": 3.0, "claim": "lower"}, 3.5, REPRODUCES),
        ({"claim": "zero", "threshold": 1e-6}, -5e-7, REPRODUCES),
        ({"claim": "settles", "threshold": 1e-6}, 2e-6, DIFFERS),
        ({"claim": "nonzero", "threshold": 0.1}, -0.2, REPRODUCES),
        ({"claim": "differs", "threshold": 0.1}, 0.05, DIFFERS),
        ({"claim": "grows", "threshold": 0.01}, 0.02, REPRODUCES),
        ({"claim": "grows", "threshold": 0.01}, -0.02, DIFFERS),
        ({"claim": "decreases", "threshold": 0.01}, -0.02, REPRODUCES),
        ({"claim": "decreases", "threshold": 0.01}, 0.005, DIFFERS),
        ({"claim": "nonzero", "threshold": 0.1, "explained": "erratum"}, 0.0, EXPLAINED),
        ({"thesis": 0.2003, "corrected": 0.1917, "explained": "copied"}, 0.1918, EXPLAINED),
        ({"thesis": 0.2003, "corrected": 0.1917, "explained": "copied"}, 0.25, DIFFERS),
        ({"thesis": 2.0}, None, DIFFERS),
        ({"thesis": 2.0}, float("nan"), DIFFERS),
    ],
)
def test_verdicts(kw, value, verdict):
    judged = row(**kw).judge(value)
    assert judged["verdict"] == verdict, judged
    if verdict == EXPLAINED:
        assert judged["reason"]


def test_row_reports_claim_and_tolerance():
    r = row(thesis=0.049050, derived="m2 g 0.10 m, eq. (12)").judge(0.049)
    assert r["thesis_kind"] == "derived" and r["tolerance"] == "rel 0.01"
    assert r["rel_diff"] == pytest.approx(0.05 / 49.05)
    q = row(claim="nonzero", threshold=1e-3).judge(0.5)
    assert q["thesis"] is None and q["thesis_kind"] == "claim" and q["abs_diff"] is None
    assert q["tolerance"] == "|ours| ≥ 0.001"


@pytest.mark.parametrize(
    "kw, message",
    [
        ({"thesis": 0.0}, "claim = 'zero'"),
        ({"claim": "zero"}, "threshold > 0"),
        ({"claim": "zero", "threshold": 0.0}, "threshold > 0"),
        ({"claim": "nonzero", "threshold": 1.0, "thesis": 0.0}, "states no number"),
        ({"claim": "upper"}, "needs a thesis number"),
        ({"claim": "upper", "thesis": 1.0, "rtol": 0.1}, "claim = 'value' only"),
        ({"thesis": 1.0, "threshold": 1.0}, "use tol"),
        ({"thesis": 1.0, "corrected": 2.0}, "needs explained"),
        ({"thesis": 1.0, "claim": "about"}, "claim must be one of"),
        ({"thesis": 1.0, "bound": "upper"}, "unknown key"),
        ({"thesis": "x"}, "thesis must be a number"),
        ({"thesis": 1.0, "tol": -1.0}, "tol must be > 0"),
    ],
)
def test_misuse_says_what_to_fix(kw, message):
    with pytest.raises(ParameterError, match=re.escape(message)):
        row(**kw)


def _scenario_rows() -> list[tuple[str, Compare]]:
    """Every thesis row of every scenario file (gaits and variants too)."""
    return [(name, c) for name in scenarios.names() for c in scenarios.load(name).claims()]


def _printed(value: float, text: str) -> bool:
    """Whether ``value`` occurs in ``text`` as a number (trailing zeros allowed,
    '-' or '−' for a negative sign) or, for a small count, as a word."""
    digits = f"{abs(value):.10f}".rstrip("0").rstrip(".")
    sign = "[-−]" if value < 0 else ""
    if re.search(rf"(?<![\d.\-−]){sign}{re.escape(digits)}0*(?![\d])", text):
        return True
    return value == int(value) and 0 < value < len(WORDS) and WORDS[int(value)] in text


def test_printed_matcher():
    text = "α = -0.0023 rad/s, peaks of 30 Nm, 0.30 m, ten steps, 13.1966"
    assert _printed(-0.0023, text) and _printed(0.3, text) and _printed(10, text)
    assert not _printed(0.0023, text) and not _printed(-30, text) and not _printed(3.1966, text)
    assert not _printed(13.19, text)


@pytest.mark.skipif(not SEEDS.is_dir(), reason="the theses (shared/seeds) are not beside the repo")
def test_every_thesis_number_is_printed_in_a_seed():
    """Issue 15: a number in the thesis column is one the thesis prints, or the
    row says how it was derived; qualitative claims carry no number."""
    text = "\n".join(p.read_text() for p in sorted(SEEDS.glob("*.txt")))
    rows = _scenario_rows()
    assert len(rows) > 150
    missing = [
        (name, c.quantity, c.thesis)
        for name, c in rows
        if c.thesis is not None and not c.derived and not _printed(c.thesis, text)
    ]
    assert not missing, missing
