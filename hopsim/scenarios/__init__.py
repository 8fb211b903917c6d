"""The theses' experiments, runnable by name.

A scenario is a TOML file beside this module: its ``kind`` (one of
:data:`hopsim.runs.KINDS`, which check the kind's own tables here and run it),
the model and its parameters, the
initial state, run options, the outcome the thesis reports, and ``[[compare]]``
rows that put each claim of the thesis — a printed number, a bound or a
qualitative statement — beside ours and judge it (:mod:`hopsim.claims` for the
row's keys and verdicts, :mod:`hopsim.metrics` for the ``ours`` expressions).

A scenario of ``kind = "control"`` finds the nominal passive ``[gait]`` first,
takes its energy and angular momentum as set points of the ``[controller]``
(``type`` and gains) and runs the closed loop from the gait's apex plus the
``[disturbance]`` (added to the named coordinates). Without a ``[gait]`` the
``[controller]`` table alone sets it up (its ``for_plant``, e.g. the hopper's
apex-height targets) and the run starts from ``[initial]``.

A ``[start]`` table instead of ``[initial]`` builds the initial state with one
of the model's named starts (``method`` plus its arguments, e.g. the monopod's
``approximate_passive_gait`` with ``xd_c`` and ``alpha``, S eq. (69)–(78)),
computed when the scenario runs: loading only checks the arguments against
the method's signature, so that reading every scenario stays cheap.

``kind = "family"`` continues a gait into its family (``[family]``: start,
along, max_points, box) and ``kind = "basin"`` iterates the apex map over a grid
of starts (``[basin]``: alphas, xd, z, strides), S Fig. 17. ``kind =
"passive-gaits"`` computes the monopod's passive gaits over speed, S Fig. 60–62
(``[passive-gaits]``, see :class:`hopsim.studies.monopod_passive_gaits.Options`).
``kind = "event-lqr"`` stabilises a gait by an event-based LQR
(``[event-lqr]``, see :mod:`hopsim.runs.event_lqr`).

A scenario of ``kind = "gaits"`` instead lists ``[[gait]]`` searches on a
Poincaré ``section``: a guess, the coordinates to hold, the stability the thesis
reports and ``[[gait.compare]]`` rows (metrics read on one stride of the gait,
plus ``gait:NAME`` for a reduced coordinate and ``max_multiplier`` for max |λ|
without the trivial multiplier).
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
import tomllib
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..claims import Compare
from ..params import ParameterError

if TYPE_CHECKING:
    import numpy as np

    from ..models.base import Model
    from ..runs.kind import Kind

RUN_OPTIONS = {
    "t_end": float,
    "dt_sample": float,
    "max_events": int,
    "max_samples": int,
    "rtol": float,
    "atol": float,
    "disable": tuple,
}
DEFAULT_RUN = {"t_end": 10.0, "dt_sample": 1e-3}
STATUSES = {"completed", "fell", "no_touchdown", "chattering", "contact_lost", "any"}


@dataclasses.dataclass(frozen=True)
class GaitSpec:
    label: str
    guess: dict[str, float]
    hold: tuple[str, ...]
    expect_stable: bool | None
    compare: tuple[Compare, ...]


@dataclasses.dataclass(frozen=True)
class Scenario:
    name: str
    title: str
    source: str
    model: str
    description: str
    params: dict[str, float]
    initial: dict[str, float]
    phase: str
    run: dict[str, float]
    expect_status: str
    compare: tuple[Compare, ...]
    kind: str = "simulate"
    section: str = "apex"
    gaits: tuple[GaitSpec, ...] = ()
    controller: dict[str, Any] = dataclasses.field(default_factory=dict)
    disturbance: dict[str, float] = dataclasses.field(default_factory=dict)
    options: dict[str, Any] = dataclasses.field(default_factory=dict)  # [family] / [basin]
    start: dict[str, Any] = dataclasses.field(default_factory=dict)  # [start]: method, args
    # kind = "comparison": (label, control scenario) per [[variant]]
    variants: tuple[tuple[str, Scenario], ...] = ()

    def claims(self) -> tuple[Compare, ...]:
        """Every thesis row: the scenario's own, its gaits' and its variants'."""
        nested = [*self.gaits, *(v for _, v in self.variants)]
        return (*self.compare, *(c for g in nested for c in g.compare))

    def build_model(self) -> Model:
        return _model_class(self.model)(**self.params)

    def initial_state(self, model: Model) -> np.ndarray:
        """The plant's initial state: ``[start]`` (a named start of the model,
        computed now: it may search a gait) or ``[initial]``."""
        if not self.start:
            return model.state(**self.initial)
        import numpy as np  # not at module level: ``hopsim list`` reads scenarios without it

        method, args = self._start_call(model)
        return np.asarray(method(**args), dtype=float)

    def check_initial(self, model: Model) -> None:
        """Raise on unknown names or values in ``[initial]`` or ``[start]``
        without computing a start (loading a scenario stays cheap)."""
        if self.start:
            self._start_call(model)
        else:
            model.state(**self.initial)

    def _start_call(self, model: Model) -> tuple[Callable[..., Any], dict[str, Any]]:
        """The ``[start]`` method of ``model`` (its own or a study's,
        :mod:`hopsim.studies.starts`) and its arguments, checked against the
        method's signature."""
        name = self.start["method"]
        if name in model.starts:
            method = getattr(model, name)
        else:
            method = functools.partial(_study_starts()[model.name, name][0], model)
        args = {k: v for k, v in self.start.items() if k != "method"}
        signature = inspect.signature(method)
        try:
            signature.bind(**args)
        except TypeError as err:
            raise ParameterError(
                f"{self.name}: [start] {self.start['method']} given "
                f"{', '.join(args) or 'nothing'}: {err}; it takes {', '.join(signature.parameters)}"
            ) from None
        return method, args

    def with_settings(self, settings: dict[str, str]) -> Scenario:
        """Apply ``--set name=value`` overrides to parameters, initial state, run
        options or controller gains; an unknown name raises and lists the known.
        A comparison passes each name to the variants that know it."""
        if self.variants:
            return self._with_variant_settings(settings)
        cls = _model_class(self.model)
        params, initial, run = dict(self.params), dict(self.initial), dict(self.run)
        controller, start = dict(self.controller), dict(self.start)
        state_names = cls.system.state_names
        settable_run = [k for k in RUN_OPTIONS if k != "disable"]
        gains = []
        if controller:
            from ..control import CONTROLLERS

            gains = list(CONTROLLERS[controller["type"]].param_names)
        for name, text in settings.items():
            try:
                value = float(text)
            except ValueError:
                raise ParameterError(f"--set {name}={text}: value must be a number") from None
            if name in cls.ParamsType.names():
                params[name] = value
            elif name in start and name != "method":
                start[name] = value
            elif name in state_names and not start:
                initial[name] = value
            elif name in settable_run:
                run[name] = RUN_OPTIONS[name](value)
            elif name in gains:
                controller[name] = value
            else:
                coords = [k for k in start if k != "method"] if start else list(state_names)
                known = ", ".join([*cls.ParamsType.names(), *coords, *settable_run, *gains])
                raise ParameterError(
                    f"--set: unknown name {name!r} for {self.name}; known: {known}"
                )
        return dataclasses.replace(
            self, params=params, initial=initial, run=run, controller=controller, start=start
        )

    def _with_variant_settings(self, settings: dict[str, str]) -> Scenario:
        variants = dict(self.variants)
        for name, text in settings.items():
            errors = []
            for label, variant in variants.items():
                try:
                    variants[label] = variant.with_settings({name: text})
                except ParameterError as err:
                    errors.append(err)
            if len(errors) == len(variants):  # a bad value before "unknown name"
                raise min(errors, key=lambda e: "unknown name" in str(e))
        return dataclasses.replace(self, variants=tuple(variants.items()))


def _model_class(name: str) -> type[Model]:
    """The model class ``name``, imported here: reading the scenario files
    (``hopsim list``) needs no model, numba or scipy."""
    from ..models import get_model

    return get_model(name)


def _kinds() -> dict[str, Kind]:
    """The scenario kinds (:data:`hopsim.runs.KINDS`), imported here: they load
    the analysis, and reading the scenario files (``hopsim list``) needs none."""
    from ..runs import KINDS

    return KINDS


def _study_starts() -> dict[tuple[str, str], tuple[Callable[..., np.ndarray], str]]:
    """The starts studies compute, imported here: they load the analysis."""
    from ..studies.starts import STARTS

    return STARTS


def _path(name: str) -> Path:
    return Path(str(resources.files(__package__) / f"{name}.toml"))


def names() -> list[str]:
    folder = Path(str(resources.files(__package__)))
    return sorted(p.stem for p in folder.glob("*.toml"))


def heading(name: str) -> tuple[str, str]:
    """The title and the source of scenario ``name``, read from its file
    without checking or building anything."""
    data = tomllib.loads(_path(name).read_text())
    return str(data.get("title", data.get("name", name))), str(data.get("source", ""))


def load(name: str) -> Scenario:
    """The scenario ``name``; an unknown name raises and lists the known ones."""
    if name not in names():
        raise ParameterError(f"unknown scenario {name!r}; known: {', '.join(names())}")
    return parse(tomllib.loads(_path(name).read_text()), source=f"{name}.toml")


def _compare_rows(rows: list[dict[str, Any]], where: str) -> tuple[Compare, ...]:
    """The ``[[compare]]`` rows: claims of the thesis (:mod:`hopsim.claims`)."""
    return tuple(
        Compare.parse(row, f"{where}: [[compare]] row {i + 1}") for i, row in enumerate(rows)
    )


MERGED_TABLES = ("params", "run", "controller")  # a variant's entries update the base's


def _variants(data: dict[str, Any], source: str) -> tuple[tuple[str, Scenario], ...]:
    """The control scenarios of a ``kind = "comparison"``: each ``[[variant]]``
    starts from the base tables and updates ``params``, ``run`` and
    ``controller`` (a different controller ``type`` replaces the table) and
    replaces ``start``, ``initial``, ``expect`` and its own ``compare`` rows."""
    rows = data.get("variant", [])
    if len(rows) < 2:
        raise ParameterError(f"{source}: a comparison needs at least two [[variant]] tables")
    base = {k: v for k, v in data.items() if k not in ("variant", "compare", "comparison")}
    out, labels = [], set()
    for i, row in enumerate(rows):
        where = f"{source}: [[variant]] {i + 1}"
        label = str(row.get("label", ""))
        if not label or label in labels:
            raise ParameterError(f"{where}: needs a label of its own")
        labels.add(label)
        merged = {**base, "kind": "control", "name": f"{data.get('name', '')}/{label}"}
        for key, value in row.items():
            if key == "label":
                continue
            base_type = base.get("controller", {}).get("type")
            if key == "controller" and value.get("type", base_type) != base_type:
                merged[key] = dict(value)  # another controller: its own table
            elif key in MERGED_TABLES and isinstance(value, dict):
                merged[key] = {**base.get(key, {}), **value}
            else:
                merged[key] = value
        if "start" in row:
            merged.pop("initial", None)
        if "initial" in row:
            merged.pop("start", None)
        out.append((label, parse(merged, source=where)))
    return tuple(out)


def parse(data: dict[str, Any], source: str = "scenario") -> Scenario:
    """Validate a scenario table; errors say which key to fix."""

    def need(key: str, kind: type) -> Any:
        if key not in data:
            raise ParameterError(f"{source}: missing key {key!r}")
        if not isinstance(data[key], kind):
            raise ParameterError(f"{source}: {key!r} must be a {kind.__name__}")
        return data[key]

    name = need("name", str)
    model = need("model", str)
    cls = _model_class(model)
    params = dict(data.get("params", {}))
    initial = dict(data.get("initial", {}))
    phase = str(initial.pop("phase", cls.initial_phase))
    run = {**DEFAULT_RUN, **data.get("run", {})}
    if "disable" in run:
        guards = [g.name for g in cls.system.guards]
        bad = sorted(set(run["disable"]) - set(guards))
        if bad:
            raise ParameterError(
                f"{source}: [run] disable names unknown guards {bad}; known: {guards}"
            )
        run["disable"] = tuple(run["disable"])
    unknown_run = sorted(set(run) - set(RUN_OPTIONS))
    if unknown_run:
        raise ParameterError(
            f"{source}: unknown [run] option(s) {', '.join(unknown_run)}; known: "
            f"{', '.join(RUN_OPTIONS)}"
        )
    expect = str(data.get("expect", {}).get("status", "any"))
    if expect not in STATUSES:
        raise ParameterError(f"{source}: [expect] status must be one of {sorted(STATUSES)}")
    rows = _compare_rows(data.get("compare", []), source)
    kind_name = str(data.get("kind", "simulate"))
    kinds = _kinds()
    if kind_name not in kinds:
        raise ParameterError(f"{source}: kind must be one of {tuple(kinds)}, got {kind_name!r}")
    kind = kinds[kind_name]
    options = dict(data.get(kind.name, {})) if kind.table else {}
    if kind.needs_table and not options:
        raise ParameterError(f"{source}: a {kind.name} scenario needs a [{kind.name}] table")
    kind.check(options, f"{source}: [{kind.name}]", cls)  # bad options fail here, at load
    variants = _variants(data, source) if kind.variants else ()
    data = kind.prepare(data, source)
    section = str(data.get("section", "apex"))
    gaits = []
    if kind.gaits and (kind.needs_gaits or "gait" in data):
        sections = cls(**params).sections()
        if section not in sections:
            raise ParameterError(
                f"{source}: unknown section {section!r}; known: {sorted(sections)}"
            )
        coords = sections[section].coords
        for i, g in enumerate(data.get("gait", [])):
            where = f"{source}: [[gait]] {i + 1}"
            guess = {str(k): float(v) for k, v in g.get("guess", {}).items()}
            if set(guess) != set(coords):
                raise ParameterError(
                    f"{where}: guess must give exactly {coords}, got {sorted(guess)}"
                )
            hold = tuple(str(h) for h in g.get("hold", ()))
            if not set(hold) <= set(coords):
                raise ParameterError(f"{where}: hold names must be among {coords}")
            stable = g.get("expect_stable")
            gaits.append(
                GaitSpec(
                    str(g.get("label", f"gait {i + 1}")),
                    guess,
                    hold,
                    None if stable is None else bool(stable),
                    _compare_rows(g.get("compare", []), where),
                )
            )
        if not gaits:
            raise ParameterError(f"{source}: a {kind.name} scenario needs at least one [[gait]]")
    start = dict(data.get("start", {}))
    if start:
        method = start.get("method")
        starts = {
            **cls.starts,
            **{m: phase for (name, m), (_, phase) in _study_starts().items() if name == cls.name},
        }
        if method not in starts:
            raise ParameterError(
                f"{source}: [start] method must be one of {sorted(starts)} for {model}, "
                f"got {method!r}"
            )
        if initial:
            raise ParameterError(f"{source}: give either [start] or [initial], not both")
        phase = starts[method]
    controller = dict(data.get("controller", {}))
    disturbance = {str(k): float(v) for k, v in data.get("disturbance", {}).items()}
    unknown = sorted(set(disturbance) - set(cls.system.state_names))
    if unknown:
        raise ParameterError(f"{source}: [disturbance] names unknown coordinates {unknown}")
    scenario = Scenario(
        name=name,
        title=str(data.get("title", name)),
        source=str(data.get("source", "")),
        model=model,
        description=str(data.get("description", "")).strip(),
        params=params,
        initial=initial,
        phase=phase,
        run=run,
        expect_status=expect,
        compare=rows,
        kind=kind.name,
        section=section,
        gaits=tuple(gaits),
        controller=controller,
        disturbance=disturbance,
        options=options,
        start=start,
        variants=variants,
    )
    if not kind.variants:  # unknown names and bad values fail here; starts run later
        scenario.check_initial(scenario.build_model())
    return scenario
