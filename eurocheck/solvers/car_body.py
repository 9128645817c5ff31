"""Car-body vertical acceleration at the body centres and over the bogie pivots of a TTBI
passage (EN 1990 A2.4.4.3.1 comfort; thesis Part A §2.2): the pitch of each car body is
recovered from the recorded bogie bounce with the solver's own Newmark scheme.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from eurocheck.solvers import ttbi_kernels as tk
from eurocheck.solvers.ttbi import BETA, GAMMA, TTBIResult
from eurocheck.solvers.ttbi_system import csr
from eurocheck.trains.vehicles import MultibodyVehicle, VehicleTrain, as_multibody

__all__ = [
    "CarBodyPoints",
    "car_body_frequency_hz",
    "car_body_points",
    "car_body_response",
    "max_or_nan",
]


@dataclass(frozen=True)
class CarBodyPoints:
    """Vertical acceleration of the car bodies at their centres and over their bogie pivots.

    EN 1990 A2.4.4.3.1 assesses comfort by the vertical acceleration b_v inside the coach; on a
    rigid car body in bounce and pitch it is largest away from the centre (thesis §2.2: "the
    response at the ends is therefore typically higher than at the centre"), so the points are
    the centre of every car body and every point where it rests on a bogie (its secondary
    suspensions, the bogie pivots).

    Attributes
    ----------
    names
        ``"<vehicle>:<body>"`` for a centre, ``"<vehicle>:<body> over pivot at <x> m"`` for a
        pivot (x: its offset behind the vehicle's first wheelset).
    acc_ms2
        Acceleration histories [m/s²], upward positive, (n_t × n_points).
    centre
        True for the centre points.
    """

    names: tuple[str, ...]
    acc_ms2: np.ndarray
    centre: np.ndarray


def _car_body_dofs(
    vehicle: MultibodyVehicle, m
) -> tuple[list[int], list[int], np.ndarray, np.ndarray]:
    """The car bodies (bodies that carry no wheelset), those with a pitch DOF, their DOFs
    (bounce, then pitch) and the bounce DOFs of the other bodies (the bogies)."""
    carried = {p.body for p in vehicle.primaries}
    cars = [j for j in range(len(vehicle.bodies)) if j not in carried]
    others = [j for j in range(len(vehicle.bodies)) if j in carried]
    pitched = [j for j in cars if vehicle.bodies[j].pitch_inertia_kgm2 is not None]
    # DOF order of MultibodyVehicle.matrices: every body's bounce, then its pitch if it has one
    c = np.array(
        [int(m.bounce_dofs[j]) for j in cars] + [int(m.bounce_dofs[j]) + 1 for j in pitched],
        dtype=int,
    )
    b = np.array([int(m.bounce_dofs[j]) for j in others], dtype=int)
    return cars, pitched, c, b


def car_body_frequency_hz(vehicles: VehicleTrain) -> float | None:
    """The lowest natural frequency [Hz] of the car bodies of ``vehicles`` on their secondary
    suspensions, the bogies held still (bounce and pitch; thesis §2.2: about 0.7 Hz bounce and
    1.0 Hz pitch), over every vehicle; ``None`` for a train without car bodies (SIM, wheel
    model). The run-in before the comfort evaluation is counted in its periods."""
    from scipy import linalg

    lowest: float | None = None
    for veh in vehicles.vehicles:
        mb = as_multibody(veh)
        m = mb.matrices()
        cars, _, c, _ = _car_body_dofs(mb, m)
        if not cars:
            continue
        w2 = linalg.eigh(m.K[np.ix_(c, c)], m.M[np.ix_(c, c)], eigvals_only=True)
        w2 = w2[w2 > 0]
        if w2.size:
            f = float(np.sqrt(w2.min()) / (2 * np.pi))
            lowest = f if lowest is None else min(lowest, f)
    return lowest


def car_body_response(
    vehicle: MultibodyVehicle, bogie_acc_ms2: np.ndarray, dt_s: float
) -> tuple[np.ndarray, np.ndarray] | None:
    """Bounce [m/s²] and pitch [rad/s²] accelerations of the car bodies of ``vehicle`` (the
    bodies that carry no wheelset, in order; pitch NaN for a body without a pitch DOF), each
    (n_t × n_cars), driven by the bounce accelerations of its other bodies (the bogies, in
    order), (n_t × n_bogies), starting from rest in the static equilibrium.

    The car bodies are driven only through the secondary suspensions by the bogies' bounce when
    the suspensions sit at the bogie centres (as in every vehicle of
    :mod:`eurocheck.trains.vehicles`). Their equations of motion (thesis eq. 2.1, block V) are
    integrated with the TTBI solver's own scheme (Newmark average acceleration, ``BETA`` and
    ``GAMMA`` of :mod:`eurocheck.solvers.ttbi`) under the given bogie motion, so for the bogie
    accelerations of a TTBI passage (``TTBIResult.body_acc_ms2``) at its time step this is the
    coupled solution itself.

    Returns
    -------
    (bounce, pitch) or None
        ``None`` when a car body is coupled to a bogie's pitch or to a wheelset (the bogies'
        bounce does not determine its motion), or when there is no car body with a pitch DOF.
    """
    m = vehicle.matrices()
    cars, pitched, c, b = _car_body_dofs(vehicle, m)
    if not pitched:
        return None
    rest = np.setdiff1d(np.arange(m.n_dofs), np.concatenate([c, b]))
    if np.any(m.K[np.ix_(c, rest)]) or np.any(m.C[np.ix_(c, rest)]):
        return None
    ab = np.asarray(bogie_acc_ms2, dtype=float).reshape(-1, b.size)
    n_t = ab.shape[0]
    Kb, Cb = m.K[np.ix_(c, b)], m.C[np.ix_(c, b)]
    Mc, Cc, Kc = (x[np.ix_(c, c)] for x in (m.M, m.C, m.K))
    # Newmark average acceleration is the trapezoidal rule on x = (u, u̇):
    # x_{k+1} = x_k + dt/2 (ẋ_k + ẋ_{k+1}), ẋ = A x + B p, so x_{k+1} = T x_k + G (p_k + p_{k+1})
    if (GAMMA, BETA) != (0.5, 0.25):
        raise NotImplementedError("the car-body recovery assumes average acceleration")
    nc = c.size
    Minv = np.linalg.inv(Mc)
    A = np.block([[np.zeros((nc, nc)), np.eye(nc)], [-Minv @ Kc, -Minv @ Cc]])
    lhs = np.eye(2 * nc) - 0.5 * dt_s * A
    T = np.linalg.solve(lhs, np.eye(2 * nc) + 0.5 * dt_s * A)
    G = np.linalg.solve(lhs, np.vstack([np.zeros((nc, nc)), 0.5 * dt_s * Minv]))
    if tk.HAVE_NUMBA:
        # the same steps fused over time on the nonzeros of the matrices (the car bodies of a
        # vehicle are uncoupled: T is block diagonal); the sums in another order
        out = np.empty((n_t, nc))
        mats = (Kb, Cb, G, T, Cc, Kc, Minv)
        _car_body_numba(ab, dt_s, 0.5 * dt_s, 0.25 * dt_s**2, *(a for x in mats for a in csr(x)),
                        out)  # fmt: skip
    else:
        # bogie motion from its accelerations by the Newmark average-acceleration updates
        # (v_{k+1} = v_k + dt/2 (a_k + a_{k+1}); u_{k+1} = u_k + dt v_k + dt²/4 (a_k + a_{k+1}))
        da = ab[1:] + ab[:-1]
        vb = np.vstack([np.zeros((1, b.size)), np.cumsum(0.5 * dt_s * da, axis=0)])
        ub = np.vstack(
            [np.zeros((1, b.size)), np.cumsum(dt_s * vb[:-1] + 0.25 * dt_s**2 * da, axis=0)]
        )
        p = -(ub @ Kb.T + vb @ Cb.T)
        Gq = (p[:-1] + p[1:]) @ G.T
        x = np.zeros((n_t, 2 * nc))
        state = np.zeros(2 * nc)
        for k in range(1, n_t):
            state = T @ state + Gq[k - 1]
            x[k] = state
        out = (p - x[:, nc:] @ Cc.T - x[:, :nc] @ Kc.T) @ Minv.T  # M ü = p − C u̇ − K u
    pitch = np.full((n_t, len(cars)), np.nan)
    for i, j in enumerate(pitched):
        pitch[:, cars.index(j)] = out[:, len(cars) + i]
    return out[:, : len(cars)], pitch


if tk.HAVE_NUMBA:
    import numba

    @numba.njit(cache=True, nogil=True)
    def _csr_row(ip, ix, dv, i, x):  # pragma: no cover - compiled
        s = 0.0
        for q in range(ip[i], ip[i + 1]):
            s += dv[q] * x[ix[q]]
        return s

    @numba.njit(cache=True, nogil=True)
    def _car_body_numba(
        ab, dt, c1, c2, kp, ki, kd, cp, ci, cd, gp, gi, gd, tp, ti, td, ccp, cci, ccd,
        kcp, kci, kcd, mp, mi, md, out,
    ):  # fmt: skip  # pragma: no cover - compiled
        """``car_body_response`` step by step: the bogie motion (the updates of its cumulative
        sums, in their order), the load p, the state x, the accelerations ``out``."""
        nb = ab.shape[1]
        nc = out.shape[1]
        ub = np.zeros(nb)
        vb = np.zeros(nb)
        p_old = np.zeros(nc)
        p = np.zeros(nc)
        q = np.empty(nc)
        x = np.zeros(2 * nc)
        xn = np.empty(2 * nc)
        if ab.shape[0]:
            for i in range(nc):
                out[0, i] = 0.0
        for k in range(1, ab.shape[0]):
            for j in range(nb):
                da = ab[k, j] + ab[k - 1, j]
                ub[j] = ub[j] + (dt * vb[j] + c2 * da)
                vb[j] = vb[j] + c1 * da
            for i in range(nc):
                p_old[i] = p[i]
                p[i] = -(_csr_row(kp, ki, kd, i, ub) + _csr_row(cp, ci, cd, i, vb))
                q[i] = p_old[i] + p[i]
            for i in range(2 * nc):
                xn[i] = _csr_row(tp, ti, td, i, x) + _csr_row(gp, gi, gd, i, q)
            for i in range(2 * nc):
                x[i] = xn[i]
            for i in range(nc):
                q[i] = p[i] - _csr_row(ccp, cci, ccd, i, x[nc:]) - _csr_row(kcp, kci, kcd, i, x)
            for i in range(nc):
                out[k, i] = _csr_row(mp, mi, md, i, q)


def car_body_points(r: TTBIResult, vehicles: VehicleTrain) -> CarBodyPoints:
    """The car-body acceleration at the centres and over the bogie pivots of every car body of
    one passage: ``z̈ − θ̈ (x_pivot − x_centre)`` (the sign convention of
    :mod:`eurocheck.trains.vehicles`), θ̈ from :func:`car_body_response` under the recorded
    bogie bounce. A vehicle whose car-body pitch cannot be recovered keeps its centre points
    only; a vehicle without car bodies (SIM, wheel model) gives none.

    Raises
    ------
    RuntimeError
        If the recomputed car-body bounce differs from the recorded one by more than 1e-6 of
        its peak, or 1e-6 m/s² if the peak is below 1 m/s² (the recovered pitch would not be
        the passage's).
    """
    dt = float(r.t_s[1] - r.t_s[0]) if r.t_s.size > 1 else 0.0
    names: list[str] = []
    cols: list[np.ndarray] = []
    centre: list[bool] = []
    col0 = 0
    for k, veh in enumerate(vehicles.vehicles):
        mb = as_multibody(veh)
        nb = len(mb.bodies)
        block = r.body_acc_ms2[:, col0 : col0 + nb]
        if tuple(r.body_names[col0 : col0 + nb]) != tuple(f"{k}:{b.name}" for b in mb.bodies):
            raise ValueError("the TTBI result is not of these vehicles")
        col0 += nb
        carried = {p.body for p in mb.primaries}
        cars = [j for j in range(nb) if j not in carried]
        others = [j for j in range(nb) if j in carried]
        got = car_body_response(mb, block[:, others], dt) if cars and dt > 0 else None
        pitch = None
        if got is not None:
            bounce, pitch = got
            # 1e-6 of the peak, but not below 1e-6 m/s²: far under any comfort level, and
            # above the rounding of a near-motionless car body (a rigid short deck)
            scale = max(float(np.abs(block[:, cars]).max()), 1.0)
            if np.abs(bounce - block[:, cars]).max() > 1e-6 * scale:
                raise RuntimeError(
                    f"{mb.name}: the car-body motion recomputed from the bogies does not match "
                    "the TTBI solution"
                )
        for i, j in enumerate(cars):
            body = mb.bodies[j]
            names.append(f"{k}:{body.name}")
            cols.append(block[:, j])
            centre.append(True)
            if pitch is None or np.isnan(pitch[0, i]):
                continue
            at = sorted({s.offset_m for s in mb.suspensions if j in (s.upper, s.lower)})
            for o in at:
                names.append(f"{k}:{body.name} over pivot at {o:.2f} m")
                cols.append(block[:, j] - pitch[:, i] * (o - body.offset_m))
                centre.append(False)
    n_t = r.body_acc_ms2.shape[0]
    return CarBodyPoints(
        tuple(names),
        np.column_stack(cols) if cols else np.zeros((n_t, 0)),
        np.array(centre, dtype=bool),
    )


def max_or_nan(values: np.ndarray) -> float:
    return float(values.max()) if values.size else math.nan
