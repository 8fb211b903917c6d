"""Fuzz suite (issue 13 part 5): random parameters, starts and options of every
registered model through ``simulate`` (both backends), ``ReturnMap``,
``find_fixed_point``, ``hopsim gaits find`` and ``hopsim run``. Each call ends within the
deadline in a typed outcome or a typed error, and returns no non-finite number
(the rule of :func:`fuzz_cases.record`). ``HOPSIM_FUZZ=long`` (``make fuzz``)
draws at least 10 000 times per model."""

from __future__ import annotations

import shutil
from collections.abc import Callable

import numpy as np
import pytest
from fuzz_cases import (
    MODEL_NAMES,
    TYPED_ERRORS,
    check_exit_code,
    check_fixed_point,
    check_map_result,
    check_trajectory,
    model_or_error,
    number,
    option,
    parameters,
    perturbed,
    profile_settings,
    record,
    run_cli,
    scale_of,
    warm,
    write_counts,
)
from hypothesis import given
from hypothesis import strategies as st

from hopsim import scenarios
from hopsim.analysis.fixed_points import find_fixed_point
from hopsim.analysis.return_map import ReturnMap
from hopsim.hybrid.simulate import simulate
from hopsim.models import MODELS


@pytest.fixture(scope="module", autouse=True)
def counts_file():
    """With ``HOPSIM_FUZZ_COUNTS`` set, the counts of every draw go to that file."""
    yield
    write_counts(complete=True)


T_END = st.floats(1e-3, 3.0)
DT_SAMPLE = st.sampled_from([1e-3, 1e-2, 0.0, 0.05])
TOLERANCE_EXTREMES = (0.0, -1.0, 1e-20, 1e-16, 0.5, 1.0, 10.0)


@st.composite
def run_inputs(draw, name: str, t_end=T_END):
    """(model or its typed error, start, phase, options) for ``simulate``."""
    model_type = MODELS[name]
    model = model_or_error(model_type, draw(parameters(model_type)))
    default = model_type()
    sections = default.sections()
    phases = [ph.name for ph in model_type.system.phases]
    if sections and draw(st.integers(0, 9)) < 7:  # a point of a section, lifted
        sec = sections[draw(st.sampled_from(sorted(sections)))]
        x = draw(perturbed(sec.reduce(default.state_names, default.state()), fraction=2))
        try:
            y0 = sec.lift(default.state_names, x)
        except TYPED_ERRORS as err:  # the lift refuses the point: the run's error
            y0 = err
        phase = sec.phase
    else:  # any coordinate of the default state redrawn, in any phase
        y0 = draw(perturbed(default.state()))
        phase = draw(st.sampled_from(phases)) if draw(st.integers(0, 9)) == 0 else None
    options = {
        "t_end": draw(option(1.0, t_end, (0.0, -1.0, 1e-300, 1e7, 1e12))),
        "dt_sample": draw(option(1e-3, DT_SAMPLE, (-1.0, 1e-12, 1e9))),
        "rtol": draw(option(1e-11, st.floats(1e-13, 1e-6), TOLERANCE_EXTREMES)),
        "atol": draw(option(1e-12, st.floats(1e-14, 1e-6), TOLERANCE_EXTREMES)),
    }
    return model, y0, phase, options


def _simulate(model, y0, phase, options, backend: str):
    def call():
        for given_or_error in (model, y0):
            if isinstance(given_or_error, Exception):
                raise given_or_error
        return simulate(model, y0, phase=phase, backend=backend, **options)

    return call


@pytest.mark.parametrize("name", MODEL_NAMES)
def test_fuzz_simulate_compiled(name):
    @profile_settings("compiled", name)
    @given(run_inputs(name))
    def draw(inputs):
        record(name, "compiled", _simulate(*inputs, "compiled"), check_trajectory, inputs)

    warm(name)
    draw()


@pytest.mark.parametrize("name", MODEL_NAMES)
@pytest.mark.filterwarnings("ignore:At least one element of `rtol` is too small")
def test_fuzz_simulate_reference(name):
    """The scipy reference engine, on short runs (it is slow)."""

    @profile_settings("reference", name)
    @given(run_inputs(name, t_end=st.floats(1e-3, 0.2)))
    def draw(inputs):
        model, y0, phase, options = inputs
        options["t_end"] = min(options["t_end"], 0.2) if options["t_end"] > 0 else options["t_end"]
        record(
            name, "reference", _simulate(model, y0, phase, options, "reference"), check_trajectory
        )

    warm(name)
    draw()


def _sections(name: str) -> list[str]:
    return sorted(MODELS[name]().sections())


def _section_point(model_type, section: str) -> np.ndarray:
    """A point of ``section``: the reduced default state."""
    m = model_type()
    sec = m.sections()[section]
    return sec.reduce(m.state_names, m.state())


MAP_MODELS = [n for n in MODEL_NAMES if _sections(n)]


@st.composite
def map_inputs(draw, name: str):
    model_type = MODELS[name]
    model = model_or_error(model_type, draw(parameters(model_type)))
    section = draw(st.sampled_from(_sections(name)))
    x = draw(perturbed(_section_point(model_type, section), fraction=2))
    return model, section, x


@pytest.mark.parametrize("name", MAP_MODELS)
def test_fuzz_return_map(name):
    @profile_settings("map", name)
    @given(map_inputs(name), st.booleans())
    def draw(inputs, as_batch):
        model, section, x = inputs

        def call():
            if isinstance(model, Exception):
                raise model
            rmap = ReturnMap(model, section)
            return rmap.batch(np.array([x, x]))[1] if as_batch else rmap(x)

        record(name, "map", call, check_map_result, (inputs, as_batch))

    warm(name)
    draw()


@pytest.mark.parametrize("name", MAP_MODELS)
def test_fuzz_find_fixed_point(name):
    @profile_settings("fixed_point", name)
    @given(
        map_inputs(name),
        st.integers(0, 2),
        st.one_of(st.just(1e-10), st.sampled_from([0.0, -1.0, 1e-300, 1e300, float("nan")])),
    )
    def draw(inputs, n_hold, tol):
        model, section, x = inputs

        def call():
            if isinstance(model, Exception):
                raise model
            rmap = ReturnMap(model, section)
            return find_fixed_point(rmap, x, hold=rmap.coords[:n_hold], tol=tol, max_nfev=40)

        record(name, "fixed_point", call, check_fixed_point, (inputs, n_hold, tol))

    warm(name)
    draw()


TEXT_NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.sampled_from(["pi", "-pi/2", "1e400", "abc", "", "1/0", "2**2000", "nan", "inf"]),
)


@st.composite
def cli_inputs(draw, name: str) -> list[str]:
    """``hopsim gaits find NAME`` with drawn --set, --guess, --hold, --tol."""
    model_type = MODELS[name]
    argv = ["gaits", "find", name]
    params = draw(parameters(model_type))
    if params:
        argv += ["--set", ",".join(f"{k}={v!r}" for k, v in params.items())]
    section = draw(st.sampled_from(_sections(name)))
    argv += ["--section", section]
    x = draw(perturbed(_section_point(model_type, section), fraction=2))
    coords = model_type().sections()[section].coords
    guess = [f"{c}={float(v)!r}" for c, v in zip(coords, x, strict=True)]
    if draw(st.integers(0, 4)) == 0:
        guess[0] = f"{coords[0]}={draw(TEXT_NUMBERS)}"
    argv += ["--guess", ",".join(guess)]
    if model_type.gait_families or model_type.conservative:
        argv += ["--hold", draw(st.sampled_from([*coords, "nonsense"]))]
    if draw(st.integers(0, 3)) == 0:
        argv += ["--tol", draw(TEXT_NUMBERS)]
    return argv


@pytest.mark.parametrize("name", MAP_MODELS)
def test_fuzz_cli_gaits_find(name):
    @profile_settings("cli", name)
    @given(cli_inputs(name))
    def draw(argv):
        record(name, "cli", lambda: run_cli(argv), check_exit_code, argv)

    warm(name)
    draw()


# one cheap scenario per scenario kind that runs a model forward in time
RUN_SCENARIOS = ("slip-stable", "hopper-controlled", "thumper-drop")


@st.composite
def run_settings(draw, scenario: str) -> list[str]:
    """``--set`` options for ``hopsim run SCENARIO``: a short plausible t_end,
    then drawn overrides of run options, the scenario's parameters and initial
    coordinates, or names it does not have, as plausible numbers or as text."""
    sc = scenarios.load(scenario)
    argv = ["--set", f"t_end={draw(st.floats(0.01, 0.3))!r}"]
    names = ["t_end", "dt_sample", "rtol", *sc.params, *sc.initial, "nonsense"]
    for _ in range(draw(st.integers(0, 3))):
        name = draw(st.sampled_from(names))
        default = {**sc.params, **sc.initial}.get(name, 1.0)
        value = draw(st.one_of(number(default, scale_of(default)).map(repr), TEXT_NUMBERS))
        argv += ["--set", f"{name}={value}"]
    return argv


def check_report_folder(out) -> Callable[[int], str | None]:
    """A run's exit code is 0, 1 or 2 and its report folder is all or nothing:
    complete (with summary.json) or absent, and no partial folder beside it."""

    def check(code: int) -> str | None:
        if (why := check_exit_code(code)) is not None:
            return why
        partial = sorted(p.name for p in out.parent.glob(f".{out.name}.partial-*"))
        if partial:
            return f"partial report folder left beside --out: {partial}"
        if out.exists() and not (out / "summary.json").is_file():
            return f"report folder without summary.json after exit code {code}"
        return None

    return check


@pytest.mark.parametrize("scenario", RUN_SCENARIOS)
def test_fuzz_cli_run(scenario, tmp_path):
    model = scenarios.load(scenario).model

    @profile_settings("cli_run", model)
    @given(run_settings(scenario))
    def draw(settings):
        out = tmp_path / "report"
        shutil.rmtree(out, ignore_errors=True)
        argv = ["run", scenario, "--out", str(out), "--no-figures", "--no-animation", *settings]
        record(model, "cli_run", lambda: run_cli(argv), check_report_folder(out), argv)

    warm(model)
    draw()


def test_fuzz_number_draws_every_kind():
    """The number strategy reaches plausible, extreme and non-finite values
    (a fuzz suite that cannot draw a NaN cannot fail on one)."""
    seen = set()

    @profile_settings("compiled", "slip")
    @given(number(1.0, 0.5, (10.0,)))
    def draw(v):
        seen.add("nan" if v != v else "inf" if abs(v) == float("inf") else "finite")

    draw()
    assert seen == {"nan", "inf", "finite"}
