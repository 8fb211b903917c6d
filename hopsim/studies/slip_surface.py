"""The SLIP's surface of gaits over (α_TD, ẋ, z), Stivala (2023) S Fig. 18 and
Fig. 31: SLIP families at fixed touchdown angles through the gaits of a
pitching-SLIP family, and the touchdown angles of a family's gaits."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..analysis.continuation import Family, continue_family, stride_events
from ..models.slip import SLIP
from ..params import ParameterError


def touchdown_angles(family: Family) -> np.ndarray:
    """Leg angle just after touchdown (TD⁺) of every gait of ``family``
    (the ``td_alpha`` column of the atlas, computed if missing)."""
    if "td_alpha" in family.extra:
        return np.asarray(family.extra["td_alpha"], dtype=float)
    out = np.full(len(family), np.nan)
    for k in range(len(family)):
        p = None if family.parameter_values is None else family.parameter_values[k]
        model = family.model_instance(p)
        e = stride_events(model, family.section, family.points[k], family.rtol, family.atol)
        if "touchdown" in e:
            out[k] = e["touchdown"].y_after[model.state_names.index("alpha")]
    return out


def fixed_angle_slices(
    curve: Family,
    n: int = 9,
    angles: Sequence[float] | None = None,
    bounds: dict[str, tuple[float, float]] | None = None,
    max_points: int = 400,
    **options,
) -> list[Family]:
    """SLIP gait families at fixed touchdown angles α_TD through the gaits of
    a pitching-SLIP family ``curve`` (S Fig. 31): the pitching-SLIP gait whose
    touchdown angle is α_TD is also a SLIP gait at that α_TD (same stance, the
    same ballistic flight), so it seeds a SLIP family along ẋ at fixed α_TD.
    Together the slices sample the SLIP surface of gaits over (α_TD, ẋ, z)
    (S Fig. 18) and the curve lies on it. ``angles``: the α_TD values (default
    ``n`` evenly spread over the curve's range); ``bounds``: the box of every
    slice (default: ẋ and z up to 10 % beyond the curve's); other ``options``
    go to :func:`continue_family` (default here ``ds_max=0.1`` and
    ``method="fd"``: a surface for a figure)."""
    td = touchdown_angles(curve)
    curve.extra.setdefault("td_alpha", td)
    ok = np.isfinite(td)
    if not np.any(ok):
        raise ParameterError("no gait of the curve reaches a touchdown")
    if angles is None:
        lo, hi = float(np.min(td[ok])), float(np.max(td[ok]))
        angles = np.linspace(lo + 0.02 * (hi - lo), hi - 0.02 * (hi - lo), n)
    xd, z = curve.values("xd_c"), curve.values("z_c")
    if bounds is None:
        bounds = {"xd_c": (0.0, 1.1 * float(np.max(xd))), "z_c": (0.0, 1.1 * float(np.max(z)))}
    base = {k: v for k, v in curve.params.items() if k in SLIP.ParamsType.names()}
    options = {"ds_max": 0.1, "method": "fd", **options}
    out = []
    for a in angles:
        hits = curve.at("td_alpha", float(a), refine=False)
        if not hits:
            continue
        g = hits[0]
        model = SLIP(**{**base, "alpha_TD": float(a)})
        start = {"xd_c": float(g.named()["xd_c"]), "z_c": float(g.named()["z_c"])}
        fam = continue_family(model, start, "xd_c", bounds=bounds, max_points=max_points,
                              **options)  # fmt: skip
        if len(fam):
            out.append(fam)
    return out
