"""Figures of gait families (Stivala 2023 §4.1.3, §4.2.3, §4.3.2).

* :func:`plot_family` – S Fig. 29 / 39: the loci of the gaits, apex height and
  apex leg rate against apex speed, coloured by max |λ| without the trivial
  multiplier (stable: green to yellow, unstable: light to dark red, the
  stability boundary |λ| = 1 marked on the colour bar);
* :func:`plot_root_locus` – S Fig. 30: the multipliers along a family, with
  the unit circle, circles at the first gait and crosses at the last;
* :func:`plot_multipliers` – S Fig. 23 / 28: the multipliers of one gait in
  the complex plane;
* :func:`plot_slip_surface` – S Fig. 18 / 31: the SLIP gaits over
  (α_TD, ẋ_AP, z_AP) from families at fixed touchdown angle, with the
  pitching-SLIP curve on the surface.

Every function returns a :class:`matplotlib.figure.Figure` on the Agg canvas
(no pyplot, no global state), like :mod:`hopsim.viz.plots`.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.cm import ScalarMappable
from matplotlib.colors import FuncNorm, LinearSegmentedColormap
from matplotlib.lines import Line2D

from ..studies.slip_surface import touchdown_angles
from .frame import new_figure
from .style import DPI, state_label

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..analysis.continuation import Family, Gait
    from ..analysis.stability import Stability

# S Fig. 29: stable gaits from green (small |λ|) to yellow (|λ| → 1), unstable red
STABLE_CMAP = ("#1a9641", "#a6d96a", "#ffe945")
UNSTABLE_CMAP = ("#fc8d59", "#d7301f", "#7f0000")
# S Fig. 30: first green, second cyan, third orange, fourth yellow
LOCUS_COLORS = ("tab:green", "tab:cyan", "tab:orange", "gold", "tab:purple", "tab:brown")
TRIVIAL_COLOR = "0.45"

_LABELS = {
    "xd_c": r"$\dot{x}_c^{AP}$ [m/s]",
    "z_c": r"$z_c^{AP}$ [m]",
    "alpha": r"$\alpha^{AP}$ [rad]",
    "alphad": r"$\dot{\alpha}^{AP}$ [rad/s]",
    "alpha_TD": r"$\alpha_{TD}$ [rad]",
    "td_alpha": r"$\alpha^{TD}$ [rad]",
    "max_abs": r"max $|\lambda_i|$",
}


def _label(name: str, section: str = "apex") -> str:
    if section == "apex" and name in _LABELS:
        return _LABELS[name]
    return _LABELS.get(name) if name in ("alpha_TD", "td_alpha") else state_label(name)


# --------------------------------------------------------------------------- colours


def stability_colormap() -> LinearSegmentedColormap:
    """Green → yellow below 0.5 (stable), light → dark red above (unstable);
    use with :func:`stability_norm`, which puts |λ| = 1 at 0.5."""
    stops = [
        (0.0, STABLE_CMAP[0]),
        (0.30, STABLE_CMAP[1]),
        (0.4999, STABLE_CMAP[2]),
        (0.5001, UNSTABLE_CMAP[0]),
        (0.75, UNSTABLE_CMAP[1]),
        (1.0, UNSTABLE_CMAP[2]),
    ]
    return LinearSegmentedColormap.from_list("hopsim_stability", stops)


def stability_norm(vmax: float) -> FuncNorm:
    """|λ| ↦ [0, 1]: linear on [0, 1] to [0, 0.5], logarithmic on [1, vmax] to
    [0.5, 1] (unstable gaits span decades)."""
    top = math.log(max(float(vmax), 1.0 + 1e-6))

    def forward(v):
        v = np.asarray(v, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            up = 0.5 + 0.5 * np.log(np.maximum(v, 1.0)) / top
        return np.where(v < 1.0, 0.5 * np.maximum(v, 0.0), up)

    def inverse(u):
        u = np.asarray(u, dtype=float)
        return np.where(u < 0.5, 2.0 * u, np.exp((u - 0.5) * 2.0 * top))

    return FuncNorm((forward, inverse), vmin=0.0, vmax=max(float(vmax), 1.0 + 1e-6))


def _vmax(values: np.ndarray) -> float:
    v = values[np.isfinite(values)]
    return float(max(np.max(v), 2.0)) if v.size else 2.0


def _colorbar(
    fig: Figure, axes, vmax: float, location: str = "top", label: str | None = None, **kw
) -> None:
    sm = ScalarMappable(norm=stability_norm(vmax), cmap=stability_colormap())
    opts = {"fraction": 0.05, "pad": 0.02, "aspect": 40, **kw}
    cb = fig.colorbar(sm, ax=axes, location=location, **opts)
    ticks = [0.0, 0.25, 0.5, 0.75, 1.0]
    top = math.log(vmax)
    ticks += [t for t in (2, 5, 10, 20, 50, 100, 200, 500, 1000) if math.log(t) < 0.9 * top]
    ticks.append(vmax)
    cb.set_ticks(ticks)
    cb.set_ticklabels([f"{t:.3g}" for t in ticks])
    cb.set_label(
        label or r"max $|\lambda_i|$ without the trivial multiplier (stable < 1 < unstable)"
    )
    if location in ("top", "bottom"):
        cb.ax.axvline(1.0, color="black", lw=1.5)
    else:
        cb.ax.axhline(1.0, color="black", lw=1.5)


# --------------------------------------------------------------------------- family loci


def _title(family: Family) -> str:
    cls = family.model_type
    return cls.title if cls is not None else family.model


def plot_family(
    families: Family | Sequence[Family],
    x: str = "xd_c",
    ys: Sequence[str] = ("z_c", "alphad"),
    vmax: float | None = None,
    title: str | None = None,
    branch_labels: bool = True,
) -> Figure:
    """Loci of the gaits of one or more families (S Fig. 29, 39): each of
    ``ys`` against ``x`` (columns of the families), the gaits coloured by max
    |λ| without the trivial multiplier, folds of the continuation coordinate
    (◆) and other turning points (▲) marked, branches labelled."""
    fams = [families] if not isinstance(families, Sequence) else list(families)
    fams = [f for f in fams if len(f)]
    ys = list(ys)
    fig = new_figure((8.0, 2.0 + 2.6 * len(ys)))
    axes = fig.subplots(len(ys), 1, sharex=True, squeeze=False)[:, 0]
    if not fams:
        for ax in axes:
            ax.text(0.5, 0.5, "no gaits", transform=ax.transAxes, ha="center", color="0.4")
        return fig
    allv = np.concatenate([f.max_abs for f in fams])
    vmax = vmax if vmax is not None else _vmax(allv)
    norm, cmap = stability_norm(vmax), stability_colormap()
    section = fams[0].section
    for ax, yname in zip(axes, ys, strict=True):
        for fam in fams:
            xv, yv = fam.values(x), fam.values(yname)
            ax.plot(xv, yv, color="0.75", lw=0.8, zorder=1)
            ax.scatter(xv, yv, c=fam.max_abs, cmap=cmap, norm=norm, s=14, zorder=2,
                       edgecolors="none")  # fmt: skip
            fold = np.flatnonzero(fam.fold)
            ax.scatter(xv[fold], yv[fold], marker="D", s=40, facecolors="none",
                       edgecolors="black", zorder=3)  # fmt: skip
            other = [k for k in np.flatnonzero(fam.turning.astype(bool)) if not fam.fold[k]]
            if other:
                ax.scatter(xv[other], yv[other], marker="^", s=36, facecolors="none",
                           edgecolors="0.25", zorder=3)  # fmt: skip
            if branch_labels and fam.n_branches > 1:
                for b in range(fam.n_branches):
                    idx = np.flatnonzero(fam.branch == b)
                    k = idx[len(idx) // 2]
                    ax.annotate(f"branch {b}", (xv[k], yv[k]), xytext=(6, 6),
                                textcoords="offset points", fontsize=8, color="0.3")  # fmt: skip
        ax.set_ylabel(_label(yname, section))
        ax.grid(True, color="0.92")
    axes[-1].set_xlabel(_label(x, section))
    _colorbar(fig, list(axes), vmax)
    handles = [
        Line2D([], [], ls="", marker="D", mfc="none", mec="black",
               label=f"fold of {fams[0].along}"),
        Line2D([], [], ls="", marker="^", mfc="none", mec="0.25",
               label="turning point of another coordinate"),
    ]  # fmt: skip
    axes[0].legend(handles=handles, fontsize=8, loc="best")
    n = sum(len(f) for f in fams)
    n_st = int(sum(int(np.sum(f.stable)) for f in fams))
    fig.suptitle(title or f"{_title(fams[0])}: {n} periodic gaits ({n_st} stable)", fontsize=11)
    return fig


# --------------------------------------------------------------------------- root locus


def track_multipliers(multipliers: np.ndarray) -> np.ndarray:
    """Reorder the multipliers of consecutive gaits (rows) so that column i
    follows one multiplier continuously (nearest assignment)."""
    from scipy.optimize import linear_sum_assignment

    lam = np.array(multipliers, dtype=complex)
    for k in range(1, lam.shape[0]):
        prev, cur = lam[k - 1], lam[k]
        if not (np.all(np.isfinite(prev)) and np.all(np.isfinite(cur))):
            continue
        cost = np.abs(prev[:, None] - cur[None, :])
        _, cols = linear_sum_assignment(cost)
        lam[k] = cur[cols]
    return lam


def split_trivial(family: Family) -> tuple[np.ndarray, np.ndarray | None]:
    """The multipliers without the trivial one (rows of n − 1) and the
    trivial ones, when every gait has one; else all and ``None``."""
    lam = np.asarray(family.multipliers, dtype=complex)
    triv = np.asarray(family.trivial, dtype=int)
    if len(triv) == 0 or np.any(triv < 0) or lam.shape[1] < 2:
        return lam, None
    rows = np.arange(lam.shape[0])
    keep = np.ones(lam.shape, dtype=bool)
    keep[rows, triv] = False
    return lam[keep].reshape(lam.shape[0], -1), lam[rows, triv]


def unit_circle(ax: Axes, adjustable: str = "datalim") -> None:
    t = np.linspace(0.0, 2.0 * math.pi, 361)
    ax.plot(np.cos(t), np.sin(t), color="0.3", lw=1.0, ls="--", zorder=1)
    ax.axhline(0.0, color="0.85", lw=0.8, zorder=0)
    ax.axvline(0.0, color="0.85", lw=0.8, zorder=0)
    ax.set_xlabel(r"Re $\lambda$")
    ax.set_ylabel(r"Im $\lambda$")
    ax.set_aspect("equal", adjustable=adjustable)


def plot_root_locus(family: Family, zoom: float = 1.6, title: str | None = None) -> Figure:
    """The multipliers along ``family`` (S Fig. 30): one colour per
    multiplier (followed continuously; the trivial multiplier 1 of the family
    in grey), ○ at the first gait, red × at the last, the unit circle dashed.
    Left: all of them; right: near the unit circle (|Re|, |Im| ≤ ``zoom``)."""
    fig = new_figure((12.0, 5.6))
    axes = fig.subplots(1, 2)
    if not len(family):
        for ax in axes:
            ax.text(0.5, 0.5, "no gaits", transform=ax.transAxes, ha="center", color="0.4")
        return fig
    lam, triv = split_trivial(family)
    lam = track_multipliers(lam)
    handles = []
    for ax, adjustable in zip(axes, ("datalim", "box"), strict=True):
        unit_circle(ax, adjustable)
        if triv is not None:
            ax.plot(triv.real, triv.imag, "s", color=TRIVIAL_COLOR, ms=5, zorder=2)
        for i in range(lam.shape[1]):
            color = LOCUS_COLORS[i % len(LOCUS_COLORS)]
            ax.plot(lam[:, i].real, lam[:, i].imag, color=color, lw=1.4, marker=".", ms=3,
                    zorder=2)  # fmt: skip
            ax.plot(lam[0, i].real, lam[0, i].imag, "o", mfc="none", mec="black", ms=8, zorder=3)
            ax.plot(lam[-1, i].real, lam[-1, i].imag, "x", color="red", ms=9, mew=2, zorder=3)
            if ax is axes[0]:
                handles.append(Line2D([], [], color=color, lw=1.6, label=f"multiplier {i + 1}"))
    axes[1].set_xlim(-zoom, zoom)
    axes[1].set_ylim(-zoom, zoom)
    axes[0].set_title("all multipliers", fontsize=10)
    axes[1].set_title("near the unit circle", fontsize=10)
    if triv is not None:
        handles.append(Line2D([], [], ls="", marker="s", color=TRIVIAL_COLOR,
                              label="trivial (1, along the family)"))  # fmt: skip
    handles += [
        Line2D([], [], ls="", marker="o", mfc="none", mec="black", label="first gait"),
        Line2D([], [], ls="", marker="x", color="red", mew=2, label="last gait"),
        Line2D([], [], ls="--", color="0.3", label="unit circle"),
    ]
    fig.legend(handles=handles, loc="outside lower center", ncol=min(len(handles), 7),
               fontsize=9)  # fmt: skip
    a, b = family.points[0], family.points[-1]
    along = family.along
    va, vb = family.values(along)[0], family.values(along)[-1]
    fig.suptitle(
        title
        or f"{_title(family)}: multipliers along the family of {len(family)} gaits\n"
        f"({along} from {va:.4g} to {vb:.4g}; first gait {np.round(a, 4).tolist()}, "
        f"last {np.round(b, 4).tolist()})",
        fontsize=10,
    )
    return fig


# --------------------------------------------------------------------------- one gait


def plot_multipliers(
    gait: Gait | Stability | np.ndarray,
    trivial: int | None = None,
    title: str | None = None,
) -> Figure:
    """The multipliers of one gait in the complex plane with the unit circle
    (S Fig. 23, 28); the trivial multiplier of the family is drawn in grey."""
    if hasattr(gait, "multipliers"):
        lam = np.asarray(gait.multipliers, dtype=complex)
        trivial = gait.trivial if trivial is None else trivial
    else:
        lam = np.asarray(gait, dtype=complex)
    fig = new_figure((5.6, 5.4))
    ax = fig.subplots()
    unit_circle(ax, "box")
    rest = [i for i in range(len(lam)) if i != trivial]
    ax.plot(lam[rest].real, lam[rest].imag, "x", color="tab:blue", ms=10, mew=2,
            label="multipliers")  # fmt: skip
    if trivial is not None:
        ax.plot(lam[trivial].real, lam[trivial].imag, "x", color=TRIVIAL_COLOR, ms=10, mew=2,
                label="trivial (along the family)")  # fmt: skip
    lines = []
    for i, v in enumerate(lam):
        tag = " (trivial)" if i == trivial else ""
        im = f" {'+' if v.imag >= 0 else '−'} {abs(v.imag):.4g}i" if abs(v.imag) > 0 else ""
        lines.append(f"λ{i + 1} = {v.real:.5g}{im}{tag}")
    ax.text(0.98, 0.98, "\n".join(lines), transform=ax.transAxes, ha="right", va="top",
            fontsize=8, bbox={"boxstyle": "round", "fc": "white", "ec": "0.7"})  # fmt: skip
    span = max(1.3, 1.15 * float(np.max(np.abs(lam)))) if len(lam) else 1.3
    ax.set_xlim(-span, span)
    ax.set_ylim(-span, span)
    ax.legend(fontsize=8, loc="lower left")
    mx = max((abs(lam[i]) for i in rest), default=0.0)
    verdict = "stable" if mx < 1.0 else "unstable"
    fig.suptitle(title or f"multipliers of the gait: max |λ| = {mx:.4g} ({verdict})",
                 fontsize=10)  # fmt: skip
    return fig


# --------------------------------------------------------------------------- SLIP surface


def _loft(p: np.ndarray, q: np.ndarray) -> list[tuple[int, int, int]]:
    """Triangles joining two polylines p (n × d) and q (m × d) walked in the
    same direction, always taking the shorter diagonal; indices into
    concat(p, q)."""
    n, m = len(p), len(q)
    i = j = 0
    tris = []
    while i < n - 1 or j < m - 1:
        if i == n - 1:
            advance_p = False
        elif j == m - 1:
            advance_p = True
        else:
            advance_p = np.linalg.norm(p[i + 1] - q[j]) <= np.linalg.norm(q[j + 1] - p[i])
        if advance_p:
            tris.append((i, i + 1, n + j))
            i += 1
        else:
            tris.append((i, n + j + 1, n + j))
            j += 1
    return tris


def plot_slip_surface(
    slices: Sequence[Family],
    curve: Family | None = None,
    curve_angles: np.ndarray | None = None,
    vmax: float | None = None,
    elev: float = 24.0,
    azim: float = -60.0,
) -> Figure:
    """SLIP gaits over (α_TD, ẋ_AP, z_AP) (S Fig. 18, 31): the families at
    fixed touchdown angle ``slices`` (see
    :func:`hopsim.studies.slip_surface.fixed_angle_slices`) as a surface
    coloured by max |λ| without the trivial multiplier, and the gaits of the
    pitching-SLIP family ``curve`` at their touchdown angles in red."""
    fig = new_figure((9.0, 7.2))
    ax = fig.add_subplot(projection="3d")
    slices = sorted([s for s in slices if len(s) >= 2], key=lambda f: f.params["alpha_TD"])
    allv = np.concatenate([s.max_abs for s in slices]) if slices else np.zeros(0)
    vmax = vmax if vmax is not None else _vmax(allv)
    norm, cmap = stability_norm(vmax), stability_colormap()
    if len(slices) >= 2:
        from mpl_toolkits.mplot3d.art3d import Poly3DCollection

        span_x = max(float(np.ptp(np.concatenate([s.values("xd_c") for s in slices]))), 1e-9)
        span_z = max(float(np.ptp(np.concatenate([s.values("z_c") for s in slices]))), 1e-9)
        polys, vals = [], []
        for a, b in itertools.pairwise(slices):
            pts = [np.column_stack([np.full(len(f), f.params["alpha_TD"]), f.values("xd_c"),
                                    f.values("z_c")]) for f in (a, b)]  # fmt: skip
            both = np.vstack(pts)
            lam = np.concatenate([a.max_abs, b.max_abs])
            flat = [np.column_stack([p[:, 1] / span_x, p[:, 2] / span_z]) for p in pts]
            for tri in _loft(*flat):
                polys.append(both[list(tri)])
                vals.append(float(np.mean(lam[list(tri)])))
        coll = Poly3DCollection(polys, facecolors=cmap(norm(np.array(vals))), alpha=0.7,
                                linewidths=0.0)  # fmt: skip
        ax.add_collection3d(coll)
        allp = np.vstack(polys)
        ax.set_xlim(allp[:, 0].min(), allp[:, 0].max())
        ax.set_ylim(allp[:, 1].min(), allp[:, 1].max())
        ax.set_zlim(0.0, allp[:, 2].max() * 1.05)
    for s in slices:
        ax.plot(np.full(len(s), s.params["alpha_TD"]), s.values("xd_c"), s.values("z_c"),
                color="0.35", lw=0.6)  # fmt: skip
    if curve is not None and len(curve):
        td = curve_angles if curve_angles is not None else touchdown_angles(curve)
        ax.plot(td, curve.values("xd_c"), curve.values("z_c"), color="red", lw=2.2,
                label="pitching-SLIP gaits", zorder=10)  # fmt: skip
        ax.legend(loc="upper left", fontsize=9)
    ax.set_xlabel(r"$\alpha^{TD}$ [rad]")
    ax.set_ylabel(r"$\dot{x}_c^{AP}$ [m/s]")
    ax.set_zlabel(r"$z_c^{AP}$ [m]")
    ax.view_init(elev=elev, azim=azim)
    _colorbar(fig, ax, vmax, location="right", shrink=0.6, pad=0.08, fraction=0.04, aspect=25,
              label=r"SLIP: max $|\lambda_i|$ without the trivial multiplier")  # fmt: skip
    fig.suptitle("Periodic gaits of the SLIP (surface) and of the pitching-SLIP (red)",
                 fontsize=11)  # fmt: skip
    return fig


# --------------------------------------------------------------------------- files


def save_family_figures(
    family: Family, folder: str | Path, prefix: str | None = None, dpi: int = DPI
) -> list[Path]:
    """Write the locus (``<prefix>_locus.png``), the root locus
    (``<prefix>_root_locus.png``) and the multipliers of the family's most
    stable gait (``<prefix>_multipliers.png``) into ``folder``."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    prefix = prefix or family.name or family.model
    out = []
    ys = [c for c in ("z_c", "alphad") if c in family.coords] or [
        c for c in family.coords if c != family.along
    ][:2]
    x = "xd_c" if "xd_c" in family.coords else family.along
    figs = {"locus": plot_family(family, x=x, ys=ys), "root_locus": plot_root_locus(family)}
    if len(family):
        k = int(np.nanargmin(family.max_abs))
        figs["multipliers"] = plot_multipliers(
            family.gait(k),
            title=f"multipliers of the gait {np.round(family.points[k], 4).tolist()}: "
            f"max |λ| = {family.max_abs[k]:.4g}",
        )
    for name, fig in figs.items():
        path = folder / f"{prefix}_{name}.png"
        fig.savefig(path, dpi=dpi)
        out.append(path)
    return out
