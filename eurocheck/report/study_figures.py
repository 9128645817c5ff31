"""The figures of a study report: one row per cell and model in, SVG text out.

Every function takes plain tables (the study's ``results`` rows, already filtered to the rows
that ran) and limits already read from the results or the rules; nothing is evaluated here. The
two axis functions :func:`acceleration_lines` and :func:`ratio_lines` also draw the study's
quick-look PNG (``deck-acceleration.png``), so both show the same lines.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from eurocheck.report.figures import Limit, to_svg
from eurocheck.report.style import FIG_WIDTH_IN, LIMIT_COLOR, MODEL_COLORS

__all__ = [
    "Series",
    "acceleration_lines",
    "additional_damping_vs_span",
    "deck_acceleration_study",
    "ratio_lines",
    "ratio_study",
    "running_safety",
]

#: Markers and line styles told apart by the combination of the other varied keys.
MARKERS = ("o", "s", "^", "D", "v", "P", "X", "<", ">", "h")
LINESTYLES = ("-", "--", ":", "-.")
#: Deck acceleration column of the store rows.
ACC = "deck_acc_max_ms2"


@dataclass(frozen=True)
class Series:
    """One y quantity of the running-safety figure: store column, axis label, display scale."""

    column: str
    label: str
    scale: float = 1.0
    limits: tuple[Limit, ...] = ()


def _groups(df: pd.DataFrame, others: Sequence[str]) -> list[tuple[str, pd.DataFrame]]:
    """(label, rows) per combination of the ``others`` keys, in row order."""
    if not others:
        return [("", df)]
    out = []
    for rest, g in df.groupby(list(others), sort=False):
        rest = rest if isinstance(rest, tuple) else (rest,)
        out.append((", ".join(f"{k} = {v}" for k, v in zip(others, rest, strict=True)), g))
    return out


def _line(g: pd.DataFrame, x: str, j: int) -> str:
    """Line style of series ``j``: none where the series has two points at one x (cells that
    differ in a key without a series of its own), which a line would join in a zigzag."""
    return "none" if g[x].duplicated().any() else LINESTYLES[j % len(LINESTYLES)]


def acceleration_lines(
    ax: Any,
    ok: pd.DataFrame,
    x_key: str,
    others: Sequence[str],
    limits: Sequence[float],
    names: Mapping[str, str] | None = None,
) -> None:
    """Peak deck acceleration against ``x_key`` (its SI column): colour per model, marker and
    line style per combination of the ``others`` keys; horizontal lines at ``limits``.
    ``names`` shortens model names in the legend (e.g. ``MF``)."""
    ok = ok[ok[ACC].notna()]  # e.g. a reference run without the bridge has no deck
    models = list(dict.fromkeys(ok["model"]))
    for j, (label, g) in enumerate(_groups(ok, others)):
        for model, gm in g.groupby("model", sort=False):
            ax.plot(
                gm[f"{x_key}:si"],
                gm[ACC],
                marker=MARKERS[j % len(MARKERS)],
                ls=_line(gm, f"{x_key}:si", j),
                color=MODEL_COLORS[models.index(model) % len(MODEL_COLORS)],
                label=", ".join(x for x in ((names or {}).get(model, model), label) if x),
            )
    for limit in limits:
        ax.axhline(limit, color=LIMIT_COLOR, ls="--", lw=0.9)
        ax.annotate(
            f"limit {limit:g} m/s²",
            (0.01, limit),
            xycoords=("axes fraction", "data"),
            va="bottom",
            size=7,
            color=LIMIT_COLOR,
        )
    ax.set_ylabel("peak deck acceleration [m/s²]")
    positive = ok[ACC][ok[ACC] > 0]
    if not positive.empty and positive.max() > 20 * positive.min():
        ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)


def ratio_lines(ax: Any, comparison: pd.DataFrame, x_key: str, others: Sequence[str]) -> None:
    """The ratio acc(MF+Δζ) / acc(MF) against ``x_key``, one line per combination of ``others``."""
    for j, (label, g) in enumerate(_groups(comparison, others)):
        ax.plot(
            g[f"{x_key}:si"],
            g["ratio"],
            marker=MARKERS[j % len(MARKERS)],
            ls=_line(g, f"{x_key}:si", j),
            color=MODEL_COLORS[1],
            label=label or "ratio",
        )
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_ylabel("acc(MF+Δζ) / acc(MF)")
    ax.grid(True, alpha=0.3)


def _figure(height_in: float, ncols: int = 1) -> tuple[Figure, Any]:
    fig = Figure(figsize=(FIG_WIDTH_IN, height_in), layout="constrained")
    return fig, fig.subplots(1, ncols, squeeze=False)[0]


def _legend_right(fig: Figure, ax: Any) -> None:
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="outside right upper", fontsize=6.5)


def deck_acceleration_study(
    ok: pd.DataFrame,
    x_key: str,
    others: Sequence[str],
    limits: Sequence[float],
    xlabel: str,
    names: Mapping[str, str] | None = None,
) -> str:
    """SVG: peak deck acceleration of every cell and model against the first numeric key."""
    fig, (ax,) = _figure(2.9)
    acceleration_lines(ax, ok, x_key, others, limits, names)
    ax.set_xlabel(xlabel)
    _legend_right(fig, ax)
    return to_svg(fig, "study-acc")


def ratio_study(comparison: pd.DataFrame, x_key: str, others: Sequence[str], xlabel: str) -> str:
    """SVG: the Δζ ratio acc(MF+Δζ)/acc(MF) per cell against the first numeric key."""
    fig, (ax,) = _figure(2.3)
    ratio_lines(ax, comparison, x_key, others)
    ax.set_xlabel(xlabel)
    _legend_right(fig, ax)
    return to_svg(fig, "study-ratio")


def additional_damping_vs_span(
    points: pd.DataFrame,
    others: Sequence[str],
    curve: Mapping[str, tuple[np.ndarray, np.ndarray]],
    above: pd.Series | None = None,
) -> str:
    """SVG: the equivalent Δζ of each cell against its span L, with Δζ(L) of EN 1991-2 eq. (6.13).

    ``points`` has the columns ``L`` [m] and ``equivalent`` (a ratio); ``curve`` maps a label to
    (L [m], Δζ ratio) of eq. (6.13), one curve per rule set the cells used; ``above`` the spans
    [m] of the cells whose TTBI peak is above the moving-force peak (no equivalent Δζ ≥ 0),
    drawn as crosses at zero.
    """
    fig, (ax,) = _figure(2.9)
    for i, (label, (L, dz)) in enumerate(curve.items()):
        ax.plot(L, 100 * dz, color=LIMIT_COLOR, ls=LINESTYLES[i % 4], lw=1.2, label=label)
    for j, (label, g) in enumerate(_groups(points, others)):
        ax.plot(
            g["L"],
            100 * g["equivalent"],
            ls="none",
            marker=MARKERS[j % len(MARKERS)],
            color=MODEL_COLORS[0],
            label="equivalent Δζ" + (f", {label}" if label else ""),
        )
    if above is not None and len(above):
        ax.plot(
            above,
            np.zeros(len(above)),
            ls="none",
            marker="x",
            ms=6,
            color=MODEL_COLORS[2],
            label="TTBI above MF: no Δζ ≥ 0",
            clip_on=False,
        )
    ax.set_xlabel("span L [m]")
    ax.set_ylabel("additional damping Δζ [%]")
    ax.set_xlim(left=0)
    lowest = float(np.nanmin(100 * points["equivalent"])) if len(points) else 0.0
    ax.set_ylim(bottom=min(0.0, lowest) * 1.05)
    _legend_right(fig, ax)
    return to_svg(fig, "study-dz")


def running_safety(
    ttbi: pd.DataFrame,
    reference: pd.DataFrame | None,
    series: Sequence[Series],
    deck_limits: Sequence[Limit],
) -> str:
    """SVG: running-safety quantities of the TTBI rows against their peak deck acceleration.

    One panel per :class:`Series`, vertical lines at ``deck_limits`` (the deck-acceleration
    limits), horizontal lines at each series' own limits, and the rows of the reference without
    the bridge (``reference``, no deck acceleration) as a horizontal band from their smallest to
    their largest value with a marker at each.
    """
    fig, axes = _figure(2.5, len(series))
    models = list(dict.fromkeys(ttbi["model"]))
    for ax, s in zip(axes, series, strict=True):
        for i, (model, g) in enumerate(ttbi.groupby("model", sort=False)):
            ax.plot(
                g[ACC],
                g[s.column] * s.scale,
                ls="none",
                marker=MARKERS[i % len(MARKERS)],
                color=MODEL_COLORS[i % len(MODEL_COLORS)],
                label=f"{model} (per cell)" if len(models) > 1 else "with the bridge (per cell)",
            )
        if reference is not None and s.column in reference:
            y = reference[s.column].to_numpy(dtype=float) * s.scale
            y = y[np.isfinite(y)]
            if y.size:
                ax.axhspan(y.min(), y.max(), color=MODEL_COLORS[4], alpha=0.25, lw=0)
                ax.plot(
                    np.full(y.size, 0.0),
                    y,
                    ls="none",
                    marker="_",
                    ms=9,
                    color=MODEL_COLORS[5],
                    label="no bridge (reference)",
                    clip_on=False,
                )
        for lim in deck_limits:
            ax.axvline(lim.value, color=lim.color, ls=lim.style, lw=0.9, label=lim.label)
        for lim in s.limits:
            ax.axhline(lim.value, color=lim.color, ls=lim.style, lw=0.9, label=lim.label)
        ax.set_xlabel("peak deck acceleration [m/s²]")
        ax.set_ylabel(s.label)
        ax.set_xlim(left=0)
        if all(math.isfinite(v) for v in ax.get_ylim()):
            ax.set_ylim(bottom=0)
    handles: dict[str, Any] = {}
    for ax in axes:
        for h, label in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(label, h)
    fig.legend(
        list(handles.values()),
        list(handles),
        loc="outside lower center",
        ncol=min(4, len(handles)),
        fontsize=6.5,
    )
    return to_svg(fig, "study-rs")
