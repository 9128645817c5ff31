"""Fused numba time-march kernels of the TTBI solver (:mod:`eurocheck.solvers.ttbi`).

The kernels run the Woodbury path of ``solve_ttbi`` (rigid contact and Hertz contact) for a block
of time steps without returning to Python: the constant track–bridge matrix is used through its
banded Cholesky factor (computed once with LAPACK ``dpbtrf``; here a forward / back substitution
on the stored band), the entries of ``A_S⁻¹`` between the contact DOFs come from a column cache
kept in the kernel (a column is computed when a wheel first reaches its rail DOF and freed when
the train has passed), and the small dense systems (capacitance, contact set) are solved by an
LU with partial pivoting. The arithmetic is the numpy path's, in another summation order:
results agree to rounding (tests compare both paths).

A kernel returns the step it stopped at: the end of the block, or an earlier step when the column
cache is full (the caller enlarges it and calls again from that step). Without numba
(``EUROCHECK_NO_NUMBA=1`` or the extra ``fast`` not installed) ``HAVE_NUMBA`` is False and the
solver keeps its numpy loop.
"""

from __future__ import annotations

import os

import numpy as np

try:  # numba is the optional extra ``fast``; EUROCHECK_NO_NUMBA=1 forces the fallback
    if os.environ.get("EUROCHECK_NO_NUMBA", "") not in ("", "0"):
        raise ImportError("disabled by EUROCHECK_NO_NUMBA")
    import numba

    HAVE_NUMBA = True
except ImportError:  # pragma: no cover - exercised where numba is absent
    numba = None
    HAVE_NUMBA = False

__all__ = ["AHEAD", "BATCH", "HAVE_NUMBA", "hertz_march_batch", "rigid_march"]


def _njit(f):
    return numba.njit(cache=True, fastmath=False)(f) if HAVE_NUMBA else f


@_njit
def _band_solve(ep, ef, ev, rd, b, x):
    """x = A⁻¹ b for ``A = Uᵀ U`` (the ``dpbtrf`` upper factor of the reordered track–bridge
    matrix; the kernels work in the reordered DOF numbering) stored by its envelope (skyline):
    column j of U holds rows ``ef[j]..j-1`` in ``ev[ep[j]:ep[j + 1]]`` (the Cholesky factor has
    no fill outside the envelope of A, so only zeros of the band are skipped), ``rd = 1 /
    diag(U)``. x may not be b."""
    n = rd.size
    j0 = n
    for j in range(n):
        x[j] = b[j]
        if j0 == n and b[j] != 0.0:
            j0 = j
    for j in range(j0, n):  # Uᵀ z = b (leading zeros of b stay zeros)
        s = x[j]
        i0 = ef[j] if ef[j] > j0 else j0
        p = ep[j] + i0 - ef[j]
        for i in range(i0, j):
            s -= ev[p] * x[i]
            p += 1
        x[j] = s * rd[j]
    for j in range(n - 1, -1, -1):  # U x = z, by columns of U
        xj = x[j] * rd[j]
        x[j] = xj
        p = ep[j]
        for i in range(ef[j], j):
            x[i] -= ev[p] * xj
            p += 1


@_njit
def _csr_matvec(indptr, indices, data, x, x0, out, o0):
    """out[o0 + i] += (A x[x0:])_i."""
    for i in range(indptr.size - 1):
        s = 0.0
        for p in range(indptr[i], indptr[i + 1]):
            s += data[p] * x[x0 + indices[p]]
        out[o0 + i] += s


@_njit
def _lu_factor(A, piv):
    """LU with partial pivoting of the small dense A in place (the multipliers below the
    diagonal, the row of the pivot of column c in ``piv[c]``)."""
    m = A.shape[0]
    for c in range(m):
        p = c
        big = abs(A[c, c])
        for i in range(c + 1, m):
            if abs(A[i, c]) > big:
                big = abs(A[i, c])
                p = i
        piv[c] = p
        if p != c:
            for j in range(c, m):
                t = A[c, j]
                A[c, j] = A[p, j]
                A[p, j] = t
        d = A[c, c]
        for i in range(c + 1, m):
            f = A[i, c] / d
            A[i, c] = f
            if f != 0.0:
                for j in range(c + 1, m):
                    A[i, j] -= f * A[c, j]


@_njit
def _lu_apply(A, piv, b):
    """Solve with the factor of ``_lu_factor``; b is overwritten and returned."""
    m = b.size
    for c in range(m):
        p = piv[c]
        if p != c:
            t = b[c]
            b[c] = b[p]
            b[p] = t
        for i in range(c + 1, m):
            f = A[i, c]
            if f != 0.0:
                b[i] -= f * b[c]
    for i in range(m - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, m):
            s -= A[i, j] * b[j]
        b[i] = s / A[i, i]
    return b


@_njit
def _lu_solve(A, b):
    """Solve the small dense system A x = b (partial pivoting); A and b are overwritten."""
    piv = np.empty(b.size, dtype=np.int64)
    _lu_factor(A, piv)
    return _lu_apply(A, piv, b)


@_njit
def _band_solve_multi(ep, ef, ev, rd, X, j0, r):
    """``_band_solve`` for the first r columns of X (n × R, R >= r) in place; rows before j0 of
    X are zero.
    Every column in ``_band_solve``'s order of operations, so each is the single solve's to the
    last bit. From 8 columns on, all columns go through each factor entry together (the lanes'
    inner loop amortises the envelope's index work); below that, four (then two, then one) at a
    time with their running sums in registers (measured on the 12 300-DOF slab system: per column 0.37 ms at
    4 columns against 0.64 ms for the all-columns loop, 0.28 against 0.43 ms at 16)."""
    if r >= 8:
        _band_solve_lanes(ep, ef, ev, rd, X, j0, r)
        return
    c0 = 0
    while c0 + 4 <= r:
        _band_solve_four(ep, ef, ev, rd, X, j0, c0)
        c0 += 4
    if c0 + 2 <= r:
        _band_solve_two(ep, ef, ev, rd, X, j0, c0)
        c0 += 2
    if c0 < r:
        _band_solve_column(ep, ef, ev, rd, X, j0, c0)


@_njit
def _band_solve_lanes(ep, ef, ev, rd, X, j0, r):
    """The r columns of ``_band_solve_multi`` through each factor entry together."""
    n = rd.size
    for j in range(j0, n):
        i0 = ef[j] if ef[j] > j0 else j0
        p = ep[j] + i0 - ef[j]
        for i in range(i0, j):
            f = ev[p]
            for c in range(r):
                X[j, c] -= f * X[i, c]
            p += 1
        f = rd[j]
        for c in range(r):
            X[j, c] *= f
    for j in range(n - 1, -1, -1):
        f = rd[j]
        for c in range(r):
            X[j, c] *= f
        p = ep[j]
        for i in range(ef[j], j):
            g = ev[p]
            for c in range(r):
                X[i, c] -= g * X[j, c]
            p += 1


@_njit
def _band_solve_four(ep, ef, ev, rd, X, j0, c):
    """Columns c..c+3 of ``_band_solve_multi``."""
    n = rd.size
    for j in range(j0, n):
        i0 = ef[j] if ef[j] > j0 else j0
        p = ep[j] + i0 - ef[j]
        s0 = X[j, c]
        s1 = X[j, c + 1]
        s2 = X[j, c + 2]
        s3 = X[j, c + 3]
        for i in range(i0, j):
            f = ev[p]
            s0 -= f * X[i, c]
            s1 -= f * X[i, c + 1]
            s2 -= f * X[i, c + 2]
            s3 -= f * X[i, c + 3]
            p += 1
        f = rd[j]
        X[j, c] = s0 * f
        X[j, c + 1] = s1 * f
        X[j, c + 2] = s2 * f
        X[j, c + 3] = s3 * f
    for j in range(n - 1, -1, -1):
        f = rd[j]
        y0 = X[j, c] * f
        y1 = X[j, c + 1] * f
        y2 = X[j, c + 2] * f
        y3 = X[j, c + 3] * f
        X[j, c] = y0
        X[j, c + 1] = y1
        X[j, c + 2] = y2
        X[j, c + 3] = y3
        p = ep[j]
        for i in range(ef[j], j):
            g = ev[p]
            X[i, c] -= g * y0
            X[i, c + 1] -= g * y1
            X[i, c + 2] -= g * y2
            X[i, c + 3] -= g * y3
            p += 1


@_njit
def _band_solve_two(ep, ef, ev, rd, X, j0, c):
    """Columns c, c+1 of ``_band_solve_multi``."""
    n = rd.size
    for j in range(j0, n):
        i0 = ef[j] if ef[j] > j0 else j0
        p = ep[j] + i0 - ef[j]
        s0 = X[j, c]
        s1 = X[j, c + 1]
        for i in range(i0, j):
            f = ev[p]
            s0 -= f * X[i, c]
            s1 -= f * X[i, c + 1]
            p += 1
        f = rd[j]
        X[j, c] = s0 * f
        X[j, c + 1] = s1 * f
    for j in range(n - 1, -1, -1):
        f = rd[j]
        y0 = X[j, c] * f
        y1 = X[j, c + 1] * f
        X[j, c] = y0
        X[j, c + 1] = y1
        p = ep[j]
        for i in range(ef[j], j):
            g = ev[p]
            X[i, c] -= g * y0
            X[i, c + 1] -= g * y1
            p += 1


@_njit
def _band_solve_column(ep, ef, ev, rd, X, j0, c):
    """Column c of ``_band_solve_multi``."""
    n = rd.size
    for j in range(j0, n):
        i0 = ef[j] if ef[j] > j0 else j0
        p = ep[j] + i0 - ef[j]
        s = X[j, c]
        for i in range(i0, j):
            s -= ev[p] * X[i, c]
            p += 1
        X[j, c] = s * rd[j]
    for j in range(n - 1, -1, -1):
        y = X[j, c] * rd[j]
        X[j, c] = y
        p = ep[j]
        for i in range(ef[j], j):
            X[i, c] -= ev[p] * y
            p += 1


#: Columns of the cache computed in one multi-right-hand-side solve, and rail nodes ahead of a
#: missing column whose columns are computed with it (the wheels behind will need them soon).
BATCH = 8
AHEAD = 3


@_njit
def _fill_columns(dofs, on, slot, free, nfree, store, rail, ep, ef, ev, rd, node_of, node_dofs):
    """Compute the missing cache columns of the rail DOFs under the wheels in contact, with
    those of the next ``AHEAD`` rail nodes, ``BATCH`` at a time. Returns (columns computed,
    free slots left), or (-1, nfree) if the cache is too small."""
    nw = dofs.shape[0]
    todo = np.empty(4 * nw * (1 + 2 * AHEAD), dtype=np.int64)
    m = 0
    for i in range(nw):  # distinct missing DOFs, marked with -2
        if on[i]:
            for c in range(4):
                j = dofs[i, c]
                if slot[j] == -1:
                    slot[j] = -2
                    todo[m] = j
                    m += 1
    m0 = m
    for q in range(m0):
        nd = node_of[todo[q]]
        if nd < 0:
            continue
        for a in range(1, AHEAD + 1):
            if nd + a >= node_dofs.shape[0]:
                break
            for c in range(2):
                j = node_dofs[nd + a, c]
                if j >= 0 and slot[j] == -1:
                    slot[j] = -2
                    todo[m] = j
                    m += 1
    if m > nfree:
        for q in range(m):
            slot[todo[q]] = -1
        return -1, nfree
    n = rd.size
    for q0 in range(0, m, BATCH):
        r = min(BATCH, m - q0)
        X = np.zeros((n, r))
        j0 = n
        for c in range(r):
            j = todo[q0 + c]
            X[j, c] = 1.0
            j0 = min(j0, j)
        _band_solve_multi(ep, ef, ev, rd, X, j0, r)
        for c in range(r):
            nfree -= 1
            sl = free[nfree]
            for q in range(rail.size):
                store[sl, q] = X[rail[q], c]
            slot[todo[q0 + c]] = sl
    return m, nfree


@_njit
def _rear_node(dofs, on, node_of):
    """The rail node of the rearmost wheel in contact (-1: none)."""
    node_min = -1
    for i in range(dofs.shape[0]):
        if on[i]:
            for c in range(4):
                nd = node_of[dofs[i, c]]
                if nd >= 0 and (node_min < 0 or nd < node_min):
                    node_min = nd
    return node_min


@_njit
def _drop_columns(dofs, on, slot, free, nfree, node_of, rail):
    """Free the columns of rail DOFs two nodes or more behind the rearmost wheel in contact."""
    return _drop_before(_rear_node(dofs, on, node_of) - 2, slot, free, nfree, node_of, rail)


@_njit
def _drop_before(node_min, slot, free, nfree, node_of, rail):
    """Free the columns of rail DOFs at nodes before ``node_min``."""
    if node_min <= 0:
        return nfree
    for q in range(rail.size):
        j = rail[q]
        if slot[j] >= 0 and node_of[j] >= 0 and node_of[j] < node_min:
            free[nfree] = slot[j]
            nfree += 1
            slot[j] = -1
    return nfree


@_njit
def _update_pairs(dofs, on, prev_dofs, prev_on, slot, pos, store, Bp):
    """Pair blocks ``Bp[i, j] = A_S⁻¹[D_i, D_j]`` (4 × 4) between the wheels in contact, read
    from the column cache only for wheels that moved to another element (or came on): the
    cache rows are long, so reading all pairs every step would miss the CPU caches."""
    nw = dofs.shape[0]
    for i in range(nw):
        if not on[i]:
            prev_on[i] = False
            continue
        changed = not prev_on[i]
        for c in range(4):
            if dofs[i, c] != prev_dofs[i, c]:
                changed = True
        if not changed:
            continue
        for j in range(nw):
            if not on[j]:
                continue
            for a in range(4):
                st = slot[dofs[i, a]]
                for b in range(4):
                    val = store[st, pos[dofs[j, b]]]
                    Bp[i, j, a, b] = val
                    Bp[j, i, b, a] = val
        for c in range(4):
            prev_dofs[i, c] = dofs[i, c]
        prev_on[i] = True


@_njit
def _newmark_rhs(u, vel, acc, a0, a2, a3, a1, b2, b3, A, B):
    for i in range(u.size):
        A[i] = a0 * u[i] + a2 * vel[i] + a3 * acc[i]
        B[i] = a1 * u[i] + b2 * vel[i] + b3 * acc[i]


@_njit
def _record_deck(k, u, acc, nV, dp, di, dd, body_dofs, disp_h, acc_h, body_h):
    for p in range(dp.size - 1):
        s = 0.0
        t = 0.0
        for q in range(dp[p], dp[p + 1]):
            s += dd[q] * u[nV + di[q]]
            t += dd[q] * acc[nV + di[q]]
        disp_h[k, p] = s
        acc_h[k, p] = t
    for q in range(body_dofs.size):
        body_h[k, q] = acc[body_dofs[q]]


@_njit
def _wheel_compliance(G, Gvv, Bp, N0, on):
    """``G = Dᵀ A0⁻¹ D`` between the wheelsets: the vehicle block's ``Gvv`` plus, between two
    wheelsets on the rail, ``N_i A_S⁻¹[D_i, D_j] N_jᵀ`` from the pair blocks ``Bp``."""
    nw = Gvv.shape[0]
    for i in range(nw):
        for j in range(nw):
            G[i, j] = Gvv[i, j]
    for i in range(nw):
        if not on[i]:
            continue
        for j in range(nw):
            if not on[j]:
                continue
            s = 0.0
            for ca in range(4):
                t = 0.0
                for cb in range(4):
                    t += Bp[i, j, ca, cb] * N0[j, cb]
                s += N0[i, ca] * t
            G[i, j] += s


@_njit
def rigid_march(
    k0, k1, kb, on_b, dofs_b, N0_b, N1_b, N2_b, r_b, r1_b, r2_b,
    u, vel, acc,
    a0, a1, a2, a3, b2, b3, v, grav,
    mvp, mvi, mvd, cvp, cvi, cvd, fVc, nvp, nvi, nvd, kp, cp, mw, fw, aip, aii, aid, AVinvNVt,
    NVAinvNVt,
    Mp, Mi, Md, Cp, Ci, Cd,
    ep, ef, ev, rd,
    slot, free, nfree_in, store, rail, pos, node_of, node_dofs,
    Bp, prev_dofs, prev_on,
    dp, di, dd, body_dofs,
    disp_h, acc_h, Q_h, body_h, stats,
):  # fmt: skip
    """Rigid-contact steps k0..k1-1 (the numpy Woodbury loop of ``solve_ttbi``).
    ``stats``: [unused, columns computed, free slots]. Returns the step reached.

    ``N_V`` comes as CSR (``nvp``, ``nvi``, ``nvd``: a wheelset's row couples it to the couple of
    body DOFs above it), and a wheelset off the running beam (``on`` False: its shape functions
    are zero) adds nothing to the beam-side sums, so both are skipped: the sums keep their order
    and lose only exact zeros (bitwise the dense loops' results)."""
    nV = fVc.size
    nS = rd.size
    n = nV + nS
    nw = kp.size
    A = np.empty(n)
    B = np.empty(n)
    b = np.empty(n)
    yS = np.empty(nS)
    bS = np.empty(nS)
    yV = np.empty(nV)
    gw = np.empty((nw, 4))
    aw = np.empty(nw)
    hw = np.empty((nw, 4))
    act = np.empty(nw, dtype=np.int64)
    nfree = nfree_in
    for k in range(k0, k1):
        row = k - kb
        on = on_b[row]
        dofs = dofs_b[row]
        N0 = N0_b[row]
        N1 = N1_b[row]
        N2 = N2_b[row]
        r = r_b[row]
        r1 = r1_b[row]
        r2 = r2_b[row]
        got, nfree = _fill_columns(
            dofs, on, slot, free, nfree, store, rail, ep, ef, ev, rd, node_of, node_dofs
        )
        if got < 0:
            stats[2] = nfree
            return k
        stats[1] += got
        _update_pairs(dofs, on, prev_dofs, prev_on, slot, pos, store, Bp)
        _newmark_rhs(u, vel, acc, a0, a2, a3, a1, b2, b3, A, B)
        # vehicle load f_V (eq. 2.6) and the wheel rows of the effective matrix
        for p in range(nV):
            b[p] = fVc[p]
        for i in range(nw):
            w = kp[i] * r[i] + cp[i] * v * r1[i]
            if on[i]:
                be = 0.0
                for c in range(4):
                    be += N0[i, c] * B[nV + dofs[i, c]]
                w -= cp[i] * be
            for q in range(nvp[i], nvp[i + 1]):
                b[nvi[q]] += nvd[q] * w
        _csr_matvec(mvp, mvi, mvd, A, 0, b, 0)
        _csr_matvec(cvp, cvi, cvd, B, 0, b, 0)
        for p in range(nV, n):
            b[p] = 0.0
        _csr_matvec(Mp, Mi, Md, A, nV, b, nV)
        _csr_matvec(Cp, Ci, Cd, B, nV, b, nV)
        for i in range(nw):
            if not on[i]:
                continue
            fT = -(mw[i] * grav + fw[i] + mw[i] * v * v * r2[i] + kp[i] * r[i] + cp[i] * v * r1[i])
            bvw = 0.0
            for q in range(nvp[i], nvp[i + 1]):
                bvw += nvd[q] * B[nvi[q]]
            s0 = 0.0
            s1 = 0.0
            for c in range(4):
                d = nV + dofs[i, c]
                s0 += N0[i, c] * A[d]
                s1 += (cp[i] * N0[i, c] + 2 * mw[i] * v * N1[i, c]) * B[d]
            coef = mw[i] * s0 + s1 - cp[i] * bvw + fT
            for c in range(4):
                b[nV + dofs[i, c]] += N0[i, c] * coef
            ga = kp[i] + a1 * cp[i] + a0 * mw[i]
            gb = v * (cp[i] + 2 * a1 * mw[i])
            gc = mw[i] * v * v
            aw[i] = -(kp[i] + a1 * cp[i])
            for c in range(4):
                gw[i, c] = ga * N0[i, c] + gb * N1[i, c] + gc * N2[i, c]
                hw[i, c] = aw[i] * N0[i, c] - cp[i] * v * N1[i, c]
        for p in range(nV):
            yV[p] = 0.0
        _csr_matvec(aip, aii, aid, b, 0, yV, 0)
        _band_solve(ep, ef, ev, rd, b[nV:], yS)
        na = 0
        for i in range(nw):
            if on[i]:
                act[na] = i
                na += 1
        if na:
            # ZrD[(i, a), j] = Σ_b A_S⁻¹[D_ia, D_jb] N0[j, b]
            ZrD = np.empty((na, 4, na))
            for p in range(na):
                i = act[p]
                for ca in range(4):
                    for q in range(na):
                        j = act[q]
                        t = 0.0
                        for cb in range(4):
                            t += Bp[i, j, ca, cb] * N0[j, cb]
                        ZrD[p, ca, q] = t
            cap = np.zeros((2 * na, 2 * na))
            rhs = np.empty(2 * na)
            for p in range(na):
                i = act[p]
                cap[p, p] = 1.0
                cap[na + p, na + p] = 1.0
                for q in range(na):
                    s = 0.0
                    t = 0.0
                    for ca in range(4):
                        s += gw[i, ca] * ZrD[p, ca, q]
                        t += hw[i, ca] * ZrD[p, ca, q]
                    cap[p, q] += s
                    cap[na + p, q] = t
                    cap[p, na + q] = aw[i] * NVAinvNVt[i, act[q]]
                s = 0.0
                for c in range(nvp[i], nvp[i + 1]):
                    s += nvd[c] * yV[nvi[c]]
                s0 = 0.0
                t = 0.0
                for ca in range(4):
                    y = yS[dofs[i, ca]]
                    s0 += gw[i, ca] * y
                    t += hw[i, ca] * y
                rhs[p] = aw[i] * s + s0
                rhs[na + p] = t
            sol = _lu_solve(cap, rhs)
            for p in range(nV):
                s = 0.0
                for q in range(na):
                    s += AVinvNVt[p, act[q]] * sol[na + q]
                yV[p] -= s
            for p in range(nS):
                bS[p] = b[nV + p]
            for q in range(na):
                i = act[q]
                for c in range(4):
                    bS[dofs[i, c]] -= N0[i, c] * sol[q]
            _band_solve(ep, ef, ev, rd, bS, yS)
        for p in range(nV):
            u[p] = yV[p]
        for p in range(nS):
            u[nV + p] = yS[p]
        for p in range(n):
            vel[p] = a1 * u[p] - B[p]
            acc[p] = a0 * u[p] - A[p]
        _record_deck(k, u, acc, nV, dp, di, dd, body_dofs, disp_h, acc_h, body_h)
        for i in range(nw):
            s_u = 0.0
            s_v = 0.0
            s_a = 0.0
            s_1u = 0.0
            s_1v = 0.0
            s_2u = 0.0
            if on[i]:
                for c in range(4):
                    d = nV + dofs[i, c]
                    s_u += N0[i, c] * u[d]
                    s_v += N0[i, c] * vel[d]
                    s_a += N0[i, c] * acc[d]
                    s_1u += N1[i, c] * u[d]
                    s_1v += N1[i, c] * vel[d]
                    s_2u += N2[i, c] * u[d]
            uw = s_u + r[i]
            uwd = s_v + v * s_1u + v * r1[i]
            uwdd = s_a + 2 * v * s_1v + v * v * s_2u + v * v * r2[i]
            nu = 0.0
            nv = 0.0
            for q in range(nvp[i], nvp[i + 1]):
                nu += nvd[q] * u[nvi[q]]
                nv += nvd[q] * vel[nvi[q]]
            Q_h[k, i] = mw[i] * (uwdd + grav) + fw[i] + kp[i] * (uw - nu) + cp[i] * (uwd - nv)
        if k % 16 == 0 and na:
            nfree = _drop_columns(dofs, on, slot, free, nfree, node_of, rail)
    stats[2] = nfree
    return k1


@_njit
def _csr_matmul(indptr, indices, data, X, x0, out, o0, R):
    """out[o0 + i, :R] += (A X[x0:, :R])_i for the first R columns of X (lanes in the last
    axis), each lane summed in ``_csr_matvec``'s order (so a lane's result is the single
    product's)."""
    s = np.empty(R)
    for i in range(indptr.size - 1):
        for c in range(R):
            s[c] = 0.0
        for p in range(indptr[i], indptr[i + 1]):
            d = data[p]
            j = x0 + indices[p]
            for c in range(R):
                s[c] += d * X[j, c]
        for c in range(R):
            out[o0 + i, c] += s[c]


@_njit
def _hertz_contact_set(G, g, kc, active, idx, delta, max_iter, LUf, pivf, have_full):
    """Figure 2.3 for one lane: the contact forces ``Qa`` of the wheelsets ``idx[:na]`` in
    contact and the compressions ``delta``, iterating the contact set ``active`` (updated in
    place). The factor of the full contact set (every wheelset in contact, the usual state) is
    shared by the lanes of a step: ``LUf`` / ``pivf``, valid when ``have_full[0]``. Returns
    (Qa, na, iterations, settled)."""
    nw = kc.size
    it = 0
    na = 0
    Qa = np.zeros(0)
    settled = True
    while True:
        it += 1
        na = 0
        for i in range(nw):
            if active[i]:
                idx[na] = i
                na += 1
        if na:
            ga = np.empty(na)
            for p in range(na):
                ga[p] = g[idx[p]]
            if na == nw and have_full[0]:
                Qa = _lu_apply(LUf, pivf, ga)
            else:
                Ca = LUf if na == nw else np.empty((na, na))
                for p in range(na):
                    for q in range(na):
                        Ca[p, q] = G[idx[p], idx[q]]
                    Ca[p, p] += 1.0 / kc[idx[p]]
                piv = pivf if na == nw else np.empty(na, dtype=np.int64)
                _lu_factor(Ca, piv)
                if na == nw:
                    have_full[0] = True
                Qa = _lu_apply(Ca, piv, ga)
            for i in range(nw):
                s = 0.0
                for q in range(na):
                    s += G[i, idx[q]] * Qa[q]
                delta[i] = g[i] - s
        else:
            Qa = np.zeros(0)
            for i in range(nw):
                delta[i] = g[i]
        same = True
        for i in range(nw):
            if (delta[i] > 0) != active[i]:
                same = False
        if same:
            break
        if it >= max_iter:
            settled = False
            break
        for i in range(nw):
            active[i] = delta[i] > 0
    return Qa, na, it, settled


@_njit
def hertz_march_batch(
    k0, k1, kb, on_b, dofs_b, N0_b, r_b,
    grp, g_end, u, vel, acc, active,
    a0, a1, a2, a3, b2, b3,
    mvp, mvi, mvd, cvp, cvi, cvd, fV0, wdof, kc, aip, aii, aid, AVinv_w, Gvv,
    Mp, Mi, Md, Cp, Ci, Cd,
    ep, ef, ev, rd,
    slot, free, nfree_in, store, rail, pos, node_of, node_dofs,
    Bp, prev_dofs, prev_on,
    dp, di, dd, body_dofs, max_iter,
    disp_h, acc_h, Q_h, body_h, loss_steps, iterations, unsettled, stats,
):  # fmt: skip
    """Hertz-contact steps k0..k1-1 (the numpy loop of ``_hertz_march_numpy``) for R >= 1
    passages that share the system, the train and the time step, marched together.

    The lanes come in groups that share the wheel positions (one speed): lane l belongs to
    group ``grp[l]``, whose wheel data are ``on_b`` / ``dofs_b`` / ``N0_b`` (steps × groups ×
    wheels ...) and whose steps end at ``g_end`` (a lane is marched while k < its group's end;
    the lanes are ordered by falling end, so the lanes still running are the first ones). Lane
    l has its own state ``u``, ``vel``, ``acc`` (n × R), ``active`` / ``loss_steps`` /
    ``unsettled`` (R × ...), profile ``r_b`` (steps × R × wheels) and histories (R × steps ×
    ...). The substitutions with the track–bridge factor and the sparse products run on all
    running lanes at once; the column cache of ``A_S⁻¹`` is shared; the pair blocks ``Bp``, the
    wheel compliance and the factor of the full contact set are per group; the contact set is
    iterated per lane. Each lane's arithmetic does not depend on the others (the substitutions
    and products sum every lane in one order, a cache column is the same whoever asks for it),
    so a lane equals its passage marched alone to the last bit. ``stats``: [unused, columns
    computed, free slots]. Returns the step reached."""
    nV = fV0.size
    nS = rd.size
    n = nV + nS
    nw = kc.size
    R = u.shape[1]
    Gn = g_end.size
    A = np.empty((n, R))
    B = np.empty((n, R))
    b = np.empty((n, R))
    yS = np.empty((nS, R))
    fS = np.zeros((nS, R))
    yV = np.empty((nV, R))
    G = np.empty((Gn, nw, nw))
    g = np.empty(nw)
    delta = np.empty(nw)
    idx = np.empty(nw, dtype=np.int64)
    Qs = np.zeros((R, nw))
    LUf = np.empty((Gn, nw, nw))
    pivf = np.empty((Gn, nw), dtype=np.int64)
    have_full = np.zeros(Gn, dtype=np.bool_)
    nfree = nfree_in
    for k in range(k0, k1):
        row = k - kb
        Rl = 0  # the lanes still running: the first Rl
        for c in range(R):
            if k < g_end[grp[c]]:
                Rl = c + 1
        for gi in range(Gn):
            if k < g_end[gi]:
                dofs = dofs_b[row, gi]
                on = on_b[row, gi]
                got, nfree = _fill_columns(
                    dofs, on, slot, free, nfree, store, rail, ep, ef, ev, rd, node_of, node_dofs
                )
                if got < 0:
                    stats[2] = nfree
                    return k
                stats[1] += got
        for gi in range(Gn):
            if k < g_end[gi]:
                dofs = dofs_b[row, gi]
                on = on_b[row, gi]
                _update_pairs(dofs, on, prev_dofs[gi], prev_on[gi], slot, pos, store, Bp[gi])
                _wheel_compliance(G[gi], Gvv, Bp[gi], N0_b[row, gi], on)
                have_full[gi] = False  # G is this step's
        for i in range(n):
            for c in range(Rl):
                A[i, c] = a0 * u[i, c] + a2 * vel[i, c] + a3 * acc[i, c]
                B[i, c] = a1 * u[i, c] + b2 * vel[i, c] + b3 * acc[i, c]
        for i in range(nV):
            for c in range(Rl):
                b[i, c] = fV0[i]
        for i in range(nV, n):
            for c in range(Rl):
                b[i, c] = 0.0
        _csr_matmul(mvp, mvi, mvd, A, 0, b, 0, Rl)
        _csr_matmul(cvp, cvi, cvd, B, 0, b, 0, Rl)
        _csr_matmul(Mp, Mi, Md, A, nV, b, nV, Rl)
        _csr_matmul(Cp, Ci, Cd, B, nV, b, nV, Rl)
        for i in range(nV):
            for c in range(Rl):
                yV[i, c] = 0.0
        _csr_matmul(aip, aii, aid, b, 0, yV, 0, Rl)
        for i in range(nS):
            for c in range(Rl):
                yS[i, c] = b[nV + i, c]
        _band_solve_multi(ep, ef, ev, rd, yS, 0, Rl)
        any_on = False
        for c in range(Rl):
            gi = grp[c]
            on = on_b[row, gi]
            dofs = dofs_b[row, gi]
            N0 = N0_b[row, gi]
            for i in range(nw):
                s = 0.0
                for q in range(4):
                    s += N0[i, q] * yS[dofs[i, q], c]
                g[i] = r_b[row, c, i] - (yV[wdof[i], c] - s)
            full = have_full[gi : gi + 1]
            Qa, na, it, settled = _hertz_contact_set(
                G[gi], g, kc, active[c], idx, delta, max_iter, LUf[gi], pivf[gi], full
            )
            if not settled:
                unsettled[c] += 1
            for i in range(nw):
                Qs[c, i] = 0.0
            for q in range(na):
                i = idx[q]
                Qs[c, i] = Qa[q]
                for p in range(nV):
                    yV[p, c] += AVinv_w[p, i] * Qa[q]
                if on[i]:
                    any_on = True
                    for cc in range(4):
                        fS[dofs[i, cc], c] -= Qa[q] * N0[i, cc]
            iterations[c, k] = it
            for i in range(nw):
                if not active[c, i]:
                    loss_steps[c, i] += 1
        if any_on:
            _band_solve_multi(ep, ef, ev, rd, fS, 0, Rl)
            for p in range(nS):
                for c in range(Rl):
                    yS[p, c] += fS[p, c]
                    fS[p, c] = 0.0
        for p in range(nV):
            for c in range(Rl):
                u[p, c] = yV[p, c]
        for p in range(nS):
            for c in range(Rl):
                u[nV + p, c] = yS[p, c]
        for p in range(n):
            for c in range(Rl):
                vel[p, c] = a1 * u[p, c] - B[p, c]
                acc[p, c] = a0 * u[p, c] - A[p, c]
        for c in range(Rl):
            for p in range(dp.size - 1):
                s = 0.0
                t = 0.0
                for q in range(dp[p], dp[p + 1]):
                    s += dd[q] * u[nV + di[q], c]
                    t += dd[q] * acc[nV + di[q], c]
                disp_h[c, k, p] = s
                acc_h[c, k, p] = t
            for q in range(body_dofs.size):
                body_h[c, k, q] = acc[body_dofs[q], c]
            for i in range(nw):
                Q_h[c, k, i] = Qs[c, i]
        if k % 16 == 0:
            rear = -1  # the rearmost wheel in contact of all running groups
            for gi in range(Gn):
                if k < g_end[gi]:
                    nd = _rear_node(dofs_b[row, gi], on_b[row, gi], node_of)
                    if nd >= 0 and (rear < 0 or nd < rear):
                        rear = nd
            nfree = _drop_before(rear - 2, slot, free, nfree, node_of, rail)
    stats[2] = nfree
    return k1
