"""Speed grids for the moving-force sweep and resonant speeds (EN 1991-2 eq. (6.9)).

The numbers of the standard (the speed range, ``i_max``) come in as arguments from ``rules/``.
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence

import numpy as np

__all__ = ["MIN_SPACING_MS", "REFINE_BAND", "resonant_speeds", "speed_grid"]

#: Default relative half-width of the refined band around a resonant speed. A resonance peak
#: built up by N regularly spaced axle groups has a relative width of about 1/N in speed (plus
#: 2 ζ from damping); for the HSLM-A trains (N = 11..18 coaches) that is 5 to 9 %, so refining
#: ±3 % of v_i at <= ``refine_step_ms`` puts several points on the top of every peak.
REFINE_BAND = 0.03
#: Smallest spacing of two speeds of a grid [m/s]: 0.1 km/h. Refinement bands around nearby
#: resonances (v_i = n_j λ / i for several modes, coach lengths and i) overlap with offsets that
#: are not multiples of the refinement step, so without a floor a sweep holds pairs of speeds a
#: few 1e-5 km/h apart — the same passage computed twice, and rows that print identically. At
#: 0.1 km/h the response changes by far less than its convergence tolerance (a resonance peak
#: is several km/h wide, ``REFINE_BAND``), and speeds printed to 6 significant figures in km/h
#: (0.001 km/h below 1000 km/h) stay distinct.
MIN_SPACING_MS = 0.1 / 3.6


def speed_grid(
    v_min_ms: float,
    v_max_ms: float,
    step_ms: float,
    resonant_ms: Sequence[float] = (),
    refine_step_ms: float = 1 / 3.6,
    refine_halfwidth_ms: float | None = None,
    min_spacing_ms: float = MIN_SPACING_MS,
) -> np.ndarray:
    """A sorted speed grid [m/s], refined around resonant speeds.

    Parameters
    ----------
    v_min_ms, v_max_ms
        Range of speeds [m/s]; both ends are included.
    step_ms
        Coarse step [m/s].
    resonant_ms
        Resonant speeds [m/s]; those inside the range get a refined band.
    refine_step_ms
        Step inside the refined bands [m/s] (default 1 km/h).
    refine_halfwidth_ms
        Half-width of each band [m/s]; default ``max(step_ms, REFINE_BAND * v_i)`` (at least one
        coarse step either side, so the band always spans the coarse points around v_i).
    min_spacing_ms
        Smallest spacing of two grid speeds [m/s] (default ``MIN_SPACING_MS`` = 0.1 km/h).
        Points closer than this are merged, in order of priority: the range ends, then the
        resonant speeds (in ascending order), then the coarse and band points (ascending).

    Returns
    -------
    numpy.ndarray
        Ascending speeds, every two at least ``min_spacing_ms`` apart (unless the whole range
        is shorter). Both ends are grid points; every resonant speed inside the range is a grid
        point or lies within ``min_spacing_ms`` of an end or of a lower resonant speed that is.
    """
    if not (0 < v_min_ms <= v_max_ms) or not np.isfinite(v_max_ms):
        raise ValueError(f"need 0 < v_min <= v_max, got {v_min_ms}, {v_max_ms} m/s")
    if not step_ms > 0 or not refine_step_ms > 0:
        raise ValueError("speed steps must be positive")
    if not min_spacing_ms >= 0:
        raise ValueError(f"min_spacing_ms must be >= 0, got {min_spacing_ms}")
    n = max(1, int(np.ceil((v_max_ms - v_min_ms) / step_ms - 1e-9)))
    parts = [np.linspace(v_min_ms, v_max_ms, n + 1) if v_max_ms > v_min_ms else [v_min_ms]]
    anchors = [float(v_min_ms), float(v_max_ms)]
    for vi in sorted(float(v) for v in resonant_ms):
        if not (v_min_ms <= vi <= v_max_ms):
            continue
        anchors.append(vi)
        hw = max(step_ms, REFINE_BAND * vi) if refine_halfwidth_ms is None else refine_halfwidth_ms
        k = int(np.ceil(hw / refine_step_ms - 1e-9))
        band = vi + refine_step_ms * np.arange(-k, k + 1)
        parts.append(band[(band >= v_min_ms) & (band <= v_max_ms)])
    others = np.unique(np.concatenate([np.asarray(p, dtype=float) for p in parts]))
    # Merge points closer than the minimum spacing, the ends and the resonances first.
    tol = max(min_spacing_ms * (1 - 1e-9), 1e-9)
    kept: list[float] = []
    for v in [*anchors, *others.tolist()]:
        i = bisect.bisect_left(kept, v)
        if (i < len(kept) and kept[i] - v < tol) or (i > 0 and v - kept[i - 1] < tol):
            continue
        kept.insert(i, v)
    if v_max_ms > v_min_ms and kept[-1] != v_max_ms:  # a range shorter than the spacing
        kept.append(float(v_max_ms))
    return np.asarray(kept, dtype=float)


def resonant_speeds(
    frequencies_hz: Sequence[float],
    spacings_m: Sequence[float],
    i_max: int,
    v_min_ms: float,
    v_max_ms: float,
) -> list[dict]:
    """EN 1991-2 eq. (6.9): resonant speeds v_i = n_j λ / i.

    Parameters
    ----------
    frequencies_hz
        Natural frequencies n_j considered [Hz].
    spacings_m
        Regular spacings λ of axle groups [m] (e.g. the coach length D).
    i_max
        Largest i (from the rules).
    v_min_ms, v_max_ms
        Keep speeds inside this range [m/s].

    Returns
    -------
    list of dict
        ``{"speed_ms", "frequency_hz", "spacing_m", "i"}``, sorted by speed.
    """
    if i_max < 1:
        raise ValueError(f"i_max must be >= 1, got {i_max}")
    out = []
    for f in frequencies_hz:
        for lam in spacings_m:
            for i in range(1, int(i_max) + 1):
                v = float(f) * float(lam) / i
                if v_min_ms - 1e-12 <= v <= v_max_ms + 1e-12:
                    out.append(
                        {"speed_ms": v, "frequency_hz": float(f), "spacing_m": float(lam), "i": i}
                    )
    return sorted(out, key=lambda d: (d["speed_ms"], d["frequency_hz"], d["spacing_m"]))
