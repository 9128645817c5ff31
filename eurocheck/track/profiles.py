"""Vertical rail irregularity profiles r(x) for the TTBI solver (thesis §2.4; enter eqs. 2.2 and
2.6 through r, r' and r'').

A profile is any object with ``evaluate(x_m) -> (r, dr/dx, d²r/dx²)`` (arrays like ``x_m``; m,
-, 1/m), upward positive (a positive r lifts the wheel). ``None`` means a smooth rail.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
from scipy.interpolate import CubicSpline

__all__ = ["LinearProfile", "Profile", "SplineProfile"]


class Profile(Protocol):
    def evaluate(self, x_m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]: ...


class LinearProfile:
    """Piecewise-linear profile through the points ``(x_m, r_m)``, constant beyond them.

    The curvature is zero between the points; the slope jumps at the points are not
    represented as impulses, so this profile is exact only for massless wheels (the wheel
    inertia term ``m_w v² r''`` of eq. 2.6b vanishes) — use :class:`SplineProfile` with
    wheelset masses.

    Parameters
    ----------
    x_m
        Positions, ascending [m] (same coordinate as the train position: 0 = bridge start).
    r_m
        Irregularity at the points [m], upward positive.
    """

    def __init__(self, x_m, r_m) -> None:
        self.x = np.asarray(x_m, dtype=float)
        self.r = np.asarray(r_m, dtype=float)
        if self.x.ndim != 1 or self.x.shape != self.r.shape or np.any(np.diff(self.x) <= 0):
            raise ValueError("x_m must be ascending and match r_m")
        self.slope = np.diff(self.r) / np.diff(self.x)

    def evaluate(self, x_m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        x = np.asarray(x_m, dtype=float)
        r = np.interp(x, self.x, self.r)
        k = np.searchsorted(self.x, x, side="right") - 1
        inside = (k >= 0) & (k < self.slope.size)
        d = np.where(inside, self.slope[np.clip(k, 0, self.slope.size - 1)], 0.0)
        return r, d, np.zeros_like(r)


class SplineProfile:
    """Cubic-spline profile through sampled points (C² continuous), zero slope beyond them.

    Parameters
    ----------
    x_m, r_m
        Sample positions (ascending) [m] and irregularity [m], upward positive.
    """

    def __init__(self, x_m, r_m) -> None:
        x = np.asarray(x_m, dtype=float)
        self.x0, self.x1 = float(x[0]), float(x[-1])
        self.spline = CubicSpline(x, np.asarray(r_m, dtype=float), bc_type="natural")

    def evaluate(self, x_m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        x = np.asarray(x_m, dtype=float)
        xc = np.clip(x, self.x0, self.x1)
        inside = (x >= self.x0) & (x <= self.x1)
        return (
            self.spline(xc),
            np.where(inside, self.spline(xc, 1), 0.0),
            np.where(inside, self.spline(xc, 2), 0.0),
        )
