"""High Speed Load Models HSLM-A and HSLM-B (EN 1991-2 6.4.6.1.1).

The layouts are built from the rule file (``rules/en1991-2.yaml``): the A1..A10 table
(N, D, d, P) and the power-car geometry of rule ``en1991-2.hslm-a``, and the point force P of
rule ``en1991-2.hslm-b``. No number of the standard is written here.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence

import numpy as np

from eurocheck.trains.train import Train

__all__ = ["HSLM_A_RULE", "HSLM_B_RULE", "hslm_a", "hslm_a_names", "hslm_b"]

HSLM_A_RULE = "en1991-2.hslm-a"
HSLM_B_RULE = "en1991-2.hslm-b"

_NAME = re.compile(r"^\s*(?:HSLM[-_ ]?)?(A\d{1,2})\s*$", re.IGNORECASE)


def hslm_a_names(ruleset: Mapping) -> list[str]:
    """The universal trains of the rule table, ``["A1", ..., "A10"]``."""
    return [str(row["train"]) for row in ruleset[HSLM_A_RULE].table.rows]


def _canonical(name: str, available: Sequence[str]) -> str:
    m = _NAME.match(str(name))
    key = m.group(1).upper() if m else None
    if key not in available:
        raise ValueError(
            f"unknown HSLM-A train {name!r}; the universal trains are "
            f"{', '.join('HSLM-' + a for a in available)}"
        )
    return key


def hslm_a_axles(
    n: int, coach_length_m: float, bogie_axle_m: float, power_car_m: Sequence[float], gap_m: float
) -> np.ndarray:
    """Axle positions of one HSLM-A train [m], first axle at 0.

    EN 1991-2 6.4.6.1.1(3), Figure 6.12.

    Parameters
    ----------
    n
        Number of intermediate coaches N.
    coach_length_m
        Coach length D [m]: distance between the centres of consecutive Jacobs bogies, and from
        the coupling point (mid-way across the gap between the power car and the end coach) to
        the centre of the first Jacobs bogie.
    bogie_axle_m
        Axle spacing d of a bogie [m] (Jacobs bogies and the outer bogie of the end coach).
    power_car_m
        Axle positions of the leading power car [m].
    gap_m
        Distance from the last power-car axle to the first end-coach axle [m].

    Returns
    -------
    numpy.ndarray
        2N + 14 ascending axle positions [m]. The train is symmetric; its first-to-last axle length
        is ``2 (x_pc + gap/2) + (N + 2) D`` with x_pc the last power-car axle.

    Notes
    -----
    Layout, front to rear: power car; end coach, whose outer bogie has its first axle ``gap``
    behind the power car and whose inner end rests on the first Jacobs bogie; N intermediate
    coaches on N + 1 Jacobs bogies of centres D apart; the mirrored end coach and power car.
    This reproduces the first-to-last axle lengths of the trains of EN 1991-2 Table 6.3 (A1
    397.525 m ... A9 375.525 m), as do R. Karoumi's ``HSLMA.m`` (repository
    Kawkabi1/HSR_Bridge_dynamic, MATLAB_FEM/HSLMA.m) and A. Andersson's KTH BeamDyn
    ``trainloads.js`` (repository addeKTH/BeamDyn).
    """
    pc = np.asarray(power_car_m, dtype=float)
    pc = pc - pc[0]
    d, dd = float(coach_length_m), float(bogie_axle_m)
    coupling = pc[-1] + gap_m / 2.0
    total = 2.0 * coupling + (n + 2) * d
    front = np.concatenate([pc, [pc[-1] + gap_m, pc[-1] + gap_m + dd]])
    centres = coupling + d * np.arange(1, n + 2)
    jacobs = np.column_stack([centres - dd / 2.0, centres + dd / 2.0]).ravel()
    rear = total - front[::-1]
    return np.concatenate([front, jacobs, rear])


def hslm_a(ruleset: Mapping, names: Sequence[str] | None = None) -> list[Train]:
    """The HSLM-A universal trains.

    EN 1991-2 6.4.6.1.1(3), Table 6.3, Figure 6.12.

    Parameters
    ----------
    ruleset
        The rules in effect (rule ``en1991-2.hslm-a`` supplies the table and the geometry).
    names
        Trains to build, ``"A1"`` .. ``"A10"`` or ``"HSLM-A1"`` (case-insensitive); None for all.

    Returns
    -------
    list of Train
        Named ``"HSLM-A1"`` etc., axle loads P [N], ``regular_spacings_m = (D,)``, ``meta`` with
        N, D [m], d [m], P [N].

    Raises
    ------
    ValueError
        For a name that is not in the table.
    """
    rule = ruleset[HSLM_A_RULE]
    rows = {str(row["train"]): row for row in rule.table.rows}
    available = list(rows)
    keys = available if names is None else [_canonical(n, available) for n in names]
    pc = rule.param("power_car_axles")
    gap = rule.param("power_car_to_end_coach")
    trains = []
    for key in keys:
        row = rows[key]
        n = round(row["N"])
        x = hslm_a_axles(n, row["D"], row["d"], pc, gap)
        trains.append(
            Train(
                name=f"HSLM-{key}",
                axle_positions_m=x,
                axle_loads_n=np.full(x.size, float(row["P"])),
                regular_spacings_m=(float(row["D"]),),
                source=f"{rule.standard} {rule.clause}",
                meta={"N": n, "D_m": float(row["D"]), "d_m": float(row["d"]), "P_n": row["P"]},
            )
        )
    return trains


def hslm_b(ruleset: Mapping, n: int, d_m: float) -> Train:
    """HSLM-B: N point forces P at a uniform spacing d.

    EN 1991-2 6.4.6.1.1(4), Figure 6.13. N and d depend on the span through Figure 6.14,
    whose curves are not publicly confirmed; they must be supplied (case file
    ``analysis.hslm_b: {N: .., d: ..}``).

    Parameters
    ----------
    ruleset
        The rules in effect (rule ``en1991-2.hslm-b`` supplies P).
    n
        Number of point forces N (>= 1).
    d_m
        Uniform spacing d [m] (> 0).

    Returns
    -------
    Train
        Named ``"HSLM-B (N=.., d=.. m)"``, ``regular_spacings_m = (d,)``.
    """
    if int(n) != n or n < 1:
        raise ValueError(f"HSLM-B: N must be a whole number >= 1, got {n!r}")
    if not np.isfinite(d_m) or d_m <= 0:
        raise ValueError(f"HSLM-B: d must be a positive length in m, got {d_m!r}")
    rule = ruleset[HSLM_B_RULE]
    p = float(rule.param("P"))
    n = int(n)
    return Train(
        name=f"HSLM-B (N={n}, d={d_m:g} m)",
        axle_positions_m=np.arange(n) * float(d_m),
        axle_loads_n=np.full(n, p),
        regular_spacings_m=(float(d_m),),
        source=f"{rule.standard} {rule.clause}; N and d as given by the user",
        meta={"N": n, "d_m": float(d_m), "P_n": p},
    )
