"""Random inputs for the fuzz suite (issue 13 part 5) and the rule every call obeys.

Every registered model (:data:`hopsim.models.MODELS`, so models that land later
are fuzzed too) gets random parameters and starts, each number drawn as
*plausible* (near its default), *extreme* (tiny, huge, at or past a bound) or
*non-finite*. A call into hopsim must end, within :data:`DEADLINE` CPU seconds, in
a result with a typed outcome or in a typed error (:data:`TYPED_ERRORS`); a
result holds no non-finite number. :func:`record` checks one call, counts what
it ended in (by model, entry and status or error type) and fails on anything
else, so hypothesis shrinks it to a minimal reproducer.

Profiles (environment variable ``HOPSIM_FUZZ``): ``short`` (default, in ``make
test``, a few hundred draws per model, derandomised) and ``long`` (``make
fuzz``, at least 10 000 draws per model; ``bench/fuzz.py`` writes the counts).
"""

from __future__ import annotations

import contextlib
import dataclasses
import faulthandler
import functools
import io
import json
import math
import os
import time
import traceback
from collections import Counter
from collections.abc import Callable
from typing import Any

import numpy as np
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from hopsim.hybrid.outcomes import Status
from hopsim.models import MODELS
from hopsim.params import ParameterError

PROFILE = os.environ.get("HOPSIM_FUZZ", "short")
if PROFILE not in ("short", "long"):
    raise ValueError(f"HOPSIM_FUZZ must be short or long, got {PROFILE!r}")

# draws per model and entry; the long profile sums to 10 000 per model, plus
# the ``hopsim run`` draws of the few models with a cheap scenario ("cli_run")
DRAWS = {
    "short": {"compiled": 120, "reference": 12, "map": 100, "fixed_point": 30, "cli": 30},
    "long": {"compiled": 6000, "reference": 800, "map": 2200, "fixed_point": 500, "cli": 500},
}[PROFILE] | {"cli_run": {"short": 3, "long": 150}[PROFILE]}
# bench/fuzz.py splits the long profile into rounds, each with a fraction of the draws
ROUNDS = int(os.environ.get("HOPSIM_FUZZ_ROUNDS", "1"))
DRAWS = {entry: max(n // ROUNDS, 1) for entry, n in DRAWS.items()}

# CPU seconds per call: a hang is far beyond it, a long bounded run within it
# (the default budget of 10^6 integrator steps in one phase takes the ASLIP
# about 15 s, e.g. with a torso inertia J = 1e-12 kg m²). CPU time, not wall
# time: on a machine loaded by other work a bounded call takes longer by the
# wall clock without being any nearer to a hang.
DEADLINE = 120.0
HARD_LIMIT = 900.0  # wall s: a call still running is stuck; the process exits
TYPED_ERRORS = (ParameterError,)

COUNTS: Counter[tuple[str, str, str]] = Counter()  # (model, entry, what it ended in)
FAILURES: list[dict[str, str]] = []  # first few failing draws, for the long profile's report


def draws(entry: str, name: str) -> int:
    """Draws of ``entry`` for model ``name``; a model without sections runs
    the draws of the map entries as compiled runs."""
    if entry == "compiled" and not MODELS[name]().sections():
        return sum(n for e, n in DRAWS.items() if e not in ("reference", "cli_run"))
    return DRAWS[entry]


def profile_settings(entry: str, name: str) -> settings:
    """Hypothesis settings of ``entry`` for model ``name`` in the current profile."""
    return settings(
        max_examples=draws(entry, name),
        deadline=None,  # :func:`record` applies the per-call deadline itself
        derandomize=PROFILE == "short",
        database=None,
        suppress_health_check=list(HealthCheck),
        print_blob=True,
    )


# --------------------------------------------------------------------------- numbers

EXTREMES = (0.0, -0.0, 1e-300, -1e-300, 1e-12, -1e-12, 1e6, -1e6, 1e9, -1e9, 1e300, -1e300)
NON_FINITE = (math.nan, math.inf, -math.inf)


@st.composite
def number(draw, default: float, scale: float = 1.0, bounds: tuple[float, ...] = ()) -> float:
    """A value near ``default`` (±``scale``, 8 draws in 10), an extreme one
    (including ``bounds`` and just past them) or a non-finite one."""
    kind = draw(st.integers(0, 9))
    if kind < 8:
        return default + draw(st.floats(-scale, scale, allow_nan=False))
    if kind == 8:
        edges = [b * f for b in bounds for f in (1.0, 1.0001, 0.9999)]
        return draw(st.sampled_from(EXTREMES + tuple(edges)))
    return draw(st.sampled_from(NON_FINITE))


def scale_of(value: float) -> float:
    return max(0.5 * abs(value), 0.1)


@st.composite
def parameters(draw, model_type) -> dict[str, float]:
    """Changes to some of ``model_type``'s parameters (none, 1 draw in 3)."""
    fields = dataclasses.fields(model_type.ParamsType)
    changes: dict[str, float] = {}
    if draw(st.integers(0, 2)) == 0:
        return changes
    for f in fields:
        if draw(st.integers(0, 3)) == 0:
            bounds = tuple(b for b in (f.metadata.get("min"), f.metadata.get("max")) if b)
            changes[f.name] = draw(number(f.default, scale_of(f.default), bounds))
    return changes


@st.composite
def perturbed(draw, base: np.ndarray, fraction: int = 3) -> np.ndarray:
    """``base`` with about one coordinate in ``fraction`` redrawn by :func:`number`."""
    y = np.array(base, dtype=float)
    for i in range(len(y)):
        if draw(st.integers(0, fraction - 1)) == 0:
            y[i] = draw(number(float(y[i]), scale_of(float(y[i]))))
    return y


@st.composite
def option(draw, default: float, plausible, extremes: tuple[float, ...]) -> float:
    """A run option: ``default`` (half the draws), ``plausible`` or an extreme value."""
    kind = draw(st.integers(0, 9))
    if kind < 5:
        return default
    if kind < 9:
        return draw(plausible)
    return draw(st.sampled_from(extremes + NON_FINITE))


@functools.cache
def warm(name: str) -> None:
    """Compile (or load) the kernels of model ``name`` before any call is timed:
    a cold compile on a loaded machine takes minutes and is no hang."""
    from hopsim.analysis.return_map import ReturnMap
    from hopsim.hybrid.simulate import simulate

    m = MODELS[name]()
    for backend in ("compiled", "reference"):
        simulate(m, t_end=1e-3, backend=backend)
    for section in m.sections():
        ReturnMap(m, section)


def model_or_error(model_type, changes: dict[str, float]):
    """The model with ``changes``, or the typed error its constructor raised."""
    try:
        return model_type(**changes)
    except TYPED_ERRORS as err:
        return err


# --------------------------------------------------------------------------- the rule


def finite(*arrays: Any) -> bool:
    return all(np.all(np.isfinite(np.asarray(a, dtype=float))) for a in arrays)


def check_trajectory(traj) -> str | None:
    """Why ``traj`` breaks the rule (None if it does not): a typed outcome,
    finite samples, events, final time and observables."""
    if not isinstance(traj.outcome.status, Status) or not traj.outcome.reason:
        return f"untyped outcome {traj.outcome!r}"
    if not finite(traj.t, traj.y, traj.z, traj.y_start, [traj.t_final]):
        return f"non-finite samples ({traj.outcome.status.name})"
    for e in traj.events:
        if not finite([e.t], e.y_before, e.y_after, e.z_before, e.z_after):
            return f"non-finite event {e.guard} at t = {e.t}"
    if traj.y.size:
        for name, values in traj.model.observe(traj.y, traj.mode, traj.t, traj.z).items():
            if not finite(values):
                return f"non-finite observable {name} ({traj.outcome.status.name})"
    return None


def check_map_result(r) -> str | None:
    if not isinstance(r.outcome.status, Status):
        return f"untyped outcome {r.outcome!r}"
    if not finite([r.T], r.x, r.y):
        return f"non-finite map result ({r.outcome.status.name}): x = {r.x}, T = {r.T}"
    return None


def check_fixed_point(fp) -> str | None:
    if not finite(fp.x, [fp.T]):
        return f"non-finite fixed point x = {fp.x}, T = {fp.T}"
    if fp.converged and not math.isfinite(fp.residual):
        return f"converged with residual {fp.residual}"
    return None


def record(
    model: str,
    entry: str,
    call: Callable[[], Any],
    check: Callable[[Any], str | None],
    inputs: Any = None,
) -> Any:
    """Run ``call`` once under the rule: count its ending, raise AssertionError
    on a hang, an untyped exception or a result that ``check`` rejects
    (``inputs`` are shown with the failure)."""
    t = time.process_time()
    failure = None
    # a call stuck in compiled code cannot be interrupted: past the hard limit
    # the process dumps its stack and exits (bench/fuzz.py counts it as a hang)
    faulthandler.dump_traceback_later(HARD_LIMIT, exit=True)
    try:
        result = call()
    except TYPED_ERRORS as err:
        COUNTS[model, entry, f"error:{type(err).__name__}"] += 1
        result, failure = err, None
    except Exception as err:
        COUNTS[model, entry, f"untyped:{type(err).__name__}"] += 1
        failure = "untyped exception:\n" + traceback.format_exc()
        result = err
    else:
        why = check(result)
        if why is None:
            COUNTS[model, entry, ending(result)] += 1
        else:
            COUNTS[model, entry, "non_finite" if "non-finite" in why else "bad_result"] += 1
            failure = why
    finally:
        faulthandler.cancel_dump_traceback_later()
    elapsed = time.process_time() - t
    if sum(COUNTS.values()) % 500 == 0:
        write_counts()
    if elapsed > DEADLINE:
        COUNTS[model, entry, "hang"] += 1
        failure = f"call took {elapsed:.1f} s of CPU time, beyond the deadline of {DEADLINE:g} s"
    if failure is not None:
        if len(FAILURES) < 50:
            FAILURES.append(
                {
                    "model": model,
                    "entry": entry,
                    "failure": failure[-2000:],
                    "inputs": _show(inputs),
                }
            )
        raise AssertionError(f"{model} {entry}: {failure}")
    return result


def _show(inputs: Any) -> str:
    """A readable form of a draw: models by their parameters, arrays as lists."""
    if isinstance(inputs, (tuple, list)):
        return "(" + ", ".join(_show(v) for v in inputs) + ")"
    if isinstance(inputs, np.ndarray):
        return repr(inputs.tolist())
    if hasattr(inputs, "params") and hasattr(inputs, "name"):
        return f"{type(inputs).__name__}({inputs.params!r})"
    return repr(inputs)[:2000]


def ending(result) -> str:
    """The count key of a result: its status, or the CLI's exit code."""
    if isinstance(result, int):
        return f"exit:{result}"
    if hasattr(result, "outcome"):
        return f"outcome:{result.outcome.status.name}"
    return "converged" if result.converged else "not_converged"


def run_cli(argv: list[str]) -> int:
    """``hopsim`` in process, its output swallowed; argparse's exit is its code."""
    from hopsim.cli import main

    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        try:
            code = main(argv)
        except SystemExit as stop:  # argparse refusing an argument
            code = stop.code if isinstance(stop.code, int) else 2
    if "Traceback" in out.getvalue():
        raise AssertionError(f"traceback printed by hopsim {' '.join(argv)}")
    return code


def check_exit_code(code: int) -> str | None:
    return None if code in (0, 1, 2) else f"exit code {code}"


MODEL_NAMES = sorted(MODELS)


def write_counts(complete: bool = False) -> None:
    """The counts and the first failures as JSON to ``$HOPSIM_FUZZ_COUNTS`` (if
    set); ``complete`` once every draw has run."""
    path = os.environ.get("HOPSIM_FUZZ_COUNTS")
    if not path:
        return
    rows = [
        {"model": m, "entry": e, "ending": k, "n": n} for (m, e, k), n in sorted(COUNTS.items())
    ]
    with open(path, "w") as f:
        json.dump(
            {"profile": PROFILE, "complete": complete, "counts": rows, "failures": FAILURES},
            f,
            indent=1,
        )
