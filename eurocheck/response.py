"""The response schema shared by the moving-force and TTBI solvers.

Solvers return a :class:`Response`; the checks read it without knowing how it was computed, and
studies compare models cell by cell. Sign convention: displacements upward positive in the
solvers; the envelope reports the largest *downward* deflection as a positive number.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

#: Columns every envelope table has (``envelopes.csv``, docs/user-guide.md); more may follow.
ENVELOPE_COLUMNS = (
    "model",
    "train",
    "speed_kmh",
    "deck_acc_max_ms2",  # max |deck acceleration| over the point grid, frequency-limited [m/s²]
    "deck_acc_location_m",  # where it occurs, measured from the start of the bridge [m]
    "deck_disp_max_m",  # largest downward deflection, positive [m]
    "deck_disp_location_m",
    "deck_disp_static_max_m",  # same train at crawl speed (static) [m]
    "phi_dyn",  # φ'dyn = max|y_dyn / y_stat| − 1 for the deflection (EN 1991-2 eq. 6.14)
    "moment_max_nm",  # largest sagging moment, dynamic [N·m]
    "moment_min_nm",  # largest hogging moment (negative), dynamic [N·m]
    "moment_static_max_nm",
    "moment_static_min_nm",
    "phi_dyn_moment",  # φ'dyn for the bending moment (sagging)
    "shear_max_n",  # max |shear force|, dynamic [N]
    "end_rotation_max_rad",  # max |rotation| at the bridge ends [rad]
    # TTBI columns (NaN for the moving-force model; TTBI_COLUMNS)
    "wheel_unloading_max",
    "contact_loss_max_s",
    "car_body_acc_max_ms2",
    "deck_acc_unfiltered_max_ms2",  # TTBI: max |deck acceleration| before the low-pass filter
)

TTBI_COLUMNS = (
    "wheel_unloading_max",
    "contact_loss_max_s",
    "car_body_acc_max_ms2",
    "deck_acc_unfiltered_max_ms2",
)


@dataclass
class Modes:
    """Modal properties of the bridge model.

    ``shapes`` are sampled at ``x_m`` (the output points) and scaled to max |φ| = 1;
    ``modal_masses_kg`` are the generalised masses ∫ m φ² dx for that scaling.
    """

    frequencies_hz: np.ndarray
    modal_masses_kg: np.ndarray
    x_m: np.ndarray
    shapes: np.ndarray  # (n_points, n_modes)
    cutoff_hz: float
    cutoff_rule: str  # e.g. "max(30 Hz, 1.5·n0, n3) (EN 1990 A2.4.4.2.1(4)P)"


@dataclass
class TimeHistory:
    """Time histories of one (model, train, speed) case at one deck point."""

    model: str
    train: str
    speed_kmh: float
    location_m: float
    t_s: np.ndarray
    deck_acc_ms2: np.ndarray
    deck_disp_m: np.ndarray  # upward positive, as solved
    quantity: str = "governing deck acceleration"
    #: TTBI only: wheel–rail force of the worst wheel [N] (compressive positive) and the
    #: vertical acceleration of the car body of largest acceleration [m/s²], on ``t_s``.
    wheel_force_n: np.ndarray | None = None
    wheel: str = ""
    car_body_acc_ms2: np.ndarray | None = None
    car_body: str = ""


@dataclass
class PointEnvelopes:
    """Envelopes along the deck: for every output point, the extremes over time of one passage.

    Arrays ``(n_rows, n_points)`` have one row per envelope row (same order as
    ``Response.envelopes``) and one column per point of ``x_m``. Deflections are downward
    positive (as the envelope table); every extreme includes the state at rest (0) before the
    train arrives, so maxima are >= 0 and minima <= 0. The static (crawl) arrays
    ``(n_trains, n_points)`` have one row per train of ``static_trains``.
    """

    x_m: np.ndarray  # output points from the start of the bridge [m]
    deflection_max_m: np.ndarray  # largest downward deflection [m]
    deflection_min_m: np.ndarray  # smallest deflection, i.e. -(largest upward) [m]
    acc_absmax_ms2: np.ndarray  # largest |acceleration|, frequency-limited as the envelope [m/s²]
    moment_max_nm: np.ndarray  # largest sagging moment [N·m]
    moment_min_nm: np.ndarray  # largest hogging moment (negative) [N·m]
    shear_absmax_n: np.ndarray  # largest |shear force| (both sides of the point) [N]
    static_trains: list[str] = field(default_factory=list)
    static_deflection_max_m: np.ndarray | None = None  # crawl, downward positive [m]
    static_moment_max_nm: np.ndarray | None = None  # crawl [N·m]
    static_moment_min_nm: np.ndarray | None = None  # crawl [N·m]

    def along_deck(self, rows: np.ndarray | None = None) -> dict[str, np.ndarray]:
        """The envelope along the deck over the given rows (boolean mask or indices; default
        all): max of the maxima and min of the minima at every point, in the units above."""
        sel = slice(None) if rows is None else np.asarray(rows)

        def hi(a: np.ndarray) -> np.ndarray:
            return a[sel].max(axis=0)

        def lo(a: np.ndarray) -> np.ndarray:
            return a[sel].min(axis=0)

        return {
            "x_m": np.asarray(self.x_m, dtype=float),
            "deflection_max_m": hi(self.deflection_max_m),
            "deflection_min_m": lo(self.deflection_min_m),
            "acc_max_ms2": hi(self.acc_absmax_ms2),
            "moment_max_nm": hi(self.moment_max_nm),
            "moment_min_nm": lo(self.moment_min_nm),
            "shear_max_n": hi(self.shear_absmax_n),
        }


@dataclass
class Response:
    """Everything one model produced for every (train, speed)."""

    model: str
    envelopes: pd.DataFrame  # one row per (train, speed); columns ENVELOPE_COLUMNS (+ more)
    modes: Modes
    histories: list[TimeHistory] = field(default_factory=list)
    #: Damping used: ``zeta`` (structural), ``delta_zeta`` (EN 1991-2 eq. 6.13, 0 if not used),
    #: ``zeta_total``, ``source`` (e.g. "case" or "Table 6.6").
    damping: dict[str, Any] = field(default_factory=dict)
    #: Solver facts the report prints: time step, element length, number of points, speeds,
    #: resonant speeds refined, how accelerations were frequency-limited ("mode truncation at
    #: 30 Hz" or "low-pass filter at ... Hz"), static correction used, load distribution used.
    info: dict[str, Any] = field(default_factory=dict)
    #: Extremes at every output point per envelope row (None where a solver does not give them).
    point_envelopes: PointEnvelopes | None = None

    def governing(self, column: str, largest: bool = True) -> pd.Series:
        """The envelope row with the largest (or smallest) value of ``column``."""
        values = self.envelopes[column]
        if values.isna().all():
            raise ValueError(f"{self.model}: no values of {column}")
        return self.envelopes.loc[values.idxmax() if largest else values.idxmin()]


def empty_envelope() -> pd.DataFrame:
    """An envelope table with the contract's columns and no rows."""
    return pd.DataFrame(
        {
            c: pd.Series(dtype="object" if c in ("model", "train") else "float64")
            for c in ENVELOPE_COLUMNS
        }
    )


@dataclass
class StaticEffects:
    """Unfactored static effects of one static load model or train (EN 1991-2 6.3), from
    influence lines at the most unfavourable position.

    Per-span lists are ordered as the spans; deflections are downward positive.
    """

    load_model: str  # "LM71", "SW/0", "SW/2", or a train name
    deflection_max_m: list[float]  # per span: largest downward deflection within the span
    deflection_location_m: list[float]  # where, from the start of the bridge
    moment_max_nm: float  # largest sagging moment anywhere
    moment_min_nm: float  # largest hogging moment (negative; 0 for a simply supported span)
    shear_max_n: float  # largest |shear force|
    end_rotation_max_rad: float  # largest |rotation| at the two bridge ends
    notes: str = ""  # how the load was placed
