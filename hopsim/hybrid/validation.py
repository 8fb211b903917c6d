"""Checks at the public boundary: states, times, sampling and tolerances.

Every entry point (:func:`~hopsim.hybrid.simulate.simulate`, return maps,
fixed-point searches) calls these once, before any compiled code runs, so a
non-finite or absurd number ends in a :class:`~hopsim.params.ParameterError`
that names the value and what to change, never in a hang or a NaN trajectory.

The bounds are generous on purpose (SI units throughout): they reject values
no legged-running study uses, not unusual ones.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..params import ParameterError

STATE_BOUND = 1e6  # largest |coordinate| of a start (m, m/s, rad, rad/s)
TIME_BOUND = 1e9  # largest |t0| and t_end − t0 in s (about 30 years)
RTOL_RANGE = (1e-16, 1.0)  # rtol must lie in [lo, hi)
ATOL_MAX = 1.0  # atol must lie in (0, ATOL_MAX]


def check_state(y: np.ndarray, names: Sequence[str], what: str = "initial state") -> None:
    """Every coordinate of ``y`` (named by ``names``) finite and within
    ±:data:`STATE_BOUND`."""
    y = np.asarray(y, dtype=float)
    if y.shape != (len(names),):
        raise ParameterError(
            f"{what} must have the {len(names)} coordinates {tuple(names)}, got shape {y.shape}"
        )
    bad = [
        f"{name} = {float(v)!r}"
        for name, v in zip(names, y, strict=True)
        if not (math.isfinite(v) and abs(v) <= STATE_BOUND)
    ]
    if bad:
        raise ParameterError(
            f"{what} has {', '.join(bad)}; every coordinate must be finite and within "
            f"±{STATE_BOUND:g} (SI units): give plausible values"
        )


def check_times(t0: float, t_end: float) -> None:
    """A finite start ``t0`` and a finite ``t_end`` after it, within :data:`TIME_BOUND`."""
    if not (math.isfinite(t0) and abs(t0) <= TIME_BOUND):
        raise ParameterError(f"t0 = {t0!r} s: give a finite start time within ±{TIME_BOUND:g} s")
    if not math.isfinite(t_end):
        raise ParameterError(
            f"t_end = {t_end!r} s: give a finite final time (to run until an event, "
            "use stop_at with a finite t_end as a limit)"
        )
    if not t_end > t0:
        raise ParameterError(f"t_end = {t_end!r} s must be greater than t0 = {t0!r} s")
    if t_end - t0 > TIME_BOUND:
        raise ParameterError(
            f"t_end − t0 = {t_end - t0:g} s is beyond {TIME_BOUND:g} s: give a shorter run"
        )


def check_dt_sample(dt_sample: float) -> None:
    """A finite sample spacing ``>= 0`` (0: events only)."""
    if not (math.isfinite(dt_sample) and dt_sample >= 0.0):
        raise ParameterError(
            f"dt_sample = {dt_sample!r} s: give a finite spacing > 0, or 0 for events only"
        )


def check_tolerances(rtol: float, atol: float) -> None:
    """Integrator tolerances in their meaningful ranges (:data:`RTOL_RANGE`, :data:`ATOL_MAX`)."""
    lo, hi = RTOL_RANGE
    if not (math.isfinite(rtol) and lo <= rtol < hi):
        raise ParameterError(f"rtol = {rtol!r}: give a relative tolerance in [{lo:g}, {hi:g})")
    if not (math.isfinite(atol) and 0.0 < atol <= ATOL_MAX):
        raise ParameterError(f"atol = {atol!r}: give an absolute tolerance in (0, {ATOL_MAX:g}]")


def check_positive(name: str, value: float) -> None:
    """A finite ``value > 0`` for the option ``name`` (e.g. a convergence tolerance)."""
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise ParameterError(f"{name} = {value!r}: give a finite number > 0")


MAX_SAMPLES = 2_000_000  # default sample budget of a run (2000 s at dt_sample = 1 ms)


def check_sample_budget(t0: float, t_end: float, dt_sample: float, max_samples: int) -> None:
    """Refuse up front a run whose uniform samples would exceed ``max_samples``."""
    if max_samples < 1:
        raise ParameterError(f"max_samples = {max_samples!r}: give a budget >= 1")
    if dt_sample > 0.0 and (t_end - t0) / dt_sample > max_samples:
        raise ParameterError(
            f"t_end − t0 = {t_end - t0:g} s at dt_sample = {dt_sample:g} s would store "
            f"{(t_end - t0) / dt_sample:.3g} samples, beyond max_samples = {max_samples}: "
            "raise dt_sample, lower t_end, use dt_sample = 0 (events only) or raise max_samples"
        )
