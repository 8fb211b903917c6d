"""Validated, frozen parameter sets with a flat array form for compiled code."""

from __future__ import annotations

import contextlib
import contextvars
import dataclasses
import math
import os
from collections.abc import Iterator
from typing import Any, Self

# Generous upper bounds of physical parameters (SI units): far beyond any legged
# robot or animal, but below where energies and forces overflow or the run
# "falls" in the first femtosecond. Each model's Params declaration states its own.
MAX_MASS = 1e4  # kg
MAX_INERTIA = 1e4  # kg m^2
MAX_LENGTH = 100.0  # m
MAX_STIFFNESS = 1e8  # N/m (linear) or N m/rad (rotational)
MAX_DAMPING = 1e6  # N s/m (linear) or N m s/rad (rotational)
MAX_GRAVITY = 1000.0  # m/s^2
MAX_FRICTION = 10.0  # friction coefficient (rubber on dry rough ground is about 1)
MAX_SPEED = 1e3  # m/s
MAX_ENERGY = 1e9  # J
MAX_GAIN = 1e6  # a feedback gain, in its own units
MAX_RATIO = 1e3  # a transmission or gear ratio
MAX_TORQUE = 1e5  # N m, a motor torque limit
# A parameter that must be > 0 must also be at least this (SI units): below it
# no robot's mass, length, stiffness, inertia or gravity lies, and a spring
# preload m g / K_r or a stance frequency sqrt(K_r / m) overflows.
MIN_POSITIVE = 1e-6

# An exotic study (a robot on a neutron star, a spring of steel girders) lifts
# the upper bounds and MIN_POSITIVE, inside ``with unbounded():`` or for a whole process with
# HOPSIM_UNBOUNDED=1 (the CLI too). Finiteness and the lower bounds still hold.
UNBOUNDED_ENV = "HOPSIM_UNBOUNDED"
_unbounded: contextvars.ContextVar[bool] = contextvars.ContextVar("unbounded", default=False)


@contextlib.contextmanager
def unbounded() -> Iterator[None]:
    """Parameter sets made inside accept values above their ``max`` and
    positive ones below :data:`MIN_POSITIVE` (their other checks stay);
    numbers that far out may overflow energies or forces."""
    token = _unbounded.set(True)
    try:
        yield
    finally:
        _unbounded.reset(token)


def _bounds_apply() -> bool:
    return not (_unbounded.get() or os.environ.get(UNBOUNDED_ENV, "") not in ("", "0"))


class ParameterError(ValueError):
    """A parameter or initial state that the model cannot use; the message says
    what to change."""


@dataclasses.dataclass(frozen=True)
class Params:
    """Base of every model's parameter set.

    Subclasses declare float fields with ``metadata={"unit": ..., "min": ...,
    "strict": bool, "max": ..., "doc": ...}`` (see :func:`param`; upper bounds
    from the ``MAX_*`` constants); ``__post_init__`` checks every bound.
    """

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if not isinstance(value, (int, float)) or isinstance(value, bool):
                raise ParameterError(f"{f.name} must be a number, got {value!r}")
            if not math.isfinite(value):
                raise ParameterError(f"{f.name} must be finite, got {value!r}")
            lo = f.metadata.get("min")
            unit = f.metadata.get("unit", "")
            if lo is not None:
                strict = f.metadata.get("strict", True)
                bad = value <= lo if strict else value < lo
                if bad:
                    rel = ">" if strict else ">="
                    raise ParameterError(
                        f"{f.name} = {value!r} {unit} is out of range: {f.name} must be "
                        f"{rel} {lo} {unit}".rstrip()
                    )
                if lo == 0.0 and strict and value < MIN_POSITIVE and _bounds_apply():
                    raise ParameterError(
                        f"{f.name} = {value!r} {unit} is too small: {f.name} must be >= "
                        f"{MIN_POSITIVE:g} {unit} (for an exotic study: "
                        f"hopsim.params.unbounded() or {UNBOUNDED_ENV}=1)"
                    )
            hi = f.metadata.get("max")
            if hi is not None and value > hi and _bounds_apply():
                raise ParameterError(
                    f"{f.name} = {value!r} {unit} is out of range: {f.name} must be <= {hi} "
                    f"{unit} (for an exotic study: hopsim.params.unbounded() or "
                    f"{UNBOUNDED_ENV}=1)"
                )

    @classmethod
    def names(cls) -> list[str]:
        return [f.name for f in dataclasses.fields(cls)]

    def replace(self, **changes: Any) -> Self:
        """A copy with ``changes`` applied; unknown names raise and list the known."""
        unknown = sorted(set(changes) - set(self.names()))
        if unknown:
            raise ParameterError(
                f"unknown parameter(s) {', '.join(unknown)} for {type(self).__name__}; "
                f"known: {', '.join(self.names())}"
            )
        return dataclasses.replace(self, **{k: float(v) for k, v in changes.items()})

    def to_dict(self) -> dict[str, float]:
        return dataclasses.asdict(self)


def param(
    default: float,
    unit: str,
    doc: str,
    min: float | None = 0.0,
    strict: bool = True,
    max: float | None = None,
) -> Any:
    """A parameter field with its unit, meaning and allowed range."""
    return dataclasses.field(
        default=default,
        metadata={"unit": unit, "doc": doc, "min": min, "strict": strict, "max": max},
    )
