"""Linearised Hertz wheel–rail contact with contact loss of the TTBI solver
(:mod:`eurocheck.solvers.ttbi`): thesis §2.1.2, eqs. (2.7)–(2.13), Figure 2.3. The contact
constants, the vehicle with its wheelset DOFs, the static start, the contact-set iteration of
a step (Woodbury or refactorised ``splu``) and the time march in numpy or in the fused numba
kernel.
"""

from __future__ import annotations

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
from eurocheck.trains.vehicles import TrainMatrices

__all__ = ["HertzContact", "hertz_passage", "hertz_passages", "shared_system"]


@dataclass(frozen=True)
class HertzContact:
    """Wheel–rail Hertz contact constants: thesis §2.1.2, eqs. (2.7)–(2.8).

    ``Q = C_H δ^(3/2)`` with ``C_H = 2 E (R_w R_r)^(1/4) / (3 (1 - ν²))`` (eq. 2.7), linearised at
    the static wheel load ``Q0``: ``k_C = 3/2 Q0^(1/3) C_H^(2/3)`` (eq. 2.8, after Dinh et al.
    2009). The thesis states the formula, not the values; the defaults are assumptions:

    * ``E = 2.1e11 Pa``, ``ν = 0.3``: the steel constants of EN 1993-1-1 §3.2.6, taken for the
      wheel and rail steel (assumption).
    * ``R_w = 0.46 m``: a 920 mm nominal wheel diameter (assumption, a common high-speed wheel).
    * ``R_r = 0.30 m``: the 300 mm crown radius of the 60E1 (UIC 60) rail head (assumption).

    With these, ``C_H = 9.38e10 N/m^1.5``: ``Q = 487 kN`` at ``δ = 0.3 mm``, as the curve of thesis
    Figure 2.2 (0–500 kN over 0–0.3 mm), and ``k_C = 1.44e9 N/m`` per wheel at 100 kN.

    Parameters
    ----------
    youngs_modulus_pa, poisson_ratio
        Wheel and rail steel [Pa], [-].
    wheel_radius_m, rail_radius_m
        Rolling radius of the wheel and transverse radius of the rail head [m].
    wheels_per_wheelset
        Wheel–rail contacts lumped in one wheelset of the 2D model (2: both rails together,
        as the track models of :mod:`eurocheck.track`); the wheelset load is shared equally.
    """

    youngs_modulus_pa: float = 2.1e11
    poisson_ratio: float = 0.3
    wheel_radius_m: float = 0.46
    rail_radius_m: float = 0.30
    wheels_per_wheelset: int = 2

    @property
    def hertz_constant(self) -> float:
        """``C_H`` of eq. (2.7) [N/m^1.5]."""
        e, nu = self.youngs_modulus_pa, self.poisson_ratio
        return 2 * e * (self.wheel_radius_m * self.rail_radius_m) ** 0.25 / (3 * (1 - nu * nu))

    def wheelset_stiffness_n_m(self, wheelset_load_n: np.ndarray) -> np.ndarray:
        """Linearised contact stiffness of a wheelset, eq. (2.8) per wheel at its share of the
        static wheelset load, times the wheels of the wheelset [N/m]."""
        q = np.asarray(wheelset_load_n, dtype=float) / self.wheels_per_wheelset
        if np.any(q <= 0):
            raise ValueError("Hertz contact needs positive static wheel loads")
        return self.wheels_per_wheelset * 1.5 * np.cbrt(q) * self.hertz_constant ** (2.0 / 3.0)


def _vehicle_with_wheelsets(
    tm: TrainMatrices, gravity_m_s2: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """M, C, K and gravity load of the bodies *and* the wheelsets (thesis §2.1.2: with Hertz
    contact "both the DOFs of the suspended vehicle bodies and the wheel DOFs are included in
    the vehicle part of the matrices"). Wheelset DOFs follow the body DOFs, front first."""
    nb, nw = tm.n_dofs, tm.n_wheels
    n = nb + nw
    NV = tm.wheel_rows
    M = np.zeros((n, n))
    M[:nb, :nb] = tm.M
    M[nb:, nb:] = np.diag(tm.wheel_mass_kg)
    mats = []
    for body, coef in ((tm.K, tm.kp_n_m), (tm.C, tm.cp_ns_m)):
        X = np.zeros((n, n))
        X[:nb, :nb] = body  # already holds N_Vᵀ k_p N_V
        X[:nb, nb:] = -NV.T * coef[None, :]
        X[nb:, :nb] = -coef[:, None] * NV
        X[nb:, nb:] = np.diag(coef)
        mats.append(X)
    f = np.concatenate([tm.gravity_n, -(tm.wheel_mass_kg * gravity_m_s2 + tm.applied_loads_n)])
    return M, mats[1], mats[0], f


def _assemble_contacts(
    n: int, nv: int, wdof: np.ndarray, dofs: np.ndarray, N0: np.ndarray, k: np.ndarray
) -> sp.csc_matrix:
    """``Σ k_C d dᵀ`` with ``d = e_wheel - Nᵀ`` (eqs. 2.11–2.12) as a sparse (n × n) matrix;
    ``wdof`` the wheelset DOFs, ``dofs`` / ``N0`` the rail element DOFs and shape functions
    (structure DOFs offset by ``nv``)."""
    if wdof.size == 0:
        return sp.csc_matrix((n, n))
    idx = np.column_stack([wdof, nv + dofs])  # (na × 5)
    coef = np.column_stack([np.ones(wdof.size), -N0])
    rows = np.repeat(idx, 5, axis=1).ravel()
    cols = np.tile(idx, (1, 5)).ravel()
    vals = (k[:, None, None] * coef[:, :, None] * coef[:, None, :]).ravel()
    return sp.coo_matrix((vals, (rows, cols)), shape=(n, n)).tocsc()


@dataclass
class _HertzVehicle:
    """The vehicle side of Hertz contact: bodies and wheelsets (:func:`_vehicle_with_wheelsets`),
    the contact stiffness, and the inverse of the vehicle block of the effective matrix."""

    MV: np.ndarray
    CV: np.ndarray
    KV: np.ndarray
    fV0: np.ndarray
    kc: np.ndarray
    wdof: np.ndarray
    AVinv: np.ndarray | None = None
    AVinv_w: np.ndarray | None = None
    Gvv: np.ndarray | None = None
    A0_full: sp.csc_matrix | None = None

    @property
    def n(self) -> int:
        return self.MV.shape[0]

    def compression(self, u: np.ndarray, dofs: np.ndarray, N0: np.ndarray, r: np.ndarray):
        """``δ = N u_T + r - u_w`` of every wheelset (eq. 2.9)."""
        return np.einsum("ij,ij->i", N0, u[self.n :][dofs]) + r - u[self.wdof]

    def contact_load(self, b: np.ndarray, act: np.ndarray, dofs, N0, r) -> None:
        """Add the contact load ``k_C r d`` (eq. 2.13) of the wheelsets ``act`` to ``b``."""
        kc = self.kc[act]
        b[self.wdof[act]] += kc * r[act]
        np.add.at(b, self.n + dofs[act], -(kc * r[act])[:, None] * N0[act])


def _hertz_vehicle(p: Passage, hertz: HertzContact) -> _HertzVehicle:
    tm = p.tm
    if np.any((tm.wheel_mass_kg <= 0) & (tm.kp_n_m <= 0)):
        raise ValueError(
            "Hertz contact needs a wheelset mass or a primary suspension on every wheelset"
        )
    MV, CV, KV, fV0 = _vehicle_with_wheelsets(tm, p.gravity_m_s2)
    kc = hertz.wheelset_stiffness_n_m(tm.static_wheel_loads_n)
    return _HertzVehicle(MV, CV, KV, fV0, kc, tm.n_dofs + np.arange(tm.n_wheels))


def _hertz_statics(ps: list[Passage], hv: _HertzVehicle):
    """Static equilibrium at the start of every passage of ``ps`` (the same system, train and
    start, each with its speed and rail profile), every wheelset in contact, and the initial
    velocity and acceleration; the stiffness is factorised once. Returns [(u, vel, acc, δ)] per
    passage."""
    p0 = ps[0]
    S, tm = p0.S, p0.tm
    nV, nw = hv.n, tm.n_wheels
    n = nV + S.n_dofs
    _, dofs, N0, _, _, _, _, _ = p0.wheels.at(0)
    K0 = sp.block_diag((sp.csc_matrix(hv.KV), S.K), format="csc") + _assemble_contacts(
        n, nV, hv.wdof, dofs, N0, hv.kc
    )
    lu = spla.splu(K0, permc_spec="COLAMD")
    mdiag = np.diag(hv.MV)
    heavy = tm.wheel_mass_kg > 0
    ok = mdiag > 0
    out = []
    for p in ps:
        _, _, _, _, _, r, r1, _ = p.wheels.at(0)
        F = np.zeros(n)
        F[:nV] = hv.fV0
        hv.contact_load(F, np.arange(nw), dofs, N0, r)
        u = lu.solve(F)
        # The wheelsets already run along the profile: u̇_w = v r' (the rigid-contact
        # constraint of eq. 2.2 with the track at rest), else a sloped profile under the start
        # position would be an impact on the stiff contact spring; the accelerations follow
        # from the equation of motion (M is diagonal in the vehicle block; massless wheelsets
        # start at rest).
        vel = np.zeros(n)
        acc = np.zeros(n)
        vel[hv.wdof[heavy]] = p.speed_ms * r1[heavy]
        acc[:nV][ok] = -(hv.CV @ vel[:nV])[ok] / mdiag[ok]
        delta0 = hv.compression(u, dofs, N0, r)
        if not (delta0 > 0).all():
            raise ValueError("a wheelset is not in contact in the static equilibrium at the start")
        out.append((u, vel, acc, delta0))
    return out


def _hertz_factor(p: Passage, hv: _HertzVehicle, AS: sp.csc_matrix) -> None:
    """The inverse of the vehicle block of the effective matrix and its wheelset columns."""
    nm = p.nm
    AV = hv.KV + nm.a0 * hv.MV + nm.a1 * hv.CV
    hv.AVinv = np.linalg.inv(AV)
    hv.AVinv_w = hv.AVinv[:, hv.wdof]  # (nV × nw)
    hv.Gvv = hv.AVinv_w[hv.wdof]  # wheelset–wheelset entries of A_V⁻¹
    if p.method == "splu":
        hv.A0_full = sp.block_diag((sp.csc_matrix(AV), AS), format="csc")


def _contact_set(active, max_iter: int, solve) -> tuple[np.ndarray, object, np.ndarray, int, bool]:
    """Figure 2.3: solve with the contact set ``active`` and update it (``δ > 0``) until it
    no longer changes. ``solve(a)`` returns (state, δ) for the wheelsets ``a`` in contact.
    Returns (active, state, δ, iterations, settled)."""
    it = 0
    while True:
        it += 1
        a = np.nonzero(active)[0]
        state, delta = solve(a)
        new = delta > 0
        if np.array_equal(new, active):
            return active, state, delta, it, True
        if it >= max_iter:
            return active, state, delta, it, False
        active = new


def _hertz_step_splu(hv: _HertzVehicle, b, active, max_iter, dofs, N0, r):
    """One step refactorising the full matrix for every contact iteration (reference path)."""
    n = b.size

    def solve(a):
        Aeff = hv.A0_full + _assemble_contacts(n, hv.n, hv.wdof[a], dofs[a], N0[a], hv.kc[a])
        rhs = b.copy()
        hv.contact_load(rhs, a, dofs, N0, r)
        u_new = spla.splu(Aeff.tocsc(), permc_spec="MMD_AT_PLUS_A").solve(rhs)
        return u_new, hv.compression(u_new, dofs, N0, r)

    active, u_new, delta, it, settled = _contact_set(active, max_iter, solve)
    return u_new, np.where(active, hv.kc * delta, 0.0), active, it, settled


def _hertz_step_woodbury(p, hv: _HertzVehicle, f: TrackFactor, b, active, max_iter, on, dofs,
                         N0, r):  # fmt: skip
    """One step with the constant factorisation: ``Q_a = (diag(1/k_C) + G_aa)⁻¹ (r - Dᵀ y)_a``
    iterated over the contact set, then ``u = y + A0⁻¹ D_a Q_a``."""
    nV, nw = hv.n, hv.kc.size
    yV = hv.AVinv @ b[:nV]
    yS = f.solver.solve(b[nV:])
    onr = np.nonzero(on)[0]
    G = hv.Gvv.copy()
    if onr.size:
        D = dofs[onr].ravel()
        NT = diag_blocks(N0[onr], rows=False)
        G[np.ix_(onr, onr)] += NT.T @ f.cache.block(D) @ NT
    g = r - (yV[hv.wdof] - np.einsum("ij,ij->i", N0, yS[dofs]))  # δ of y

    def solve(a):
        if a.size:
            Qa = np.linalg.solve(G[np.ix_(a, a)] + np.diag(1.0 / hv.kc[a]), g[a])
            return Qa, g - G[:, a] @ Qa
        return np.zeros(0), g

    active, Qa, _, it, settled = _contact_set(active, max_iter, solve)
    a = np.nonzero(active)[0]
    Q = np.zeros(nw)
    Q[a] = Qa
    yV = yV + hv.AVinv_w[:, a] @ Qa
    if a.size and np.any(on[a]):
        fS = np.zeros(yS.size)
        np.add.at(fS, dofs[a], -Qa[:, None] * N0[a])
        yS = yS + f.solver.solve(fS)
    return np.concatenate([yV, yS]), Q, active, it, settled, dofs[onr]


@dataclass
class _ContactStats:
    """Contact-state counters of the march: steps out of contact per wheelset, iterations per
    step, steps whose contact state did not settle."""

    loss_steps: np.ndarray
    iterations: np.ndarray
    unsettled: int = 0


def _hertz_march_numpy(p, hv: _HertzVehicle, f: TrackFactor, hist: Histories, state, active,
                       max_iter: int, cs: _ContactStats) -> None:  # fmt: skip
    """The time march of Hertz contact in numpy (Woodbury or refactorised ``splu``)."""
    nm, nV = p.nm, hv.n
    u, vel, acc = state
    for k in range(1, p.t_s.size):
        A, B = nm.predict(u, vel, acc)
        on, dofs, N0, _, _, r, _, _ = p.wheels.at(k)
        b = np.empty(u.size)
        b[:nV] = hv.fV0 + hv.MV @ A[:nV] + hv.CV @ B[:nV]
        b[nV:] = f.MS @ A[nV:] + f.CS @ B[nV:]
        if p.method == "splu":
            u_new, Q, active, it, settled = _hertz_step_splu(hv, b, active, max_iter, dofs, N0, r)
        else:
            u_new, Q, active, it, settled, on_dofs = _hertz_step_woodbury(
                p, hv, f, b, active, max_iter, on, dofs, N0, r
            )
            f.drop_behind(k, on_dofs)
        cs.unsettled += not settled
        cs.iterations[k] = it
        cs.loss_steps += ~active
        vel, acc = nm.correct(u_new, A, B)
        u = u_new
        hist.record(k, p, nV, u, acc, Q)


def hertz_passage(p: Passage, hertz: HertzContact, max_iter: int) -> TTBIResult:
    """Time integration with linearised Hertz contact and contact loss: thesis §2.1.2,
    eqs. (2.9)–(2.13), Figure 2.3.

    Per wheelset i the contact spring ``k_C`` joins the wheelset DOF to the rail element under
    it: compression ``δ_i = N_i u_T + r_i - u_w,i`` (upward positive displacements), force
    ``Q_i = k_C δ_i`` if ``δ_i > 0`` else 0 (eq. 2.9). Its stiffness ``k_C d dᵀ`` with
    ``d = e_w - Nᵀ`` (eqs. 2.11–2.12) and load ``k_C r d`` (eq. 2.13) are a symmetric rank-one
    update per wheelset in contact, so with ``y = A0⁻¹ b`` (the constant factorisation of the
    vehicle and track–bridge blocks) and ``G = Dᵀ A0⁻¹ D`` between the wheelsets:

        Q_a = (diag(1/k_C) + G_aa)⁻¹ (r - Dᵀ y)_a,   u = y + A0⁻¹ D_a Q_a,

    and the compression of every wheelset is ``δ = (r - Dᵀ y) - G_{:,a} Q_a``. The contact set
    ``a`` starts from the previous step and is updated (``δ > 0``) until it no longer changes
    (Figure 2.3); each iteration costs a small dense solve, the state vector one solve with
    ``A0`` at the end. ``method="splu"`` instead assembles and factorises the full matrix for
    every iteration (the reference path). A wheelset off the modelled rail is in contact with
    rigid ground (``d = e_w``).
    """
    return hertz_passages([p], hertz, max_iter)[0]


def _clamped(k0: int, k1: int, n_t: int) -> tuple[int, int, np.ndarray]:
    """Steps k0..k1-1 of a passage of ``n_t`` steps, its last step repeated beyond them (the
    kernel does not march a lane past its end): (first, end, row of each step)."""
    ks = np.minimum(np.arange(k0, k1), n_t - 1)
    lo = int(ks[0])
    return lo, int(ks[-1]) + 1, ks - lo


def _hertz_march_batch(ps: list[Passage], hv: _HertzVehicle, f: TrackFactor, hist_arrays,
                       states, max_iter: int, stats_of: list[_ContactStats]) -> None:  # fmt: skip
    """The time march of the passages ``ps`` (one system, train and time step; a speed and a
    rail profile each, ordered by falling number of steps; a single passage is a batch of one)
    together in the numba kernel (:func:`~eurocheck.solvers.ttbi_kernels.hertz_march_batch`):
    the substitutions and sparse products run on all of them at once, the passages of one speed
    share their wheel data. ``hist_arrays``: the lanes' histories (:meth:`Histories.lanes`),
    written in place."""
    p0 = ps[0]
    nV, nw, R = hv.n, hv.kc.size, len(ps)
    # the groups: lanes of one speed and length have the same wheel path (the start and the
    # time step are shared); reps holds each group's first passage
    reps: list[Passage] = []
    group_of: dict[tuple[float, int], int] = {}
    grp = np.empty(R, dtype=np.int64)
    for c, p in enumerate(ps):
        key = (p.speed_ms, p.t_s.size)
        if key not in group_of:
            group_of[key] = len(reps)
            reps.append(p)
        grp[c] = group_of[key]
    g_end = np.array([q.t_s.size for q in reps], dtype=np.int64)
    stats = np.zeros(3, dtype=np.int64)

    def block(k0: int, k1: int):
        wheel = []
        for q in reps:
            lo, hi, ix = _clamped(k0, k1, q.t_s.size)
            wheel.append([a[ix] for a in q.wheels.block(lo, hi)[:3]])
        on_b, dofs_b, N0_b = (
            np.ascontiguousarray(np.stack(a, axis=1)) for a in zip(*wheel, strict=True)
        )
        r = []
        for p in ps:
            lo, hi, ix = _clamped(k0, k1, p.t_s.size)
            r.append(p.wheels.irregularity_block(lo, hi)[ix])
        return on_b, dofs_b, N0_b, np.ascontiguousarray(np.stack(r, axis=1))

    lanes = [np.stack([st[i] for st in states], axis=1) for i in range(3)]
    (u, vel, acc), (Mc, Cc, Pc) = reordered(f.solver, nV, lanes, (f.MS, f.CS, p0.deck_rows))
    u, vel, acc = (np.ascontiguousarray(x) for x in (u, vel, acc))
    active = np.array([st[3] > 0 for st in states])
    body_dofs = np.concatenate(p0.tm.body_bounce_dofs).astype(np.int64)
    loss = np.zeros((R, nw), dtype=np.int64)
    iterations = np.zeros((R, int(g_end.max())), dtype=np.int64)
    unsettled = np.zeros(R, dtype=np.int64)
    head = (grp, g_end, u, vel, acc, active, *p0.nm.scalars,
            *csr(hv.MV), *csr(hv.CV), hv.fV0, hv.wdof.astype(np.int64), hv.kc, *csr(hv.AVinv),
            np.ascontiguousarray(hv.AVinv_w), np.ascontiguousarray(hv.Gvv), *Mc, *Cc)  # fmt: skip
    tail = (*Pc, body_dofs, int(max_iter), *hist_arrays, loss, iterations, unsettled)
    f.march(tk.hertz_march_batch, p0, nw, head, tail, stats, block, n_groups=len(reps))
    for c, (p, cs) in enumerate(zip(ps, stats_of, strict=True)):
        cs.loss_steps[:] = loss[c]
        cs.iterations[1:] = iterations[c, 1 : p.t_s.size]
        cs.unsettled = int(unsettled[c])


def shared_system(ps: list[Passage]) -> bool:
    """Whether the passages share the system, the train, the start, the time step and the deck
    points (they may differ in speed, end and rail profile): the condition to march them
    together."""
    p0 = ps[0]
    return all(
        p.S is p0.S and p.tm is p0.tm and p.dt_s == p0.dt_s and p.method == p0.method
        and p.x_start_m == p0.x_start_m
        and p.points_m.size == p0.points_m.size and np.array_equal(p.points_m, p0.points_m)
        for p in ps[1:]
    )  # fmt: skip


def hertz_passages(ps: list[Passage], hertz: HertzContact, max_iter: int) -> list[TTBIResult]:
    """:func:`hertz_passage` of several passages that share the system, the train, the start and
    the time step and differ in speed, end and rail profile (:func:`shared_system`): one
    factorisation, one static stiffness, and with the numba kernels one march of all of them
    (each lane equal to its passage marched alone). The results are in the order of ``ps``."""
    if not ps:
        return []
    if not shared_system(ps):
        raise ValueError(
            "the passages of a batch must share the system, train, start and time step"
        )
    order = sorted(range(len(ps)), key=lambda i: -ps[i].t_s.size)  # longest first (the kernel's)
    ps = [ps[i] for i in order]
    p = ps[0]
    hv = _hertz_vehicle(p, hertz)
    nV, nw = hv.n, p.tm.n_wheels
    t_f0 = time.perf_counter()
    starts = _hertz_statics(ps, hv)
    f = TrackFactor.of(p.S, p.nm)
    t_fact = time.perf_counter() - t_f0
    _hertz_factor(p, hv, f.AS)
    hists, hist_arrays = Histories.lanes(p.tm, [q.t_s.size for q in ps], p.deck_rows.shape[0])
    stats_of = []
    for q, (u, _vel, acc, delta0), h in zip(ps, starts, hists, strict=True):
        h.record(0, q, nV, u, acc, hv.kc * delta0)
        stats_of.append(_ContactStats(np.zeros(nw, dtype=int), np.zeros(q.t_s.size, dtype=int)))
    t_loop0 = time.perf_counter()
    if use_kernels(p.method, f.solver):
        _hertz_march_batch(ps, hv, f, hist_arrays, starts, max_iter, stats_of)
    else:
        for q, (u, vel, acc, delta0), h, cs in zip(ps, starts, hists, stats_of, strict=True):
            if q is not p:
                f = TrackFactor.of(q.S, q.nm)  # a fresh column cache for every passage
            _hertz_march_numpy(q, hv, f, h, (u, vel, acc), delta0 > 0, max_iter, cs)
    t_loop = (time.perf_counter() - t_loop0) / len(ps)
    contact = {
        "contact": "hertz",
        "hertz_constant_n_m1_5": hertz.hertz_constant,
        "contact_stiffness_n_m": hv.kc,
    }
    out = []
    for q, h, cs in zip(ps, hists, stats_of, strict=True):
        extra = {
            "contact_iterations_max": int(cs.iterations.max()),
            "contact_iterations_total": int(cs.iterations.sum()),
            "contact_unsettled_steps": cs.unsettled,
            "contact_tension": False,
            "batch_size": len(ps),
        }
        info = passage_info(q, contact, f, t_fact, t_loop, nV, extra)
        out.append(passage_result(q, h, info, contact_loss_s=cs.loss_steps * q.dt_s))
    back = [None] * len(out)
    for i, r in zip(order, out, strict=True):
        back[i] = r
    return back
