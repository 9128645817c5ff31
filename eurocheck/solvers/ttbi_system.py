"""What the two contact models of the TTBI solver (:mod:`eurocheck.solvers.ttbi`) share: the
result, the Newmark constants, the passage (time grid, wheel path, recorded rows), the
histories, and the linear algebra of the constant track–bridge block — its banded Cholesky
factor after a reverse Cuthill–McKee ordering, the cache of ``A_S⁻¹`` columns between rail
DOFs, and the driver of the fused numba kernels (:mod:`eurocheck.solvers.ttbi_kernels`).
The methods are described in :mod:`eurocheck.solvers.ttbi`.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg import lapack
from scipy.sparse.csgraph import reverse_cuthill_mckee

from eurocheck.solvers import ttbi_kernels as tk
from eurocheck.track.profiles import Profile
from eurocheck.track.system import RunningBeam, TrackBridgeSystem
from eurocheck.trains.vehicles import TrainMatrices

GAMMA, BETA = 0.5, 0.25


@dataclass
class TTBIResult:
    """Histories and peaks of one TTBI passage. Displacements upward positive [m].

    Attributes
    ----------
    t_s
        Time [s], ``n_t`` values from 0 with step ``dt``.
    x_front_m
        Position of the first wheelset from the start of the bridge [m].
    points_m
        Deck output points from the start of the bridge [m].
    deck_disp_m, deck_acc_ms2
        Deck displacement [m] and acceleration [m/s²] at the points, (n_t × n_points).
    contact_force_n
        Wheel–rail contact force of every wheelset, compressive positive [N], (n_t × n_wheels);
        negative values are tension the rigid contact could not have (contact loss).
    static_wheel_loads_n
        Static wheelset loads on a rigid level track [N].
    wheel_offsets_m
        Offset of every wheelset behind the first [m].
    body_names, body_acc_ms2
        Bounce acceleration at the centre of every vehicle body [m/s²], (n_t × n_bodies).
    info
        Model and solver facts: DOFs, steps, dt, speed, method, wall times, damping, and
        ``contact_tension`` (True if any contact force went tensile: rigid contact does not
        model contact loss, the result is then only indicative).
    contact_loss_s
        Hertz contact only (``None`` for rigid contact): total time every wheelset spent out of
        contact (zero contact force) [s], (n_wheels).
    deck_moment_max_nm, deck_moment_min_nm, deck_shear_absmax_n
        Extremes over the passage of the bending moment (sagging positive) and the largest
        |shear| (both sides of the point) at every deck point [N·m, N], (n_points), as the
        moving-force model defines them (``TrackBridgeSystem.bridge_section_rows``); their
        histories are not kept.
    """

    t_s: np.ndarray
    x_front_m: np.ndarray
    points_m: np.ndarray
    deck_disp_m: np.ndarray
    deck_acc_ms2: np.ndarray
    contact_force_n: np.ndarray
    static_wheel_loads_n: np.ndarray
    wheel_offsets_m: np.ndarray
    body_names: tuple[str, ...]
    body_acc_ms2: np.ndarray
    info: dict = field(default_factory=dict)
    contact_loss_s: np.ndarray | None = None
    deck_moment_max_nm: np.ndarray | None = None
    deck_moment_min_nm: np.ndarray | None = None
    deck_shear_absmax_n: np.ndarray | None = None

    @property
    def deck_disp_min_m(self) -> np.ndarray:
        """Largest downward deflection at every point (a negative number) [m]."""
        return self.deck_disp_m.min(axis=0)

    @property
    def deck_acc_absmax_ms2(self) -> np.ndarray:
        """Largest |acceleration| at every point [m/s²] (unfiltered)."""
        return np.abs(self.deck_acc_ms2).max(axis=0)

    @property
    def car_body_acc_absmax_ms2(self) -> float:
        """Largest |bounce acceleration| of the car bodies (bodies not named ``bogie``)."""
        cols = [i for i, n in enumerate(self.body_names) if "bogie" not in n.split(":")[-1]]
        return float(np.abs(self.body_acc_ms2[:, cols]).max()) if cols else math.nan

    def peaks(self) -> dict[str, np.ndarray | float]:
        """Peaks: deflection (downward positive) and |acceleration| per point, contact force
        extremes per wheel [m, m/s², N]."""
        return {
            "deck_disp_max_m": -self.deck_disp_min_m,
            "deck_acc_max_ms2": self.deck_acc_absmax_ms2,
            "contact_force_min_n": self.contact_force_n.min(axis=0),
            "contact_force_max_n": self.contact_force_n.max(axis=0),
            "car_body_acc_max_ms2": self.car_body_acc_absmax_ms2,
        }


class _SymmetricSolver:
    """Solver for the constant SPD track–bridge block: banded Cholesky (LAPACK ``dpbtrf`` /
    ``dpbtrs``) after a reverse Cuthill–McKee reordering — the track–bridge system is banded
    along the track, so this is several times faster per solve than a general sparse LU —
    or ``splu`` when the reordered bandwidth is large or the matrix is not positive definite."""

    MAX_BANDWIDTH = 400

    def __init__(self, A: sp.csc_matrix) -> None:
        n = A.shape[0]
        self.perm = reverse_cuthill_mckee(A.tocsr(), symmetric_mode=True)
        Ap = A[self.perm][:, self.perm].tocoo()
        bw = int(np.abs(Ap.row - Ap.col).max()) if Ap.nnz else 0
        # first row of every column's envelope (upper triangle of the reordered matrix)
        self.first = np.arange(n)
        np.minimum.at(self.first, Ap.col, Ap.row)
        self.banded = False
        if bw <= self.MAX_BANDWIDTH:
            ab = np.zeros((bw + 1, n))
            up = Ap.row <= Ap.col
            ab[bw + Ap.row[up] - Ap.col[up], Ap.col[up]] = Ap.data[up]
            c, info = lapack.dpbtrf(ab, lower=0)
            if info == 0:
                self.chol = c
                self.banded = True
                self.inv = np.empty(n, dtype=int)
                self.inv[self.perm] = np.arange(n)
        if not self.banded:
            self.lu = spla.splu(A.tocsc(), permc_spec="COLAMD")
        self.bandwidth = bw

    def envelope(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The banded factor U by its envelope (the numba kernels' storage): column j holds
        rows ``first[j]..j-1`` in ``val[ptr[j]:ptr[j + 1]]``; ``rdiag = 1 / diag(U)``. The first
        row is that of the reordered matrix (no fill outside the envelope)."""
        bw, n = self.bandwidth, self.chol.shape[1]
        first = self.first
        lens = np.arange(n) - first
        ptr = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(lens, out=ptr[1:])
        cols = np.repeat(np.arange(n), lens)
        rows = np.arange(ptr[-1]) - np.repeat(ptr[:-1], lens) + np.repeat(first, lens)
        val = np.ascontiguousarray(self.chol[bw + rows - cols, cols])
        return ptr, first.astype(np.int64), val, 1.0 / self.chol[bw]

    def solve(self, b: np.ndarray) -> np.ndarray:
        if not self.banded:
            return self.lu.solve(b)
        x, info = lapack.dpbtrs(self.chol, b[self.perm], lower=0)
        if info != 0:
            raise RuntimeError(f"LAPACK dpbtrs failed (info {info})")
        return x[self.inv]


class _ColumnCache:
    """Entries of ``A_S⁻¹`` between rail DOFs: the column ``A_S⁻¹ e_j`` of a rail DOF j,
    restricted to the rail DOFs, computed on demand (in batches, when a wheel first reaches j)
    and freed when the train has passed."""

    def __init__(self, solver: _SymmetricSolver, n: int, rail_dofs: np.ndarray) -> None:
        self.solver = solver
        self.n = n
        self.rail = np.asarray(rail_dofs, dtype=int)
        self.pos = np.full(n, -1, dtype=int)
        self.pos[self.rail] = np.arange(self.rail.size)
        self.slot = np.full(n, -1, dtype=int)
        self.store = np.empty((64, self.rail.size))
        self.free: list[int] = list(range(63, -1, -1))
        self.computed = 0

    def block(self, js: np.ndarray) -> np.ndarray:
        """``A_S⁻¹[js, js]`` (len(js) × len(js)) for rail DOFs ``js``."""
        miss = np.unique(js[self.slot[js] < 0])
        if miss.size:
            while len(self.free) < miss.size:
                old = self.store.shape[0]
                self.store = np.vstack([self.store, np.empty((old, self.rail.size))])
                self.free += list(range(2 * old - 1, old - 1, -1))
            E = np.zeros((self.n, miss.size))
            E[miss, np.arange(miss.size)] = 1.0
            X = self.solver.solve(E)[self.rail]
            for k, j in enumerate(miss):
                sl = self.free.pop()
                self.store[sl] = X[:, k]
                self.slot[j] = sl
            self.computed += int(miss.size)
        return self.store[np.ix_(self.slot[js], self.pos[js])]

    def drop_below(self, node_of: np.ndarray, node_min: int) -> None:
        """Free the columns of rail DOFs behind node ``node_min`` (the train has passed)."""
        js = np.nonzero((self.slot >= 0) & (node_of >= 0) & (node_of < node_min))[0]
        self.free += self.slot[js].tolist()
        self.slot[js] = -1


#: Time steps whose wheel data (shape functions, profile) are evaluated at once for the kernels.
_BLOCK_STEPS = 1024


def use_kernels(method: str, solver: _SymmetricSolver) -> bool:
    """The fused numba kernels run the Woodbury path on a banded factor when numba is there."""
    return tk.HAVE_NUMBA and method == "woodbury" and solver.banded


def csr(M: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A dense vehicle matrix as CSR arrays without its exact zeros (the vehicles are
    uncoupled: the blocks of M, C and the inverse effective matrix are per vehicle), in the
    row order of the dense product, so ``M @ x`` is the same sum."""
    S = sp.csr_matrix(np.asarray(M, dtype=float))
    S.sort_indices()
    return S.indptr, S.indices, S.data


def reordered(solver: _SymmetricSolver, nV: int, vecs, mats):
    """The state vectors (track–bridge part after ``nV``) and the track–bridge matrices (CSR;
    columns only for a non-square one) in the reordered DOF numbering of the banded factor."""
    P = solver.perm
    out_v = [np.concatenate([x[:nV], x[nV:][P]]) for x in vecs]
    out_m = []
    for M in mats:
        M = M.tocsr()
        Mp = (M[P][:, P] if M.shape[0] == M.shape[1] else M[:, P]).tocsr()
        Mp.sort_indices()
        out_m.append((Mp.indptr, Mp.indices, Mp.data))
    return out_v, out_m


def _march(kernel, n_t: int, wheels_block: Callable, solver, cache: _ColumnCache, node_of,
           n_wheels: int, head: tuple, tail: tuple, stats: np.ndarray, rail_x_m: np.ndarray,
           wheel_offsets_m: np.ndarray, n_groups: int) -> int:  # fmt: skip
    """Run a fused kernel over steps 1..n_t-1 in blocks of ``_BLOCK_STEPS``, the wheel data of a
    block evaluated at once, the column cache enlarged when the kernel reports it full. The
    pair blocks are per group of wheel positions (``n_groups``; 0: one, without a group axis).
    ``head`` are the kernel's arguments after the wheel data and before the factor, ``tail``
    those after the cache; the track–bridge parts of both must be in the reordered numbering
    of the factor (``reordered``). Returns the columns computed."""
    nS = solver.chol.shape[1]
    ep, ef, ev, rd = solver.envelope()
    inv = solver.inv
    rail = np.ascontiguousarray(inv[cache.rail], dtype=np.int64)
    pos = np.ascontiguousarray(cache.pos[solver.perm], dtype=np.int64)
    node = np.ascontiguousarray(node_of[solver.perm], dtype=np.int64)
    # the (reordered) DOFs of every rail node, -1 where constrained
    n_nodes = int(node_of.max()) + 1 if node_of.size else 0
    node_dofs = np.full((n_nodes, 2), -1, dtype=np.int64)
    js = np.nonzero(node_of >= 0)[0]
    js = js[np.argsort(node_of[js], kind="stable")]
    nd = node_of[js]
    second = np.r_[False, nd[1:] == nd[:-1]]
    node_dofs[nd, second.astype(int)] = inv[js]
    slot = np.full(nS, -1, dtype=np.int64)
    # columns in flight: the rail DOFs under the train (node spacing from the rail) + margin
    x = rail_x_m
    span = float(np.max(wheel_offsets_m)) if np.size(wheel_offsets_m) else 0.0
    i_hi = np.searchsorted(x, x + span + 1.0, side="right")
    cap = int(min(rail.size, 2 * (np.max(i_hi - np.arange(x.size)) + 2 * tk.AHEAD + 4)))
    cap = max(cap, 4 * n_wheels) + 64
    store = np.empty((cap, rail.size))
    free = np.arange(cap - 1, -1, -1, dtype=np.int64)
    stats[2] = cap
    lead = (n_groups,) if n_groups else ()
    pairs = (
        np.zeros((*lead, n_wheels, n_wheels, 4, 4)),
        np.full((*lead, n_wheels, 4), -1, dtype=np.int64),
        np.zeros((*lead, n_wheels), dtype=np.bool_),
    )
    k = 1
    while k < n_t:
        kb, k_end = k, min(n_t, k + _BLOCK_STEPS)
        blk = list(wheels_block(kb, k_end))
        blk[1] = inv[blk[1]]  # wheel DOFs in the reordered numbering
        while k < k_end:
            nfree = int(stats[2])
            k = kernel(k, k_end, kb, *blk, *head, ep, ef, ev, rd, slot, free, nfree,
                       store, rail, pos, node, node_dofs, *pairs, *tail, stats)  # fmt: skip
            if k < k_end:  # the column cache is full: double it (the pair blocks stay valid)
                nfree, cap = int(stats[2]), store.shape[0]
                store = np.concatenate([store, np.empty_like(store)])
                grown = np.empty(2 * cap, dtype=np.int64)
                grown[:nfree] = free[:nfree]
                grown[nfree : nfree + cap] = np.arange(2 * cap - 1, cap - 1, -1)
                free = grown
                stats[2] = nfree + cap
    return int(stats[1])


@dataclass(frozen=True)
class Newmark:
    """Newmark average-acceleration constants for a step ``dt`` (γ = 1/2, β = 1/4):
    ``ü = a0 u - A``, ``u̇ = a1 u - B`` with the predictors ``A = a0 u + a2 u̇ + a3 ü`` and
    ``B = a1 u + b2 u̇ + b3 ü`` of the previous step."""

    a0: float
    a1: float
    a2: float
    a3: float
    b2: float
    b3: float

    @classmethod
    def of(cls, dt: float) -> Newmark:
        return cls(
            a0=1.0 / (BETA * dt**2),
            a1=GAMMA / (BETA * dt),
            a2=1.0 / (BETA * dt),
            a3=1.0 / (2 * BETA) - 1.0,
            b2=GAMMA / BETA - 1.0,
            b3=dt * (GAMMA / (2 * BETA) - 1.0),
        )

    @property
    def scalars(self) -> tuple[float, float, float, float, float, float]:
        return self.a0, self.a1, self.a2, self.a3, self.b2, self.b3

    def predict(self, u, vel, acc) -> tuple[np.ndarray, np.ndarray]:
        """The predictors ``A`` and ``B`` of the step from the previous state."""
        return (
            self.a0 * u + self.a2 * vel + self.a3 * acc,
            self.a1 * u + self.b2 * vel + self.b3 * acc,
        )

    def correct(self, u_new, A, B) -> tuple[np.ndarray, np.ndarray]:
        """Velocity and acceleration of the new state."""
        return self.a1 * u_new - B, self.a0 * u_new - A


@dataclass(frozen=True)
class WheelPath:
    """Where every wheelset is at every step: the rail element under it, the shape functions and
    the irregularity (thesis eq. 2.2); off the running beam the shape functions are zero."""

    rail: RunningBeam
    x_front_m: np.ndarray
    offsets_m: np.ndarray
    profile: Profile | None

    def _evaluate(self, xw: np.ndarray):
        on = self.rail.on_beam(xw)
        # The shape functions only where a wheel is on the beam: off it they are zero and its
        # DOFs those of the end element it is clipped to (RunningBeam.shape), so on a bare
        # bridge, where most of a long train is off the deck, most of the work is skipped.
        ends = self.rail.shape(np.array([self.rail.start_m, self.rail.end_m]))[0]
        dofs = ends.take((~(xw < self.rail.start_m)).astype(np.intp), axis=0)
        N0, N1, N2 = (np.zeros((xw.size, 4)) for _ in range(3))
        i_on = np.nonzero(on)[0]
        dofs[i_on], N0[i_on], N1[i_on], N2[i_on] = self.rail.shape(xw[i_on])
        if self.profile is None:
            r = r1 = r2 = np.zeros(xw.size)
        else:
            r, r1, r2 = (np.asarray(q, dtype=float) for q in self.profile.evaluate(xw))
        return on, dofs, N0, N1, N2, r, r1, r2

    def at(self, k: int):
        """(on, dofs, N0, N1, N2, r, r1, r2) of every wheelset at step k."""
        return self._evaluate(self.x_front_m[k] - self.offsets_m)

    def irregularity_block(self, k0: int, k1: int) -> np.ndarray:
        """The irregularity ``r`` under every wheelset at steps k0..k1-1 (steps × wheelsets)."""
        nw = self.offsets_m.size
        if self.profile is None:
            return np.zeros((k1 - k0, nw))
        xw = (self.x_front_m[k0:k1, None] - self.offsets_m[None, :]).ravel()
        r = np.asarray(self.profile.evaluate(xw)[0], dtype=float)
        return r.reshape(k1 - k0, nw)

    def block(self, k0: int, k1: int):
        """``at`` of steps k0..k1-1 at once, each array with a leading step axis."""
        nw = self.offsets_m.size
        xw = (self.x_front_m[k0:k1, None] - self.offsets_m[None, :]).ravel()
        on, dofs, N0, N1, N2, r, r1, r2 = self._evaluate(xw)
        m = k1 - k0
        return (
            on.reshape(m, nw),
            np.ascontiguousarray(dofs, dtype=np.int64).reshape(m, nw, 4),
            N0.reshape(m, nw, 4),
            N1.reshape(m, nw, 4),
            N2.reshape(m, nw, 4),
            *(np.ascontiguousarray(q).reshape(m, nw) for q in (r, r1, r2)),
        )


@dataclass
class Passage:
    """What both contact models share: the system, the train, the time grid and outputs."""

    S: TrackBridgeSystem
    tm: TrainMatrices
    speed_ms: float
    dt_s: float
    t_s: np.ndarray
    x_front_m: np.ndarray
    x_start_m: float
    x_end_m: float
    points_m: np.ndarray
    deck_rows: sp.csr_matrix
    wheels: WheelPath
    gravity_m_s2: float
    method: str
    reference_frequencies_hz: tuple[float, float]
    t_wall0: float

    @property
    def nm(self) -> Newmark:
        return Newmark.of(self.dt_s)


@dataclass
class Histories:
    """The stored histories: deck points, contact forces, vehicle body accelerations."""

    disp: np.ndarray
    acc: np.ndarray
    Q: np.ndarray
    body: np.ndarray
    body_dofs: np.ndarray
    body_names: tuple[str, ...]

    @classmethod
    def empty(cls, tm: TrainMatrices, n_t: int, n_rows: int) -> Histories:
        return cls.lanes(tm, [n_t], n_rows)[0][0]

    @classmethod
    def lanes(
        cls, tm: TrainMatrices, n_ts: Sequence[int], n_rows: int
    ) -> tuple[list[Histories], tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
        """The histories of passages marched together, one per lane with ``n_ts[l]`` steps:
        each a view of the (lanes × longest × ...) arrays returned beside them (the batched
        kernel's)."""
        n_lanes, n_t = len(n_ts), max(n_ts)
        body_dofs = np.concatenate(tm.body_bounce_dofs).astype(int)
        names = tuple(tm.dof_names[i].removesuffix(" bounce") for i in body_dofs)
        arrays = (
            np.empty((n_lanes, n_t, n_rows)),
            np.empty((n_lanes, n_t, n_rows)),
            np.empty((n_lanes, n_t, tm.n_wheels)),
            np.empty((n_lanes, n_t, body_dofs.size)),
        )
        disp, acc, Q, body = arrays
        hists = [
            cls(disp[c, :m], acc[c, :m], Q[c, :m], body[c, :m], body_dofs, names)
            for c, m in enumerate(n_ts)
        ]
        return hists, arrays

    def record(self, k: int, p: Passage, nV: int, u, acc, Q) -> None:
        self.disp[k] = p.deck_rows @ u[nV:]
        self.acc[k] = p.deck_rows @ acc[nV:]
        self.Q[k] = Q
        self.body[k] = acc[self.body_dofs]

    @property
    def kernel_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        return self.disp, self.acc, self.Q, self.body


@dataclass
class TrackFactor:
    """The constant effective matrix of the track–bridge block, factorised, with the column
    cache of ``A_S⁻¹`` between rail DOFs and the rail node of every DOF."""

    AS: sp.csc_matrix
    solver: _SymmetricSolver
    cache: _ColumnCache
    node_of: np.ndarray
    MS: sp.csr_matrix
    CS: sp.csr_matrix

    @classmethod
    def of(cls, S: TrackBridgeSystem, nm: Newmark) -> TrackFactor:
        AS = (S.K + nm.a0 * S.M + nm.a1 * S.C).tocsc()
        solver = _SymmetricSolver(AS)
        nS = S.n_dofs
        rail_full = np.nonzero(S.rail.dof_index >= 0)[0]
        node_of = np.full(nS, -1, dtype=int)
        node_of[S.rail.dof_index[rail_full]] = rail_full // 2
        # Contact DOFs are rail DOFs (a constrained one is replaced by the rail's DOF 0 with a
        # zero coefficient, see RunningBeam.shape), so the cache needs rows of the rail DOFs only.
        cache = _ColumnCache(solver, nS, np.union1d(S.rail.dof_index[rail_full], [0]))
        return cls(AS, solver, cache, node_of, S.M.tocsr(), S.C.tocsr())

    def drop_behind(self, k: int, dofs: np.ndarray) -> None:
        """Every 256 steps, free the cached columns behind the rearmost wheel on the rail."""
        if k % 256 == 0 and dofs.size:
            self.cache.drop_below(self.node_of, int(self.node_of[dofs.min()]) - 2)

    def march(self, kernel, p: Passage, n_wheels: int, head: tuple, tail: tuple, stats, block,
              n_groups: int = 0) -> None:  # fmt: skip
        """Run a fused kernel (:func:`_march`) over the steps of ``p`` and keep the count of
        computed columns."""
        self.cache.computed = _march(kernel, p.t_s.size, block, self.solver, self.cache,
                                     self.node_of, n_wheels, head, tail, stats, p.S.rail.x_m,
                                     p.tm.wheel_offsets_m, n_groups)  # fmt: skip


def passage_info(p: Passage, contact: dict, f: TrackFactor, t_fact: float, t_loop: float,
          n_vehicle_dofs: int, extra: dict) -> dict:  # fmt: skip
    """The model and solver facts of a passage (``TTBIResult.info``)."""
    S = p.S
    return {
        **contact,
        "method": p.method,
        "speed_ms": p.speed_ms,
        "dt_s": p.dt_s,
        "n_steps": p.t_s.size - 1,
        "n_dofs": n_vehicle_dofs + S.n_dofs,
        "n_vehicle_dofs": n_vehicle_dofs,
        "n_track_bridge_dofs": S.n_dofs,
        "n_wheels": p.tm.n_wheels,
        "counts": dict(S.counts),
        "track": S.kind,
        "bridge_rayleigh": S.info.get("bridge_rayleigh"),
        "rail_rayleigh": S.info.get("rail_rayleigh"),
        "bridge_damping": S.info.get("bridge_damping"),
        "coupled_bridge_modes": [
            dataclasses.asdict(m) for m in S.info.get("coupled_bridge_modes", [])
        ],
        "reference_frequencies_hz": p.reference_frequencies_hz,
        "x_start_m": p.x_start_m,
        "x_end_m": p.x_end_m,
        "rail_extent_m": (S.rail.start_m, S.rail.end_m),
        "factorisation_s": t_fact,
        "loop_s": t_loop,
        "columns_computed": f.cache.computed,
        "banded_cholesky": f.solver.banded,
        "bandwidth": f.solver.bandwidth,
        **extra,
        "wall_s": time.perf_counter() - p.t_wall0,
    }


def passage_result(p: Passage, h: Histories, info: dict, contact_loss_s=None) -> TTBIResult:
    """The result; the section-force rows of the recorded deck rows (``Passage.deck_rows``:
    deck displacement, then moment, then shear) are reduced to their extremes per point."""
    n_p = p.points_m.size
    moment, shear = h.disp[:, n_p : 2 * n_p], np.abs(h.disp[:, 2 * n_p :])
    return TTBIResult(
        t_s=p.t_s,
        x_front_m=p.x_front_m,
        points_m=p.points_m,
        deck_disp_m=np.ascontiguousarray(h.disp[:, :n_p]),
        deck_acc_ms2=np.ascontiguousarray(h.acc[:, :n_p]),
        contact_force_n=h.Q,
        static_wheel_loads_n=p.tm.static_wheel_loads_n,
        wheel_offsets_m=p.tm.wheel_offsets_m,
        body_names=h.body_names,
        body_acc_ms2=h.body,
        info=info,
        contact_loss_s=contact_loss_s,
        deck_moment_max_nm=moment.max(axis=0, initial=-np.inf),
        deck_moment_min_nm=moment.min(axis=0, initial=np.inf),
        deck_shear_absmax_n=np.maximum(shear[:, :n_p], shear[:, n_p:]).max(axis=0, initial=0.0),
    )


def diag_blocks(N0: np.ndarray, rows: bool) -> np.ndarray:
    """The per-wheel rows ``N0[i]`` (na × 4) laid out block-diagonally: (na × 4 na) with
    ``rows``, else its transpose (4 na × na)."""
    na = N0.shape[0]
    out = np.zeros((na, 4 * na)) if rows else np.zeros((4 * na, na))
    i, j = np.repeat(np.arange(na), 4), np.arange(4 * na)
    out[(i, j) if rows else (j, i)] = N0.ravel()
    return out
