"""One figure style for every report figure, and the number formats of the report.

The figure style is a plain dict of matplotlib rcParams applied with ``rc_context`` so the
report never changes the caller's global matplotlib state. Text is written as SVG text
(``svg.fonttype = 'none'``) in DejaVu Sans, the report's font: WeasyPrint sets it with the
same embedded font subset as the body text, and the figures stay a third of the size they are
with one outline per glyph (which WeasyPrint parsed point by point: a quarter of the render
time). ``svg.hashsalt`` is fixed so the same figure gives the same SVG bytes.
"""

from __future__ import annotations

import math
from typing import Any

#: Page text width the figures are drawn for (A4, 18 mm margins): 174 mm.
FIG_WIDTH_IN = 6.85

#: Okabe–Ito colour-blind-safe palette (print friendly).
COLORS = {
    "blue": "#0072B2",
    "orange": "#E69F00",
    "green": "#009E73",
    "red": "#D55E00",
    "purple": "#CC79A7",
    "sky": "#56B4E9",
    "yellow": "#F0E442",
    "black": "#000000",
    "grey": "#7F7F7F",
}
#: Colour of the model lines when models are compared, in order.
#: (No red: red is kept for the limit lines.)
MODEL_COLORS = ("#0072B2", "#E69F00", "#009E73", "#CC79A7", "#56B4E9", "#555555")
LIMIT_COLOR = "#C0392B"
ENVELOPE_COLOR = "#000000"

RC_PARAMS: dict[str, Any] = {
    "svg.fonttype": "none",
    "svg.hashsalt": "eurocheck-report",
    "svg.image_inline": True,
    "font.family": "DejaVu Sans",
    "font.size": 8.0,
    "axes.titlesize": 8.5,
    "axes.titleweight": "bold",
    "axes.labelsize": 8.0,
    "axes.linewidth": 0.6,
    "axes.grid": True,
    "axes.axisbelow": True,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.prop_cycle": f"cycler('color', {list(MODEL_COLORS)!r})",
    "axes.formatter.use_mathtext": False,
    "axes.formatter.limits": (-4, 5),
    "grid.color": "#d0d0d0",
    "grid.linewidth": 0.4,
    "xtick.labelsize": 7.5,
    "ytick.labelsize": 7.5,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "legend.fontsize": 7.0,
    "legend.frameon": False,
    "legend.handlelength": 1.8,
    "lines.linewidth": 1.1,
    "lines.markersize": 4.0,
    "figure.dpi": 100,
    "savefig.dpi": 100,
    "path.simplify": True,
    "path.simplify_threshold": 0.5,
    "mathtext.fontset": "dejavusans",
}

#: SVG metadata: no creation date, so the bytes do not change from run to run.
SVG_METADATA = {"Date": None, "Creator": "eurocheck report"}

_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def is_number(x: Any) -> bool:
    """True for a finite int/float (not bool)."""
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def fmt(x: Any, sig: int = 3, none: str = "—") -> str:
    """Format a value for a table: ``sig`` significant digits, ``a × 10ⁿ`` when large/small.

    Strings pass through; ``None`` and non-finite floats print as ``none``.
    """
    if x is None:
        return none
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return f"{x:d}"
    if isinstance(x, float):
        if not math.isfinite(x):
            return none
        if x == 0:
            return "0"
        ax = abs(x)
        if 1e-3 <= ax < 1e6:
            s = f"{x:.{sig}g}"
            if "e" in s:  # e.g. 1e+03 from .3g of 999.9
                s = f"{x:.0f}"
            return s
        exp = math.floor(math.log10(ax))
        mant = x / 10**exp
        if round(abs(mant), sig - 1) >= 10:
            mant /= 10
            exp += 1
        return f"{mant:.{sig - 1}f} × 10{str(exp).translate(_SUPERSCRIPT)}"
    return str(x)


def fmt_fixed(x: Any, digits: int = 1, none: str = "—") -> str:
    """Format with a fixed number of decimals (speeds, lengths)."""
    if not is_number(x):
        return none if x is None or isinstance(x, float) else str(x)
    return f"{x:.{digits}f}"
