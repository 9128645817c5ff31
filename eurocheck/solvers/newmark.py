"""Direct time integration of the full FE beam under moving forces (Newmark average
acceleration), an independent reference for the modal moving-force solver.

Newmark (1959), constant average acceleration (γ = 1/2, β = 1/4): unconditionally stable, no
numerical damping, period error ≈ (ω dt)² / 12. Damping is Rayleigh, C = a0 M + a1 K. Loads are
the consistent nodal forces of each axle (Hermite shape functions) at the end of each step.
This is slow (one sparse solve per step) and meant for tests.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse.linalg as spla

from eurocheck.structure.beam import BeamModel, hermite
from eurocheck.trains.train import Train

__all__ = ["NewmarkResult", "newmark_moving_force", "rayleigh_coefficients", "rayleigh_zeta"]


@dataclass
class NewmarkResult:
    """Time histories at the points (upward positive)."""

    t_s: np.ndarray
    points_m: np.ndarray
    disp_m: np.ndarray  # (n_t, n_points)
    acc_ms2: np.ndarray  # (n_t, n_points)


def rayleigh_coefficients(f1_hz: float, f2_hz: float, zeta: float) -> tuple[float, float]:
    """(a0, a1) of C = a0 M + a1 K giving damping ratio ``zeta`` at f1 and f2 [Hz]."""
    w1, w2 = 2 * math.pi * f1_hz, 2 * math.pi * f2_hz
    return 2 * zeta * w1 * w2 / (w1 + w2), 2 * zeta / (w1 + w2)


def rayleigh_zeta(a0: float, a1: float, f_hz: np.ndarray) -> np.ndarray:
    """Damping ratio of Rayleigh damping at frequencies f [Hz]: (a0/ω + a1 ω) / 2."""
    w = 2 * math.pi * np.asarray(f_hz, dtype=float)
    return 0.5 * (a0 / w + a1 * w)


def newmark_moving_force(
    beam: BeamModel,
    train: Train,
    speed_ms: float,
    dt_s: float,
    points_m: np.ndarray,
    rayleigh: tuple[float, float] = (0.0, 0.0),
    t_end_s: float | None = None,
) -> NewmarkResult:
    """Integrate M u'' + C u' + K u = f(t) for a train crossing at constant speed.

    Parameters
    ----------
    beam
        The assembled model.
    train
        Axle positions [m] and loads [N] (downward).
    speed_ms
        Speed [m/s].
    dt_s
        Time step [s].
    points_m
        Output points [m].
    rayleigh
        (a0 [1/s], a1 [s]) of the Rayleigh damping.
    t_end_s
        End time [s]; default: until the last axle leaves.

    Returns
    -------
    NewmarkResult
    """
    if not speed_ms > 0 or not dt_s > 0:
        raise ValueError("speed and time step must be positive")
    L = beam.length_m
    a_k = train.axle_positions_m
    P = train.axle_loads_n
    if t_end_s is None:
        t_end_s = (L + train.length_m) / speed_ms
    n = math.ceil(t_end_s / dt_s)
    M, K = beam.M.tocsc(), beam.K.tocsc()
    a0, a1 = rayleigh
    C = (a0 * M + a1 * K).tocsc()
    gam, bet = 0.5, 0.25
    keff = (K + (gam / (bet * dt_s)) * C + (1.0 / (bet * dt_s**2)) * M).tocsc()
    lu = spla.splu(keff)
    nfull = beam.n_full_dofs
    free = beam.free_dofs
    Nw = beam.interpolation_matrix(np.asarray(points_m, dtype=float))[:, :]

    def load(t: float) -> np.ndarray:
        x = speed_ms * t - a_k
        on = (x >= 0) & (x <= L)
        f = np.zeros(nfull)
        if on.any():
            e, s = beam.locate(x[on])
            shp = hermite(s, beam.element_lengths_m[e])
            np.add.at(f, beam.element_dofs(e).ravel(), (-P[on][:, None] * shp).ravel())
        return f[free]

    u = np.zeros(free.size)
    v = np.zeros(free.size)
    f0 = load(0.0)
    acc = spla.spsolve(M, f0 - C @ v - K @ u) if np.any(f0) else np.zeros(free.size)
    disp_out = np.empty((n + 1, Nw.shape[0]))
    acc_out = np.empty_like(disp_out)
    disp_out[0] = Nw @ beam.expand(u)
    acc_out[0] = Nw @ beam.expand(acc)
    c_m = (1 / (bet * dt_s**2), 1 / (bet * dt_s), 1 / (2 * bet) - 1)
    c_c = (gam / (bet * dt_s), gam / bet - 1, dt_s * (gam / (2 * bet) - 1))
    for i in range(1, n + 1):
        f = load(i * dt_s)
        rhs = (
            f
            + M @ (c_m[0] * u + c_m[1] * v + c_m[2] * acc)
            + C @ (c_c[0] * u + c_c[1] * v + c_c[2] * acc)
        )
        u1 = lu.solve(rhs)
        a_new = c_m[0] * (u1 - u) - c_m[1] * v - c_m[2] * acc
        v = v + dt_s * ((1 - gam) * acc + gam * a_new)
        u, acc = u1, a_new
        disp_out[i] = Nw @ beam.expand(u)
        acc_out[i] = Nw @ beam.expand(acc)
    return NewmarkResult(dt_s * np.arange(n + 1), np.asarray(points_m, float), disp_out, acc_out)
