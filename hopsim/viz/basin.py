"""Figures of the SLIP auto-stabilisation sweep (Stivala 2023 §4.1.3).

* :func:`plot_final_apex` – S Fig. 17: apex speed and apex height after
  convergence against the initial apex, one column per α_TD,des;
* :func:`plot_basin_map` – the basin of one α_TD over the (ẋ0, z0) plane:
  colour = the converged gait's speed (and height), grey = fell;
* :func:`plot_gait_surface` – S Fig. 18: the converged gaits (α_TD, ẋ_AP, z_AP).

Every function takes the results table of :func:`hopsim.studies.slip_basin.run_basin`
(a ``pyarrow.Table``) and returns a :class:`matplotlib.figure.Figure` on the Agg
canvas (no pyplot). Points that did not converge are never drawn as gaits.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pyarrow as pa
from matplotlib import colormaps
from matplotlib.cm import ScalarMappable
from matplotlib.colors import ListedColormap, Normalize
from matplotlib.figure import Figure
from matplotlib.patches import Patch
from matplotlib.ticker import MaxNLocator

from .frame import new_figure
from .style import DPI

SPEED = r"$\dot{x}_c^{AP}$ [m/s]"
HEIGHT = r"$z_c^{AP}$ [m]"
SPEED0 = r"$\dot{x}_{c0}^{AP}$ [m/s]"
HEIGHT0 = r"$z_{c0}^{AP}$ [m]"
ALPHA = r"$\alpha_{TD,des}$ [rad]"
# categories of the basin map: fell, not converged within the strides, inadmissible start
FELL_GREY, OPEN_WHITE, INVALID_GREY = "0.62", "1.0", "0.30"
MAX_COLUMNS = 4
DISCRETE = (
    "tab:blue",
    "tab:orange",
    "tab:green",
    "tab:red",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:olive",
)


def _cols(table: pa.Table, names: Sequence[str]) -> dict[str, np.ndarray]:
    return {c: table.column(c).to_numpy(zero_copy_only=False) for c in names}


def _pick(values: np.ndarray, k: int) -> np.ndarray:
    """At most k of the sorted unique values, evenly spread, ends included."""
    u = np.unique(values)
    if u.size <= k:
        return u
    return u[np.unique(np.round(np.linspace(0, u.size - 1, k)).astype(int))]


def _nearest(values: np.ndarray, want: float) -> float:
    u = np.unique(values)
    return float(u[np.argmin(np.abs(u - want))])


def _empty_note(ax, text: str = "no converged gait") -> None:
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", color="0.4")


def plot_final_apex(
    table: pa.Table, alphas: Sequence[float] | None = None, curves: int = 7
) -> Figure:
    """S Fig. 17: final apex speed (top) and height (bottom) after convergence
    against the initial apex height z0, one curve per initial speed ẋ0 (up to
    ``curves`` of those with converged starts), one column per α_TD (up to
    four, or ``alphas``). Only converged points are drawn."""
    c = _cols(table, ["alpha_TD", "xd0", "z0", "converged", "xd", "z"])
    all_alpha = np.unique(c["alpha_TD"])
    chosen = (
        _pick(all_alpha, MAX_COLUMNS)
        if alphas is None
        else np.array([_nearest(all_alpha, a) for a in alphas])
    )
    n = max(len(chosen), 1)
    fig = new_figure((3.4 * n + 1.2, 6.2))
    axes = fig.subplots(2, n, sharex="col", squeeze=False)
    cmap = colormaps["viridis"]
    norm = Normalize(float(c["xd0"].min()), float(c["xd0"].max()) + 1e-300)
    conv = c["converged"].astype(bool)
    for j, a in enumerate(chosen):
        sel_a = c["alpha_TD"] == a
        # curves for up to ``curves`` initial speeds among those with converged starts
        speeds, counts = np.unique(c["xd0"][sel_a & conv], return_counts=True)
        xd_lines = _pick(speeds[counts >= 2], curves)
        for row, (key, label) in enumerate((("xd", SPEED), ("z", HEIGHT))):
            ax = axes[row, j]
            drawn = 0
            for v in xd_lines:
                sel = sel_a & (c["xd0"] == v)
                order = np.argsort(c["z0"][sel])
                z0 = c["z0"][sel][order]
                y = np.where(conv[sel][order], c[key][sel][order], np.nan)
                if np.isfinite(y).any():
                    ax.plot(z0, y, ".-", ms=3, lw=1.0, color=cmap(norm(v)))
                    drawn += 1
            if not drawn:
                _empty_note(ax)
            ax.grid(alpha=0.3)
            if j == 0:
                ax.set_ylabel(label)
            if row == 1:
                ax.set_xlabel(HEIGHT0)
        axes[0, j].set_title(rf"$\alpha_{{TD,des}}$ = {a:.4g} rad")
    fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=axes, label=SPEED0, shrink=0.8)
    fig.suptitle(
        "SLIP auto-stabilisation: apex after convergence to a stable gait (S Fig. 17)\n"
        "each point: a start that converged; gaps: fell or did not converge"
    )
    return fig


def _basin_grid(c: dict[str, np.ndarray], sel: np.ndarray):
    """(ẋ0 values, z0 values, index arrays) if the selected points fill a grid."""
    xs, zs = np.unique(c["xd0"][sel]), np.unique(c["z0"][sel])
    if xs.size * zs.size != int(sel.sum()) or xs.size < 2 or zs.size < 2:
        return None
    return xs, zs, np.searchsorted(xs, c["xd0"][sel]), np.searchsorted(zs, c["z0"][sel])


def plot_basin_map(table: pa.Table, alpha: float | None = None) -> Figure:
    """Basin of attraction at one α_TD (default: the middle one) over the
    initial apex plane (ẋ0, z0): colour = speed (left) and height (right) of
    the gait converged to; grey = fell; white = not converged within the
    strides; dark grey = inadmissible start (foot below the ground)."""
    c = _cols(table, ["alpha_TD", "xd0", "z0", "converged", "fell", "status", "xd", "z"])
    all_alpha = np.unique(c["alpha_TD"])
    a = float(all_alpha[len(all_alpha) // 2]) if alpha is None else _nearest(all_alpha, alpha)
    sel = c["alpha_TD"] == a
    conv = c["converged"].astype(bool)[sel]
    fell = c["fell"].astype(bool)[sel]
    invalid = c["status"][sel] < 0
    fig = new_figure((11.0, 4.6))
    axes = fig.subplots(1, 2, sharey=True)
    grid = _basin_grid(c, sel)
    cats = ListedColormap([OPEN_WHITE, FELL_GREY, INVALID_GREY])
    cat = np.where(invalid, 2, np.where(fell, 1, 0))
    for ax, key, label, cmap in (
        (axes[0], "xd", SPEED, "viridis"),
        (axes[1], "z", HEIGHT, "plasma"),
    ):
        val = np.where(conv, c[key][sel], np.nan)
        finite = np.isfinite(val)
        norm = Normalize(*(np.nanmin(val), np.nanmax(val)) if finite.any() else (0.0, 1.0))
        if grid is not None:
            xs, zs, ix, iz = grid
            img_cat = np.zeros((zs.size, xs.size))
            img_val = np.full((zs.size, xs.size), np.nan)
            img_cat[iz, ix] = cat
            img_val[iz, ix] = val
            dx, dz = (xs[-1] - xs[0]) / (xs.size - 1), (zs[-1] - zs[0]) / (zs.size - 1)
            ext = (xs[0] - dx / 2, xs[-1] + dx / 2, zs[0] - dz / 2, zs[-1] + dz / 2)
            kw = {"origin": "lower", "extent": ext, "aspect": "auto", "interpolation": "nearest"}
            ax.imshow(img_cat, cmap=cats, vmin=-0.5, vmax=2.5, **kw)
            im = ax.imshow(np.ma.masked_invalid(img_val), cmap=cmap, norm=norm, **kw)
        else:  # scattered points
            for k, col in enumerate((OPEN_WHITE, FELL_GREY, INVALID_GREY)):
                m = (cat == k) & ~conv
                ax.scatter(
                    c["xd0"][sel][m],
                    c["z0"][sel][m],
                    s=9,
                    c=col,
                    edgecolors="0.7" if k == 0 else "none",
                    linewidths=0.3,
                )
            im = ax.scatter(
                c["xd0"][sel][finite],
                c["z0"][sel][finite],
                s=9,
                c=val[finite],
                cmap=cmap,
                norm=norm,
            )
        if finite.any():
            fig.colorbar(im, ax=ax, label=f"converged gait {label}")
        else:
            _empty_note(ax)
        ax.set_xlabel(SPEED0)
        ax.set_title(f"final apex {'speed' if key == 'xd' else 'height'}")
    axes[0].set_ylabel(HEIGHT0)
    handles = [
        Patch(facecolor=FELL_GREY, label=f"fell ({int(fell.sum())})"),
        Patch(
            facecolor=OPEN_WHITE,
            edgecolor="0.5",
            label=f"not converged ({int((~conv & ~fell & ~invalid).sum())})",
        ),
        Patch(facecolor=INVALID_GREY, label=f"foot below ground ({int(invalid.sum())})"),
    ]
    fig.legend(handles=handles, loc="outside lower center", ncol=3, frameon=False)
    fig.suptitle(
        rf"SLIP basin of attraction, $\alpha_{{TD,des}}$ = {a:.4g} rad: "
        f"{int(conv.sum())} of {int(sel.sum())} starts converge"
    )
    return fig


def plot_gait_surface(table: pa.Table, max_points: int = 6000) -> Figure:
    """S Fig. 18: the stable gaits reached, (α_TD, ẋ_AP, z_AP) in 3-D (left)
    and projected on (ẋ_AP, z_AP) (right), coloured by α_TD."""
    c = _cols(table, ["alpha_TD", "xd", "z", "converged"])
    ok = c["converged"].astype(bool)
    a, xd, z = c["alpha_TD"][ok], c["xd"][ok], c["z"][ok]
    if a.size > max_points:  # thin evenly, keeping every α
        keep = np.round(np.linspace(0, a.size - 1, max_points)).astype(int)
        a, xd, z = a[keep], xd[keep], z[keep]
    fig = new_figure((11.5, 5.0))
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    ax2 = fig.add_subplot(1, 2, 2)
    levels = np.unique(a)
    if 0 < levels.size <= len(DISCRETE):  # a few α: one colour and legend entry each
        for k, lev in enumerate(levels):
            m = a == lev
            kw = {"color": DISCRETE[k], "s": 4}
            ax3.scatter(a[m], xd[m], z[m], depthshade=False, **kw)
            ax2.scatter(xd[m], z[m], label=rf"$\alpha_{{TD,des}}$ = {lev:.4g}", **kw)
        ax2.legend(markerscale=3, fontsize="small")
    elif levels.size:
        norm = Normalize(float(a.min()), float(a.max()))
        sc = ax3.scatter(a, xd, z, c=a, cmap="viridis", norm=norm, s=4, depthshade=False)
        ax2.scatter(xd, z, c=a, cmap="viridis", norm=norm, s=4)
        fig.colorbar(sc, ax=ax2, label=ALPHA)
    else:
        _empty_note(ax2)
    ax3.set_xlabel(ALPHA)
    ax3.set_ylabel(SPEED)
    ax3.set_zlabel(HEIGHT, labelpad=12)
    ax3.zaxis.set_major_locator(MaxNLocator(5))
    ax3.tick_params(axis="z", pad=6)
    ax3.set_title("stable periodic gaits", pad=0)
    ax2.set_xlabel(SPEED)
    ax2.set_ylabel(HEIGHT)
    ax2.grid(alpha=0.3)
    ax2.set_title(r"projection: one gait family per $\alpha_{TD,des}$")
    fig.suptitle(f"SLIP gait surface (S Fig. 18): {int(ok.sum())} converged starts")
    return fig


def save_basin_figures(
    table: pa.Table, folder: str | Path, alphas: Sequence[float] | None = None, dpi: int = DPI
) -> list[Path]:
    """Write ``auto_stabilisation.png`` (Fig. 17), ``basin_alpha_<α>.png`` for
    every α_TD in the table (or ``alphas``) and ``gait_surface.png`` (Fig. 18)."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    all_alpha = np.unique(table.column("alpha_TD").to_numpy())
    maps = all_alpha if alphas is None else [_nearest(all_alpha, a) for a in alphas]
    figs: list[tuple[str, Figure]] = [("auto_stabilisation", plot_final_apex(table))]
    figs += [(f"basin_alpha_{a:.4g}", plot_basin_map(table, float(a))) for a in maps]
    figs.append(("gait_surface", plot_gait_surface(table)))
    out = []
    for name, fig in figs:
        path = folder / f"{name}.png"
        fig.savefig(path, dpi=dpi)
        out.append(path)
    return out


__all__ = ["plot_basin_map", "plot_final_apex", "plot_gait_surface", "save_basin_figures"]
