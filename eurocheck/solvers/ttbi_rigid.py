"""Rigid wheel–rail contact of the TTBI solver (:mod:`eurocheck.solvers.ttbi`): thesis
§2.1.1, eqs. (2.2)–(2.6). The wheelset DOFs are eliminated by the contact constraint; the
static start, the wheel terms of the effective matrix, the Woodbury (or refactorised ``splu``)
step and the time march in numpy or in the fused numba kernel.
"""

from __future__ import annotations

import copy
import dataclasses
import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from eurocheck.solvers import ttbi_kernels as tk
from eurocheck.solvers.ttbi_system import (
    Histories,
    Passage,
    TrackFactor,
    TTBIResult,
    csr,
    diag_blocks,
    passage_info,
    passage_result,
    reordered,
    use_kernels,
)

__all__ = ["rigid_passage"]


def _wheel_rows(
    N0: np.ndarray,
    N1: np.ndarray,
    N2: np.ndarray,
    v: float,
    kp: np.ndarray,
    cp: np.ndarray,
    mw: np.ndarray,
    a0: float,
    a1: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rows of the wheel terms of ``K + a0 M + a1 C`` (eqs. 2.4, 2.5): rail–rail ``Nᵀ g``,
    rail–vehicle ``Nᵀ (a N_V)``, vehicle–rail ``N_Vᵀ h``. ``a0 = a1 = 0`` gives K."""
    g = (
        (kp + a1 * cp + a0 * mw)[:, None] * N0
        + (v * (cp + 2 * a1 * mw))[:, None] * N1
        + (mw * v * v)[:, None] * N2
    )
    a = -(kp + a1 * cp)
    h = a[:, None] * N0 - (cp * v)[:, None] * N1
    return g, a, h


def _assemble_wheels(
    n_v: int,
    n: int,
    dofs: np.ndarray,
    N0: np.ndarray,
    NV: np.ndarray,
    g: np.ndarray,
    a: np.ndarray,
    h: np.ndarray,
) -> sp.csc_matrix:
    """The wheel terms as a sparse (n × n) matrix (structure DOFs offset by ``n_v``)."""
    nw = dofs.shape[0]
    if nw == 0:
        return sp.csc_matrix((n, n))
    d = dofs + n_v
    vdofs = np.arange(n_v)
    r_rr = np.repeat(d, 4, axis=1).ravel()
    c_rr = np.tile(d, (1, 4)).ravel()
    v_rr = (N0[:, :, None] * g[:, None, :]).ravel()
    r_rv = np.repeat(d, n_v, axis=1).ravel()
    c_rv = np.tile(vdofs, (nw, 4)).ravel()
    v_rv = (N0[:, :, None] * (a[:, None] * NV)[:, None, :]).ravel()
    r_vr = np.repeat(np.tile(vdofs, (nw, 1)), 4, axis=1).ravel()
    c_vr = np.tile(d, (1, n_v)).ravel()
    v_vr = (NV[:, :, None] * h[:, None, :]).ravel()
    return sp.coo_matrix(
        (
            np.concatenate([v_rr, v_rv, v_vr]),
            (np.concatenate([r_rr, r_rv, r_vr]), np.concatenate([c_rr, c_rv, c_vr])),
        ),
        shape=(n, n),
    ).tocsc()


@dataclass
class _RigidVehicle:
    """The vehicle side of rigid contact: wheel constants, the body load and the inverse of the
    vehicle block of the effective matrix with its products with ``N_Vᵀ``."""

    kp: np.ndarray
    cp: np.ndarray
    mw: np.ndarray
    fw: np.ndarray
    NV: np.ndarray
    fV_const: np.ndarray
    AVinv: np.ndarray
    AVinvNVt: np.ndarray
    NVAinvNVt: np.ndarray
    A0_full: sp.csc_matrix | None

    def rows(self, p: Passage, N0, N1, N2, a0: float, a1: float):
        return _wheel_rows(N0, N1, N2, p.speed_ms, self.kp, self.cp, self.mw, a0, a1)

    def contact_force(self, p: Passage, u, vel, acc, dofs, N0, N1, N2, r, r1, r2) -> np.ndarray:
        """``Q = m_w (ü_w + g) + F + k_p (u_w - N_V u_V) + c_p (u̇_w - N_V u̇_V)`` (compressive
        positive) with the wheel following the rail (eq. 2.2)."""
        nV, v = self.NV.shape[1], p.speed_ms
        uS, vS, aS = u[nV:], vel[nV:], acc[nV:]
        ue, ve, ae = uS[dofs], vS[dofs], aS[dofs]
        uw = np.einsum("ij,ij->i", N0, ue) + r
        uwd = np.einsum("ij,ij->i", N0, ve) + v * np.einsum("ij,ij->i", N1, ue) + v * r1
        uwdd = (
            np.einsum("ij,ij->i", N0, ae)
            + 2 * v * np.einsum("ij,ij->i", N1, ve)
            + v * v * np.einsum("ij,ij->i", N2, ue)
            + v * v * r2
        )
        return (
            self.mw * (uwdd + p.gravity_m_s2)
            + self.fw
            + self.kp * (uw - self.NV @ u[:nV])
            + self.cp * (uwd - self.NV @ vel[:nV])
        )


def _rigid_loads(p: Passage, r, r1, r2) -> tuple[np.ndarray, np.ndarray]:
    """Wheel loads of eq. (2.6) (gravity of the wheelsets included): per-wheel rail
    coefficient (times N) and the vehicle load vector."""
    tm, v, g = p.tm, p.speed_ms, p.gravity_m_s2
    kp, cp, mw = tm.kp_n_m, tm.cp_ns_m, tm.wheel_mass_kg
    fT = -(mw * g + tm.applied_loads_n + mw * v * v * r2 + kp * r + cp * v * r1)
    fV = tm.gravity_n + tm.wheel_rows.T @ (kp * r + cp * v * r1)
    return fT, fV


def _rigid_static(p: Passage) -> np.ndarray:
    """Static equilibrium at the start (eq. 2.3 with ü = u̇ = 0), the wheels on the rail."""
    tm, S = p.tm, p.S
    nV = tm.n_dofs
    n = nV + S.n_dofs
    NV = tm.wheel_rows
    on, dofs, N0, N1, N2, r, r1, r2 = p.wheels.at(0)
    g, a, h = _wheel_rows(N0, N1, N2, p.speed_ms, tm.kp_n_m, tm.cp_ns_m, tm.wheel_mass_kg, 0.0, 0.0)
    K0 = sp.block_diag((sp.csc_matrix(tm.K), S.K), format="csc") + _assemble_wheels(
        nV, n, dofs[on], N0[on], NV[on], g[on], a[on], h[on]
    )
    fT, fV = _rigid_loads(p, r, r1, r2)
    F = np.zeros(n)
    F[:nV] = fV
    np.add.at(F, nV + dofs, N0 * fT[:, None])
    return spla.splu(K0, permc_spec="COLAMD").solve(F)


def _rigid_vehicle(p: Passage, AS: sp.csc_matrix) -> _RigidVehicle:
    tm, nm = p.tm, p.nm
    nV = tm.n_dofs
    AV = tm.K + nm.a0 * tm.M + nm.a1 * tm.C
    AVinv = np.linalg.inv(AV) if nV else np.zeros((0, 0))
    AVinvNVt = AVinv @ tm.wheel_rows.T  # (nV × nw)
    A0_full = sp.block_diag((sp.csc_matrix(AV), AS), format="csc") if p.method == "splu" else None
    return _RigidVehicle(
        kp=tm.kp_n_m,
        cp=tm.cp_ns_m,
        mw=tm.wheel_mass_kg,
        fw=tm.applied_loads_n,
        NV=tm.wheel_rows,
        fV_const=tm.gravity_n,
        AVinv=AVinv,
        AVinvNVt=AVinvNVt,
        NVAinvNVt=tm.wheel_rows @ AVinvNVt,
        A0_full=A0_full,
    )


def _rigid_rhs(p: Passage, rv: _RigidVehicle, f: TrackFactor, A, B, dofs, N0, N1, r, r1, r2):
    """Right-hand side of the step: inertia and damping of the predictors, the wheel terms
    (eqs. 2.4–2.6) on the rail and the vehicle."""
    tm, v = p.tm, p.speed_ms
    nV = tm.n_dofs
    fT, fV = _rigid_loads(p, r, r1, r2)
    AT, BT = A[nV:], B[nV:]
    BVw = rv.NV @ B[:nV]
    Ae, Be = AT[dofs], BT[dofs]
    # rail coefficient of every wheel: M_w A + C_w B + C_TV B_V + f_T (all times Nᵀ)
    coef = (
        rv.mw * np.einsum("ij,ij->i", N0, Ae)
        + np.einsum("ij,ij->i", rv.cp[:, None] * N0 + (2 * rv.mw * v)[:, None] * N1, Be)
        - rv.cp * BVw
        + fT
    )
    b = np.empty(nV + p.S.n_dofs)
    b[:nV] = fV + tm.M @ A[:nV] + tm.C @ B[:nV] - rv.NV.T @ (rv.cp * np.einsum("ij,ij->i", N0, Be))
    b[nV:] = f.MS @ AT + f.CS @ BT
    np.add.at(b, nV + dofs, N0 * coef[:, None])
    return b


def _rigid_solve_woodbury(rv: _RigidVehicle, f: TrackFactor, b, on, dofs, N0, g, a, h):
    """``(A0 + U Wᵀ)⁻¹ b`` by Sherman–Morrison–Woodbury with the wheels on the rail."""
    nV = rv.NV.shape[1]
    yV = rv.AVinv @ b[:nV]
    yS = f.solver.solve(b[nV:])
    act = np.nonzero(on)[0]
    na = act.size
    if na:
        D = dofs[act].ravel()
        Gdd = f.cache.block(D)  # A_S⁻¹ at the contact DOFs (4na × 4na)
        NT = diag_blocks(N0[act], rows=False)
        Grow = diag_blocks(g[act], rows=True)
        Hrow = diag_blocks(h[act], rows=True)
        ZrD = Gdd @ NT
        cap = np.eye(2 * na)
        cap[:na, :na] += Grow @ ZrD
        cap[:na, na:] = a[act][:, None] * rv.NVAinvNVt[np.ix_(act, act)]
        cap[na:, :na] = Hrow @ ZrD
        yD = yS[D]
        rhs = np.concatenate([a[act] * (rv.NV[act] @ yV) + Grow @ yD, Hrow @ yD])
        sol = np.linalg.solve(cap, rhs)
        yV = yV - rv.AVinvNVt[:, act] @ sol[na:]
        # x_S = A_S⁻¹ (b_S - U_S s_r): a second solve instead of stored columns
        bS = b[nV:].copy()
        np.add.at(bS, D, -(NT @ sol[:na]))
        yS = f.solver.solve(bS)
    return np.concatenate([yV, yS]), dofs[act]


def _rigid_march_numpy(p: Passage, rv: _RigidVehicle, f: TrackFactor, hist: Histories, u):
    """The time march of rigid contact in numpy (Woodbury or refactorised ``splu``)."""
    nm, nV = p.nm, p.tm.n_dofs
    vel = np.zeros_like(u)
    acc = np.zeros_like(u)
    for k in range(1, p.t_s.size):
        A, B = nm.predict(u, vel, acc)
        on, dofs, N0, N1, N2, r, r1, r2 = p.wheels.at(k)
        b = _rigid_rhs(p, rv, f, A, B, dofs, N0, N1, r, r1, r2)
        g, a, h = rv.rows(p, N0, N1, N2, nm.a0, nm.a1)
        if p.method == "splu":
            n = b.size
            Aeff = rv.A0_full + _assemble_wheels(nV, n, dofs[on], N0[on], rv.NV[on], g[on], a[on],
                                                 h[on])  # fmt: skip
            u_new = spla.splu(Aeff.tocsc(), permc_spec="MMD_AT_PLUS_A").solve(b)
        else:
            u_new, on_dofs = _rigid_solve_woodbury(rv, f, b, on, dofs, N0, g, a, h)
            f.drop_behind(k, on_dofs)
        vel, acc = nm.correct(u_new, A, B)
        u = u_new
        Q = rv.contact_force(p, u, vel, acc, dofs, N0, N1, N2, r, r1, r2)
        hist.record(k, p, nV, u, acc, Q)


def _rigid_march_kernel(p, rv: _RigidVehicle, f: TrackFactor, hist: Histories, u) -> None:
    """The time march of rigid contact in the fused numba kernel."""
    tm, nm = p.tm, p.nm
    nV, nw = tm.n_dofs, tm.n_wheels
    n = u.size
    stats = np.zeros(3, dtype=np.int64)
    (u, vel, acc), (Mc, Cc, Pc) = reordered(
        f.solver, nV, (u, np.zeros(n), np.zeros(n)), (f.MS, f.CS, p.deck_rows)
    )
    c = np.ascontiguousarray
    head = (u, vel, acc, *nm.scalars, p.speed_ms, float(p.gravity_m_s2),
            *csr(tm.M), *csr(tm.C), c(rv.fV_const, dtype=float),
            *csr(rv.NV), c(rv.kp, dtype=float), c(rv.cp, dtype=float),
            c(rv.mw, dtype=float), c(rv.fw, dtype=float), *csr(rv.AVinv),
            c(rv.AVinvNVt).reshape(nV, nw), c(rv.NVAinvNVt).reshape(nw, nw), *Mc, *Cc)  # fmt: skip
    tail = (*Pc, hist.body_dofs.astype(np.int64), *hist.kernel_arrays)
    f.march(tk.rigid_march, p, nw, head, tail, stats, p.wheels.block)


#: The factorised track–bridge blocks of this process for the fused kernel, by content (every
#: speed of a train and every train of a bridge builds the same block with the same time step):
#: key → factor. The kernel reads the factor and writes no more than the count of computed
#: columns (kept on a copy of the column cache per passage); the numpy path fills its column
#: cache, so it factorises every passage.
_FACTORS: dict[tuple, TrackFactor] = {}


def _track_factor(p: Passage) -> TrackFactor:
    """``TrackFactor.of(p.S, p.nm)``, computed once per content of the block for the kernel."""
    if not (tk.HAVE_NUMBA and p.method == "woodbury"):
        return TrackFactor.of(p.S, p.nm)
    S, nm = p.S, p.nm
    mats = (m.tocsc() for m in (S.K, S.M, S.C))
    key = (
        nm.a0,
        nm.a1,
        S.rail.dof_index.tobytes(),
        *(hash((m.indptr.tobytes(), m.indices.tobytes(), m.data.tobytes())) for m in mats),
    )
    f = _FACTORS.get(key)
    if f is None:
        f = TrackFactor.of(S, nm)
        if not use_kernels(p.method, f.solver):
            return f
        _FACTORS[key] = f
        while len(_FACTORS) > 4:
            _FACTORS.pop(next(iter(_FACTORS)))
    return dataclasses.replace(f, cache=copy.copy(f.cache))


def rigid_passage(p: Passage) -> TTBIResult:
    """Time integration with rigid contact: the wheelset DOFs eliminated (eq. 2.2)."""
    nV = p.tm.n_dofs
    t_f0 = time.perf_counter()
    u = _rigid_static(p)
    f = _track_factor(p)
    t_fact = time.perf_counter() - t_f0
    rv = _rigid_vehicle(p, f.AS)
    hist = Histories.empty(p.tm, p.t_s.size, p.deck_rows.shape[0])
    zero = np.zeros_like(u)
    _, dofs, N0, N1, N2, r, r1, r2 = p.wheels.at(0)
    hist.record(0, p, nV, u, zero, rv.contact_force(p, u, zero, zero, dofs, N0, N1, N2, r, r1, r2))
    t_loop0 = time.perf_counter()
    if use_kernels(p.method, f.solver):
        _rigid_march_kernel(p, rv, f, hist, u)
    else:
        _rigid_march_numpy(p, rv, f, hist, u)
    t_loop = time.perf_counter() - t_loop0
    # Rigid contact cannot lose contact: tension is flagged, the solution is unchanged
    # (as TTB-2D); a Hertz contact with loss (thesis §2.1.2) is the remedy.
    extra = {"contact_tension": bool((hist.Q < 0).any())}
    info = passage_info(p, {"contact": "rigid"}, f, t_fact, t_loop, nV, extra)
    return passage_result(p, hist, info)
