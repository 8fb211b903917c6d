"""What a thesis states, and whether our run reproduces it.

Every ``[[compare]]`` row of a scenario file states one claim of a thesis about
one quantity (``ours``, a :mod:`hopsim.metrics` expression). The ``claim`` says
what kind of statement it is:

``"value"`` (the default)
    ``thesis`` is the number the thesis prints. Ours reproduces it when
    |ours − thesis| ≤ ``tol`` (absolute) if the row gives one, else
    ≤ ``rtol`` · |thesis| (``rtol`` defaults to :data:`DEFAULT_RTOL`). A printed
    zero needs ``claim = "zero"`` instead.
``"upper"`` / ``"lower"``
    ``thesis`` is a bound the thesis states ("below 0.3 N m", "more than
    3 N m"): ours ≤ thesis / ours ≥ thesis.
``"zero"``, ``"settles"``, ``"small"``
    the thesis says the quantity vanishes, (for a spread over steps) that it
    settles to a constant, or that it is low / close: |ours| ≤ ``threshold``.
``"nonzero"``, ``"differs"``
    the thesis says it stays non-zero, or that two values (two fixed points)
    differ: |ours| ≥ ``threshold``.
``"grows"`` / ``"decreases"``
    the thesis says a change is positive / negative: ours ≥ ``threshold`` /
    ours ≤ −``threshold``.

The qualitative claims print no number; their ``threshold`` is ours, chosen
from the physics of the quantity and justified in the row's ``note``. A
``value`` or a bound is printed by the thesis, unless the row says
``derived = "how"`` (computed from the thesis's equations, e.g. eq. (12)).

Each judged row gets a verdict: ``reproduces``; ``differs, explained`` when
the row names the reason (``explained = "erratum: …"``, an unconverged table,
a parameter the thesis does not print) — with ``corrected``, the value the
thesis's own equations give, ours must match the corrected value for the
explanation to count; or ``differs``.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from .params import ParameterError

DEFAULT_RTOL = 0.01  # 1 %: a "value" row without its own tolerance
VALUE_CLAIMS = ("value", "upper", "lower")
QUALITATIVE_CLAIMS = ("zero", "settles", "small", "nonzero", "differs", "grows", "decreases")
CLAIMS = VALUE_CLAIMS + QUALITATIVE_CLAIMS

REPRODUCES = "reproduces"
EXPLAINED = "differs, explained"
DIFFERS = "differs"
VERDICTS = (REPRODUCES, EXPLAINED, DIFFERS)


@dataclasses.dataclass(frozen=True)
class Compare:
    """One claim of a thesis beside the metric ``ours`` that tests it."""

    quantity: str
    ours: str
    claim: str = "value"
    thesis: float | None = None
    rtol: float | None = None
    tol: float | None = None
    threshold: float | None = None
    derived: str = ""
    explained: str = ""
    corrected: float | None = None
    note: str = ""

    @classmethod
    def parse(cls, row: dict[str, Any], where: str) -> Compare:
        """A ``[[compare]]`` table; errors say which key to fix."""
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(row) - known)
        if unknown:
            raise ParameterError(f"{where}: unknown key(s) {unknown}; known: {sorted(known)}")
        for key in ("quantity", "ours"):
            if key not in row:
                raise ParameterError(f"{where}: missing key {key!r}")
        claim = str(row.get("claim", "value"))
        if claim not in CLAIMS:
            raise ParameterError(f"{where}: claim must be one of {CLAIMS}, got {claim!r}")
        numbers = {}
        for key in ("thesis", "rtol", "tol", "threshold", "corrected"):
            if key in row:
                try:
                    numbers[key] = float(row[key])
                except (TypeError, ValueError):
                    raise ParameterError(f"{where}: {key} must be a number") from None
        c = cls(
            quantity=str(row["quantity"]),
            ours=str(row["ours"]),
            claim=claim,
            derived=str(row.get("derived", "")),
            explained=str(row.get("explained", "")),
            note=str(row.get("note", "")),
            **numbers,
        )
        c._check(where)
        return c

    def _check(self, where: str) -> None:
        if self.claim in VALUE_CLAIMS:
            if self.thesis is None:
                raise ParameterError(f"{where}: a {self.claim!r} claim needs a thesis number")
            if self.threshold is not None:
                raise ParameterError(f"{where}: threshold is for qualitative claims; use tol")
            if self.claim == "value" and self.thesis == 0.0:
                raise ParameterError(
                    f"{where}: a thesis value of 0 cannot be judged relatively; "
                    "write claim = 'zero' with a threshold"
                )
        else:
            if self.thesis is not None or self.derived:
                raise ParameterError(
                    f"{where}: a {self.claim!r} claim states no number; drop thesis/derived"
                )
            if self.threshold is None or not self.threshold > 0.0:
                raise ParameterError(f"{where}: a {self.claim!r} claim needs a threshold > 0")
        if self.claim != "value" and (self.rtol is not None or self.tol is not None):
            raise ParameterError(f"{where}: rtol/tol apply to claim = 'value' only")
        for key in ("rtol", "tol"):
            v = getattr(self, key)
            if v is not None and not v > 0.0:
                raise ParameterError(f"{where}: {key} must be > 0")
        if self.corrected is not None and not self.explained:
            raise ParameterError(f"{where}: a corrected value needs explained = 'the reason'")

    @property
    def thesis_kind(self) -> str:
        """ "printed", "derived" or "claim" (qualitative: no number)."""
        if self.claim in QUALITATIVE_CLAIMS:
            return "claim"
        return "derived" if self.derived else "printed"

    def tolerance(self) -> str:
        """The test the row applies, in words."""
        if self.claim == "value":
            return f"abs {self.tol:g}" if self.tol is not None else f"rel {self._rtol:.3g}"
        return _TESTS[self.claim][1].format(thesis=self.thesis, threshold=self.threshold)

    @property
    def _rtol(self) -> float:
        return DEFAULT_RTOL if self.rtol is None else self.rtol

    def _close(self, ours: float, target: float) -> bool:
        if self.tol is not None:
            return abs(ours - target) <= self.tol
        return abs(ours - target) <= self._rtol * abs(target)

    def holds(self, ours: float) -> bool:
        """Whether ``ours`` reproduces the claim."""
        if self.claim == "value":
            return self._close(ours, self.thesis)
        return _TESTS[self.claim][0](ours, self.thesis, self.threshold)

    def judge(self, value: float | None) -> dict[str, Any]:
        """The report row: the claim, ours, the differences and the verdict."""
        ours = None if value is None or not math.isfinite(value) else float(value)
        row: dict[str, Any] = {
            "quantity": self.quantity,
            "claim": self.claim,
            "thesis": self.thesis,
            "thesis_kind": self.thesis_kind,
            "tolerance": self.tolerance(),
            "ours": ours,
            "abs_diff": None,
            "rel_diff": None,
        }
        if self.derived:
            row["derived"] = self.derived
        if self.corrected is not None:
            row["corrected"] = self.corrected
        if ours is not None and self.claim in VALUE_CLAIMS:
            row["abs_diff"] = abs(ours - self.thesis)
            row["rel_diff"] = row["abs_diff"] / abs(self.thesis) if self.thesis else None
        if ours is None:
            verdict, reason = DIFFERS, "no value: the run has no such event (too short?)"
        elif self.holds(ours):
            verdict, reason = REPRODUCES, ""
        elif self.explained and (self.corrected is None or self._close(ours, self.corrected)):
            verdict, reason = EXPLAINED, self.explained
        elif self.explained:
            verdict = DIFFERS
            reason = f"{self.explained}; but ours is not the corrected {self.corrected:g} either"
        else:
            verdict, reason = DIFFERS, ""
        row.update(verdict=verdict, reason=reason, note=self.note)
        return row


# claim → (test of ours given the thesis bound and the threshold, the test in words)
_TESTS = {
    "upper": (lambda ours, bound, _: ours <= bound, "≤ {thesis:g}"),
    "lower": (lambda ours, bound, _: ours >= bound, "≥ {thesis:g}"),
    "zero": (lambda ours, _, h: abs(ours) <= h, "|ours| ≤ {threshold:g}"),
    "settles": (lambda ours, _, h: abs(ours) <= h, "|ours| ≤ {threshold:g}"),
    "small": (lambda ours, _, h: abs(ours) <= h, "|ours| ≤ {threshold:g}"),
    "nonzero": (lambda ours, _, h: abs(ours) >= h, "|ours| ≥ {threshold:g}"),
    "differs": (lambda ours, _, h: abs(ours) >= h, "|ours| ≥ {threshold:g}"),
    "grows": (lambda ours, _, h: ours >= h, "ours ≥ {threshold:g}"),
    "decreases": (lambda ours, _, h: ours <= -h, "ours ≤ −{threshold:g}"),
}


def count_verdicts(rows: list[dict[str, Any]]) -> dict[str, int]:
    """How many rows have each verdict."""
    return {v: sum(r["verdict"] == v for r in rows) for v in VERDICTS}
