"""Static influence lines of a beam model, exact for the Euler–Bernoulli beam.

For a unit downward point load the Hermite-cubic FE nodal displacements are exact (the exact
solution between loads is cubic). Inside the loaded element the clamped–clamped particular
solution is added, so deflections are exact everywhere; bending moments and shear forces are
recovered from the element end forces by equilibrium (exact as well), not from the
differentiated FE field.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from eurocheck.structure.beam import BeamModel, hermite

__all__ = ["InfluenceLines", "influence_lines"]


@dataclass
class InfluenceLines:
    """Static response to a unit (1 N) downward load at each of ``load_x_m``.

    All arrays are ``[n_load_x, n_points]`` (``rotation`` is ``[n_load_x, 2]``).

    Attributes
    ----------
    deflection
        Downward deflection at the points [m/N] (downward positive).
    moment
        Bending moment at the points, sagging positive [N·m/N]; at a node, the value just to
        the right of it (just to the left at the far end).
    moment_left
        The same, just to the left of each point (differs only where a rotational spring
        applies a concentrated moment).
    shear
        Shear force at the points [N/N]: the net upward force on the part of the beam left of
        the section, just right of each point (left at the far end).
    shear_left
        The same just left of each point (differs at supports and at the load).
    rotation
        Rotation dw/dx at the two bridge ends [rad/N] (w upward; a downward load in a simply
        supported span gives a negative rotation at the start, positive at the end).
    """

    load_x_m: np.ndarray
    points_m: np.ndarray
    deflection: np.ndarray
    moment: np.ndarray
    moment_left: np.ndarray
    shear: np.ndarray
    shear_left: np.ndarray
    rotation: np.ndarray


def _clamped_deflection(a: np.ndarray, x: np.ndarray, h: np.ndarray, ei: np.ndarray):
    """Downward deflection at x of a clamped–clamped element of length h under a unit downward
    load at a (Roark / any beam table: P b² x² (3aL − 3ax − bx) / (6 EI L³) for x <= a)."""
    b = h - a
    left = x <= a
    xr = h - x
    y_left = b**2 * x**2 * (3 * a * h - 3 * a * x - b * x)
    y_right = a**2 * xr**2 * (3 * b * h - 3 * b * xr - a * xr)
    return np.where(left, y_left, y_right) / (6 * ei * h**3)


def influence_lines(
    beam: BeamModel, load_x_m: np.ndarray, points_m: np.ndarray, chunk: int = 2048
) -> InfluenceLines:
    """Influence lines of deflection, bending moment, shear and end rotation.

    Parameters
    ----------
    beam
        The assembled model (K is factorised once).
    load_x_m
        Positions of the unit load [m], 0..L.
    points_m
        Points where the effects are read [m], 0..L.
    chunk
        Number of load positions solved at once (bounds the memory).

    Returns
    -------
    InfluenceLines
    """
    load_x = np.atleast_1d(np.asarray(load_x_m, dtype=float))
    pts = np.atleast_1d(np.asarray(points_m, dtype=float))
    n_load, n_pts = load_x.size, pts.size
    nn2 = beam.n_full_dofs
    solve = _factorise(beam)

    # Point data (both sides of each point).
    Nw = beam.interpolation_matrix(pts)
    side_data = []
    for side in ("right", "left"):
        e_p, s_p = beam.locate(pts, side)
        if side == "right":
            # at the far end take the last element (locate already clips)
            pass
        h = beam.element_lengths_m[e_p]
        ei = beam.ei_nm2[e_p]
        ke = _ke(ei, h)
        side_data.append((e_p, s_p, ke, beam.element_dofs(e_p)))
    e_pr, s_pr = side_data[0][0], side_data[0][1]
    h_pr = beam.element_lengths_m[e_pr]
    ei_pr = beam.ei_nm2[e_pr]
    # At the far end "right" has no element; locate clips to the last one, which is the left one.

    out = {k: np.empty((n_load, n_pts)) for k in ("w", "m", "ml", "v", "vl")}
    rot = np.empty((n_load, 2))
    for lo in range(0, n_load, chunk):
        xl = load_x[lo : lo + chunk]
        nl = xl.size
        e_l, a_l = beam.locate(xl, "right")
        h_l = beam.element_lengths_m[e_l]
        shp = hermite(a_l, h_l, 0)  # (nl, 4)
        rows = beam.element_dofs(e_l).ravel()
        cols = np.repeat(np.arange(nl), 4)
        f = sp.csr_matrix((-shp.ravel(), (rows, cols)), shape=(nn2, nl)).toarray()
        u = beam.expand(solve(f[beam.free_dofs]))  # (nn2, nl)
        w = -(Nw @ u)  # (n_pts, nl) downward
        same = e_pr[:, None] == e_l[None, :]
        if same.any():
            ip, il = np.nonzero(same)
            w[ip, il] += _clamped_deflection(a_l[il], s_pr[ip], h_pr[ip], ei_pr[ip])
        out["w"][lo : lo + nl] = w.T
        for (e_p, s_p, ke, dofs), km, kv in zip(side_data, ("m", "ml"), ("v", "vl"), strict=True):
            ue = u[dofs]  # (n_pts, 4, nl)
            F = np.einsum("pij,pjl->pil", ke, ue)
            inside = e_p[:, None] == e_l[None, :]
            if inside.any():
                ip, il = np.nonzero(inside)
                F[ip, :, il] += shp[il]  # F = K u - f_eq, f_eq = -N(a)
            s = s_p[:, None]
            arm = np.where(inside, np.maximum(s - a_l[None, :], 0.0), 0.0)
            # a load on the section is left of it for the right limit, right of it for the left
            past = inside & ((a_l[None, :] <= s) if km == "m" else (a_l[None, :] < s))
            out[km][lo : lo + nl] = (F[:, 0, :] * s - F[:, 1, :] - arm).T
            out[kv][lo : lo + nl] = (F[:, 0, :] - past).T
        rot[lo : lo + nl, 0] = u[1]
        rot[lo : lo + nl, 1] = u[2 * beam.n_nodes - 1]
    return InfluenceLines(
        load_x_m=load_x,
        points_m=pts,
        deflection=out["w"],
        moment=out["m"],
        moment_left=out["ml"],
        shear=out["v"],
        shear_left=out["vl"],
        rotation=rot,
    )


def _factorise(beam: BeamModel):
    """A solver for K u = f: banded Cholesky (K is SPD and banded), LU if K is singular-ish."""
    K = beam.K.tocsr()
    n = K.shape[0]
    coo = K.tocoo()
    bw = int(np.max(np.abs(coo.row - coo.col))) if coo.nnz else 0
    if bw > 3:  # hinge DOFs numbered after the nodes: not banded, sparse LU instead
        return spla.splu(beam.K.tocsc()).solve
    ab = np.zeros((bw + 1, n))
    upper = coo.col >= coo.row
    ab[bw + coo.row[upper] - coo.col[upper], coo.col[upper]] = coo.data[upper]
    try:
        c = sla.cholesky_banded(ab, lower=False)
    except np.linalg.LinAlgError:
        lu = spla.splu(beam.K.tocsc())
        return lu.solve
    return lambda f: sla.cho_solve_banded((c, False), f)


def _ke(ei: np.ndarray, h: np.ndarray) -> np.ndarray:
    one = np.ones_like(h)
    ke = np.empty((h.size, 4, 4))
    ke[:, 0] = np.stack([12 * one, 6 * h, -12 * one, 6 * h], -1)
    ke[:, 1] = np.stack([6 * h, 4 * h * h, -6 * h, 2 * h * h], -1)
    ke[:, 2] = np.stack([-12 * one, -6 * h, 12 * one, -6 * h], -1)
    ke[:, 3] = np.stack([6 * h, 2 * h * h, -6 * h, 4 * h * h], -1)
    return ke * (ei / h**3)[:, None, None]
