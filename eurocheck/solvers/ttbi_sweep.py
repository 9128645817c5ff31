"""The TTBI model over a speed sweep: one passage per (train, speed[, rail profile]), reduced to
one envelope row each (:data:`~eurocheck.response.ENVELOPE_COLUMNS`), plus the time histories of
the governing case of every train. The speeds and rail profiles of one train are marched
together (:func:`~eurocheck.solvers.ttbi.solve_ttbi_batch`, in the batches of
:mod:`eurocheck.solvers.ttbi_batches`) on one system (the track modelled as far as the fastest passage needs);
results are those of single passages on that system.

How each column is filled
-------------------------
``deck_acc_max_ms2``
    max |deck acceleration| over the output points after a zero-phase low-pass filter at the
    frequency cut-off of the modal model (EN 1990 A2.4.4.2.1(4)P, ``Modes.cutoff_hz``): the
    moving-force model is frequency-limited by truncating its modes there, the TTBI model has
    every frequency of the FE track–bridge system, so it is filtered there by a zero-phase
    low-pass flat to 0.5 % up to the cut-off (:func:`eurocheck.signals.flat_lowpass`, 8th-order
    Butterworth forwards and backwards, -6 dB at about 1.38 × the cut-off): a mode at the
    cut-off is kept whole, as the moving-force model keeps it (a filter -6 dB *at* the cut-off
    would halve it).
    ``deck_acc_unfiltered_max_ms2`` is the unfiltered peak.
``deck_disp_max_m``, ``deck_disp_static_max_m``, ``phi_dyn``
    Largest downward deflection at the points; the static deflection of the same static wheel
    loads crawling over the bare deck (exact FE influence lines, :mod:`eurocheck.structure.
    influence`); φ'dyn = dynamic / static − 1 (EN 1991-2 eq. 6.14 form).
``wheel_unloading_max``, ``wheel_force_max_n``, ``wheel_force_min_n``, ``contact_loss_*``
    From the force history of one wheel of every wheelset (Q, Q0 per wheel: half the
    wheelset's, :func:`wheel_forces_n`) through ``wheel_indices`` (the caller
    passes the EN 14363 procedure; the solvers do not import the checks): the worst wheel
    (largest ΔQ/Q0, largest and smallest filtered force, longest and largest total contact
    loss); ``contact_loss_count`` sums the events of all wheels.
``car_body_acc_max_ms2``, ``car_body_acc_centre_max_ms2``, ``car_body_acc_pivot_max_ms2``
    max |vertical acceleration| of the car bodies (not the bogies) over their centres and the
    points over their bogie pivots (:func:`eurocheck.solvers.car_body.car_body_points`); the
    centres alone; the pivots alone. Low-pass filtered flat up to
    ``TTBISetup.car_body_lowpass_hz`` and taken after a run-in of
    ``TTBISetup.car_body_run_in_periods`` periods of the lowest car-body frequency (the
    vehicles start from rest; the pipeline takes both from rule ``en1990-a2.comfort-levels``).
    The governing history is that of the governing point, filtered. NaN for the SIM and the
    wheel model, which have no car bodies.
``realisation``
    With random rail profiles (``TTBISetup.realisations``): one row per (train, speed,
    realisation), numbered from 0.
``moment_max_nm``, ``moment_min_nm``, ``shear_max_n`` (and their ``*_location_m``)
    The largest sagging and hogging bending moment and |shear| over the points, defined as in
    the moving-force model (``M = EI w''``, the mean of both limits at a node; ``V = EI w'''``
    on both sides of the point) from the bridge DOFs of every step; the state at rest (0)
    included. ``moment_static_*``: the same static wheel loads crawling over the bare deck
    (FE influence lines); ``phi_dyn_moment`` = dynamic / static sagging moment - 1.
End rotation is not recovered from the TTBI model (NaN).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from eurocheck.response import (
    ENVELOPE_COLUMNS,
    CoupledModeRow,
    Damping,
    ModelName,
    Modes,
    PointEnvelopes,
    Reference,
    Response,
    RunInfo,
    TimeHistory,
    TrackBridgeSummary,
    TTBIInfo,
    TTBITrainFacts,
    reference_model,
)
from eurocheck.signals import FLAT_LOWPASS_ORDER, flat_lowpass, flat_lowpass_design
from eurocheck.solvers.car_body import car_body_frequency_hz, car_body_points, max_or_nan
from eurocheck.solvers.moving_force import free_vibration_s
from eurocheck.solvers.ttbi import (
    EXTRA_TRACK_SLEEPERS,
    HertzContact,
    TTBIResult,
    default_track_after_m,
    solve_ttbi_batch,
    solve_ttbi_on_embankment_batch,
)
from eurocheck.solvers.ttbi_batches import batch_size_limit, batched
from eurocheck.structure.beam import BeamModel
from eurocheck.structure.influence import influence_lines
from eurocheck.track.ballasted import BallastedTrack, build_ballasted_system
from eurocheck.track.profiles import Profile
from eurocheck.track.slab import (
    SlabTrack,
    build_slab_system,
    loaded_frequency_per_rail_hz,
    loaded_track_frequency_hz,
    track_stiffness_per_rail_n_m,
)
from eurocheck.trains.train import Train
from eurocheck.trains.vehicles import WHEELS_PER_WHEELSET, VehicleTrain

__all__ = [
    "DT_MAX_S",
    "MAX_HISTORY_SAMPLES",
    "MAX_STEP_DOFS",
    "SECTION_LOCATION_COLUMNS",
    "STEPS_PER_PERIOD",
    "PassageSize",
    "TTBISetup",
    "car_body_evaluation_text",
    "car_body_run_in_s",
    "deck_filter_text",
    "hertz_contact_frequency_hz",
    "passage_end_m",
    "passage_problem",
    "passage_size",
    "solve_ttbi_reference_sweep",
    "solve_ttbi_sweep",
    "static_deflection",
    "static_moment",
    "track_bridge_facts",
    "track_bridge_frequencies_hz",
    "ttbi_time_step",
    "wheel_forces_n",
]

#: Time steps per period of the highest frequency of interest (as the moving-force rule).
STEPS_PER_PERIOD = 20
#: Largest automatic time step [s] (TTB-2D's 1/(2·500 Hz) = 1 ms, with which the TTBI solver
#: was validated; halving it from 1 ms changed the peaks by < 0.2 % on slab track, HSLM-A1,
#: 20 m, 300 km/h: tests/solvers/test_ttbi_slab.py).
DT_MAX_S = 1e-3
#: Mass on the rail for the loaded track frequency [kg]: 1000 kg per rail (thesis §2.3.1).
LOADED_TRACK_MASS_KG = 2000.0

#: Where the moment and shear extremes of an envelope row occur (as the moving-force rows).
SECTION_LOCATION_COLUMNS = ("moment_max_location_m", "moment_min_location_m", "shear_location_m")

#: ``f(t_s, Q_n (n_t × n wheels), Q0_n (n,))`` -> the EN 14363 indices of every wheel (arrays).
WheelIndices = Callable[[np.ndarray, np.ndarray, np.ndarray], dict[str, np.ndarray]]


def hertz_contact_frequency_hz(
    trains: Sequence[VehicleTrain], hertz: HertzContact | None = None
) -> float:
    """The highest wheel-on-contact frequency of the trains with Hertz contact [Hz]:
    ``sqrt((k_H + k_p) / m_w) / 2π`` per wheelset, ``k_H`` the Hertz stiffness linearised at the
    static wheelset load (thesis §2.1.2, eq. 2.8: :meth:`HertzContact.wheelset_stiffness_n_m`),
    ``k_p`` its primary suspension and ``m_w`` its mass: the wheelset bouncing on the contact
    spring against a rail or deck much heavier than it ("hundreds of Hertz", §2.1.2). 0 when no
    wheelset has a mass (the contact spring then acts in series with the suspension only)."""
    h = hertz or HertzContact()
    out = 0.0
    for train in trains:
        tm = train.matrices()
        heavy = tm.wheel_mass_kg > 0
        if not heavy.any():
            continue
        k = h.wheelset_stiffness_n_m(tm.static_wheel_loads_n[heavy]) + tm.kp_n_m[heavy]
        out = max(out, float(np.max(np.sqrt(k / tm.wheel_mass_kg[heavy]))) / (2 * math.pi))
    return out


def deck_filter_text(f_cut_hz: float, dt_s: float) -> str:
    """The deck-acceleration filter of the TTBI rows as text, with its roll-off."""
    f6 = flat_lowpass_design(f_cut_hz, 1.0 / dt_s)
    if f6 is None:
        return f"none: the cut-off {f_cut_hz:.1f} Hz is near the Nyquist frequency of the step"
    return (
        f"low-pass filter flat to 0.5 % up to the cut-off {f_cut_hz:.1f} Hz of the modal model "
        f"(zero-phase {FLAT_LOWPASS_ORDER}th-order Butterworth forwards and backwards: -6 dB at "
        f"{f6:.1f} Hz, 320 dB/decade)"
    )


def ttbi_time_step(
    cutoff_hz: float,
    wheel_filter_hz: float,
    track: BallastedTrack | SlabTrack | None,
    contact_hz: float | None = None,
) -> tuple[float, float, str]:
    """The TTBI time-step rule: ``dt <= 1 / (20 f)`` with f the highest frequency of interest,
    the largest of the deck-acceleration cut-off (EN 1990 A2.4.4.2.1(4)P), the wheel-force
    low-pass frequency (EN 14363), the loaded track frequency (1000 kg per rail, thesis
    §2.3.1) and, with Hertz contact of wheels on the deck itself (no track), the wheel-on-contact
    frequency ``contact_hz`` (:func:`hertz_contact_frequency_hz`: contact loss and its count are
    decided at that frequency); the automatic step is ``min(1 ms, 1/(20 f))``.

    Returns
    -------
    (auto step [s], largest step allowed [s], the rule as text)
    """
    parts = {"cut-off": cutoff_hz, "EN 14363 filter": wheel_filter_hz}
    if track is not None:
        parts["loaded track"] = loaded_track_frequency_hz(track, LOADED_TRACK_MASS_KG)
    if contact_hz:
        parts["Hertz contact"] = contact_hz
    name, f = max(parts.items(), key=lambda kv: kv[1])
    limit = 1.0 / (STEPS_PER_PERIOD * f)
    terms = ", ".join(f"{k} {v:.1f} Hz" for k, v in parts.items())
    rule = (
        f"dt <= 1/({STEPS_PER_PERIOD} f), f = max({terms}) = {f:.1f} Hz ({name}): "
        f"dt <= {limit * 1e3:.3g} ms; auto = min({DT_MAX_S * 1e3:g} ms, {limit * 1e3:.3g} ms)"
    )
    return min(DT_MAX_S, limit), limit, rule


@dataclass(frozen=True)
class TTBISetup:
    """What every passage of the sweep shares (all SI)."""

    track: BallastedTrack | SlabTrack | None
    track_name: str  # e.g. "ballastless (paper-v)" or "none"
    approach_m: float
    contact: str  # "rigid" | "hertz"
    vehicle_model: str  # "full" | "wheel"
    dt_s: float
    dt_rule: str
    profile: Profile | None = None
    profile_name: str = "none (smooth rail)"
    #: Random rail profiles: one passage per (train, speed, realisation) with the k-th profile,
    #: the rows numbered by ``realisation``; empty: one passage per (train, speed) on ``profile``.
    realisations: tuple[Profile, ...] = ()
    #: Free vibration after the last wheelset leaves the deck [s]: the vehicles run on along the
    #: track beyond it (as the moving-force model computes free vibration after its last axle).
    #: None: the moving-force rule (:func:`~eurocheck.solvers.moving_force.free_vibration_s`)
    #: on the sweep's modes (the reference sweep: on its first reference frequency).
    free_vibration_s: float | None = None
    #: Car-body comfort (EN 1990 A2.4.4.3): the car-body accelerations low-pass filtered flat up
    #: to this frequency [Hz] (:func:`~eurocheck.signals.flat_lowpass`; None: unfiltered), and
    #: their maxima taken after this many periods of the train's lowest car-body frequency
    #: (:func:`~eurocheck.solvers.car_body.car_body_frequency_hz`) from the start.
    car_body_lowpass_hz: float | None = None
    car_body_run_in_periods: float = 0.0
    #: Bridge damping (``solve_ttbi``'s ``bridge_damping``) and the bridge modes up to the
    #: cut-off (``bridge_modes``: their coupled frequencies and ζ are recorded).
    bridge_damping: str = "rayleigh"
    bridge_modes: int = 0

    def profiles(self) -> list[tuple[int | None, Profile | None]]:
        """(realisation, profile) of every passage per (train, speed): (None, ``profile``)
        without realisations."""
        return list(enumerate(self.realisations)) or [(None, self.profile)]


#: Most time steps × DOFs of one TTBI passage: its run time grows with the product (about
#: 1 µs per step and DOF measured on slab track, HSLM-A1 at 300 km/h: 1e8 took 50–140 s), so
#: this is half an hour or more. A 400 m train at 100 km/h and 0.27 ms on a 200 m deck is
#: about 7e8; a 30 km approach (an m/km slip) was 2e11, a speed of 1 km/h 2e10.
MAX_STEP_DOFS = 2e9
#: Most history values one TTBI passage records (steps × (the deck points' displacement,
#: acceleration, moment and shears, the contact forces and the car bodies)): 0.8 GB of
#: float64; a speed of 1 km/h asked for 5 GB before an unlocated MemoryError.
MAX_HISTORY_SAMPLES = 1e8


@dataclass(frozen=True)
class PassageSize:
    """The size of one TTBI passage, estimated before it runs (:func:`passage_size`)."""

    travel_m: float  #: distance the first wheelset travels [m]
    track_m: float  #: modelled rail length (0 without a track) [m]
    steps: int
    dofs: int  #: vehicle + track + bridge DOFs (the track's estimated per metre)
    samples: int  #: history values recorded

    @property
    def step_dofs(self) -> float:
        return float(self.steps) * float(self.dofs)


@functools.lru_cache(maxsize=8)
def _track_dofs_per_m(track: BallastedTrack | SlabTrack) -> float:
    """DOFs per metre of the track model (from two short embankment systems)."""
    build = build_slab_system if isinstance(track, SlabTrack) else build_ballasted_system
    n = [build(None, 0.0, track, 0.0, length, (2.0, 10.0)).n_dofs for length in (20.0, 40.0)]
    return (n[1] - n[0]) / 20.0


def passage_size(
    beam: BeamModel,
    vehicles: VehicleTrain,
    speed_ms: float,
    setup: TTBISetup,
    n_points: int,
) -> PassageSize:
    """The steps, DOFs and recorded history values of the passage :func:`_passage` runs, from
    the geometry :func:`~eurocheck.solvers.ttbi.solve_ttbi` uses (start ``setup.approach_m``
    before the deck with a track, end after the free vibration beyond the deck, the whole train on
    the modelled track at both ends plus ``EXTRA_TRACK_SLEEPERS``), without building it."""
    L, train_len = beam.length_m, vehicles.length_m
    approach = setup.approach_m if setup.track is not None else 0.0
    # the passage's end (passage_end_m): the free vibration with the vehicles beyond the deck
    run_out = speed_ms * (setup.free_vibration_s or 0.0)
    travel = approach + L + train_len + run_out
    steps = math.ceil(travel / (speed_ms * setup.dt_s) - 1e-9)
    tm = vehicles.matrices()
    dofs = beam.n_dofs + tm.n_dofs + (tm.n_wheels if setup.contact == "hertz" else 0)
    track_m = 0.0
    if setup.track is not None:
        extra = EXTRA_TRACK_SLEEPERS * setup.track.sleeper_spacing_m
        track_m = (approach + train_len + extra) + L + (train_len + extra + run_out)
        dofs += math.ceil(track_m * _track_dofs_per_m(setup.track))
    return PassageSize(travel, track_m, steps, dofs, _history_samples(steps, tm, n_points))


def _history_samples(steps: int, tm, n_points: int) -> int:
    """The history values a passage of ``steps`` steps records: at every step the deck points'
    displacement and acceleration rows (displacement, moment, two shears), the contact forces
    and the car bodies."""
    bodies = sum(int(np.size(d)) for d in tm.body_bounce_dofs)
    return (steps + 1) * (8 * n_points + 2 * tm.n_wheels + bodies + 2)


def track_bridge_facts(
    setup: TTBISetup,
    bare_hz: Sequence[float],
    zeta: float,
    coupled: Sequence[CoupledModeRow],
) -> TrackBridgeSummary:
    """What the report prints of the TTBI track and the coupled track–bridge system: the
    track's static stiffness per rail and loaded frequency with 1000 kg on one rail (FE, and
    the one-mass value of thesis eq. 2.15), the bare deck's n0 (``bare_hz``: the frequencies of
    the deck of the moving-force model, its full mass) beside the coupled n0, and the ζ each
    bridge mode up to the cut-off has in the coupled model."""
    bare = [float(f) for f in bare_hz]
    rows = [
        dataclasses.replace(m, bare_hz=bare[j] if j < len(bare) else math.nan)
        for j, m in enumerate(coupled)
    ]
    track = setup.track
    k = track_stiffness_per_rail_n_m(track) if track is not None else None
    m = LOADED_TRACK_MASS_KG / 2
    return TrackBridgeSummary(
        track=setup.track_name,
        track_source=getattr(track, "source", "") if track is not None else "",
        track_stiffness_per_rail_n_m=k,
        loaded_frequency_hz=loaded_frequency_per_rail_hz(track, m) if track is not None else None,
        loaded_frequency_one_mass_hz=(math.sqrt(k / m) / (2 * math.pi) if k is not None else None),
        loaded_mass_per_rail_kg=m,
        bare_n0_hz=bare[0],
        coupled_n0_hz=coupled[0].coupled_hz if coupled else None,
        bridge_damping=setup.bridge_damping,
        zeta_target=zeta,
        modes=rows,
    )


def _crawl(
    beam: BeamModel,
    points_m: np.ndarray,
    offsets_m: np.ndarray,
    loads_n: np.ndarray,
    effect: str,
) -> np.ndarray:
    """An influence-line ``effect`` ("deflection" or "moment") of the loads crawling over the
    bare deck at the points, for every front position (every <= 0.05 m): (fronts × points)."""
    L = beam.length_m
    load_x = np.linspace(0.0, L, max(401, int(L / 0.05) + 1))
    il = getattr(influence_lines(beam, load_x, points_m), effect)
    offs = np.asarray(offsets_m, dtype=float)
    q = np.asarray(loads_n, dtype=float)
    fronts = np.linspace(0.0, L + offs[-1], max(2, int((L + offs[-1]) / 0.05) + 1))
    h = load_x[1] - load_x[0]
    out = np.zeros((fronts.size, points_m.size))
    for o, p in zip(offs, q, strict=True):
        x = fronts - o
        inside = (x >= 0) & (x <= L)
        if not inside.any():
            continue
        s = np.clip(x[inside] / h, 0, load_x.size - 1)
        i0 = np.minimum(np.floor(s).astype(int), load_x.size - 2)
        w = s - i0
        out[inside] += p * ((1 - w)[:, None] * il[i0] + w[:, None] * il[i0 + 1])
    return out


def static_deflection(
    beam: BeamModel, points_m: np.ndarray, offsets_m: np.ndarray, loads_n: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Static downward deflection at ``points_m`` of the loads crawling over the bare deck:
    per point the largest over the front positions (every <= 0.05 m), from exact FE influence
    lines. Returns the per-point maxima [m] and the point of the largest [m]."""
    per_point = _crawl(beam, points_m, offsets_m, loads_n, "deflection").max(axis=0)
    return per_point, float(points_m[int(np.argmax(per_point))])


def static_moment(
    beam: BeamModel, points_m: np.ndarray, offsets_m: np.ndarray, loads_n: np.ndarray
) -> tuple[float, float]:
    """Largest sagging and hogging (negative, or 0) static bending moment over ``points_m`` of
    the loads crawling over the bare deck (exact FE influence lines, fronts every <= 0.05 m)
    [N·m], the state at rest included."""
    m = _crawl(beam, points_m, offsets_m, loads_n, "moment")
    return max(float(m.max()), 0.0), min(float(m.min()), 0.0)


#: Track modelled beside the deck for the track–bridge frequencies [m]: the embankment track's
#: own modes lie far above the deck's (rail on pads and sleepers on the ground), so a short
#: length on either side only holds the deck's end conditions.
COUPLED_TRACK_BESIDE_M = 10.0


def track_bridge_frequencies_hz(
    beam: BeamModel, track: BallastedTrack | SlabTrack | None, count: int
) -> list[float]:
    """The lowest ``count`` natural frequencies [Hz] of the deck modes of the track–bridge
    system the TTBI model runs on (the deck with the track on it, without the vehicles): its
    resonances are at these frequencies, not at the bare deck's (the track's mass is part of
    the deck's in the moving-force model, the track's stiffness is not). The deck modes are
    those :func:`~eurocheck.track.system.coupled_bridge_modes` matches to the bare deck's (MAC
    on the bridge DOFs), the ones whose damping the coupled model sets. Without a track: the
    bare deck's own frequencies."""
    from eurocheck.track.ballasted import build_ballasted_system
    from eurocheck.track.slab import build_slab_system
    from eurocheck.track.system import bare_bridge_system, coupled_bridge_modes

    if count < 1:
        return []
    if track is None:
        S = bare_bridge_system(beam, 0.0)
    else:
        build = build_slab_system if isinstance(track, SlabTrack) else build_ballasted_system
        S = build(beam, 0.0, track, COUPLED_TRACK_BESIDE_M, COUPLED_TRACK_BESIDE_M)
    return sorted(m.coupled_hz for m in coupled_bridge_modes(S, count))


def passage_end_m(
    bridge_length_m: float, vehicles: VehicleTrain, speed_ms: float, free_vibration_s: float
) -> float:
    """Position of the first wheelset at the end of a passage [m]: the last wheelset at the end
    of the deck, then ``free_vibration_s`` more at the speed (the free vibration of the deck,
    the vehicles running on the track beyond it)."""
    return bridge_length_m + vehicles.length_m + speed_ms * free_vibration_s


#: The "realisation" of the smooth-rail lane that :func:`solve_ttbi_sweep` runs alongside the
#: rail profiles (``smooth_alongside``).
SMOOTH = "smooth"


def _batch_limit(trains, v_min: float, setup: TTBISetup, bridge_length_m: float, t_free: float,
                 n_points: int) -> int:  # fmt: skip
    """:func:`batch_size_limit` of a sweep: for its longest passage (the slowest speed, from the
    start to :func:`passage_end_m`) of every train."""
    x0 = -setup.approach_m if setup.track is not None else 0.0
    limits = []
    for _, vt in trains:
        travel = passage_end_m(bridge_length_m, vt, v_min, t_free) - x0
        steps = math.ceil(travel / (v_min * setup.dt_s))
        limits.append(batch_size_limit(_history_samples(steps, vt.matrices(), n_points)))
    return min(limits)


def _track_after_m(setup: TTBISetup, bridge_length_m: float, vehicles: VehicleTrain,
                   speeds_ms, t_free: float) -> float | None:  # fmt: skip
    """The track after the bridge for every passage of a train in a sweep: as far as the
    fastest speed's passage needs (:func:`passage_end_m`), so that all the train's passages share
    one system whichever batch they are marched in."""
    if setup.track is None:
        return None
    x_end = passage_end_m(bridge_length_m, vehicles, float(np.max(speeds_ms)), t_free)
    return default_track_after_m(setup.track, bridge_length_m, x_end)


def _passage(args: tuple) -> list[TTBIResult]:
    """The passages of one batch: a train at several (speed, rail profile) (module level so
    that it pickles for the process pool)."""
    beam, vehicles, speeds, zeta, points, setup, profiles, t_free, track_after = args
    return solve_ttbi_batch(
        beam,
        vehicles,
        speeds,
        profiles=profiles,
        bridge_damping_ratio=zeta,
        dt_s=setup.dt_s,
        track=setup.track,
        x_start_m=-setup.approach_m if setup.track is not None else None,
        x_end_m=[passage_end_m(beam.length_m, vehicles, v, t_free) for v in speeds],
        track_after_m=track_after,
        points_m=points,
        contact=setup.contact,
        bridge_damping=setup.bridge_damping,
        bridge_modes=setup.bridge_modes,
    )


def passage_problem(r: TTBIResult, car_body_acc_ms2: np.ndarray | None = None) -> str | None:
    """Why the passage ``r`` cannot be assessed, or ``None``: a history that is not finite (the
    deck, the wheel–rail forces, the bodies, ``car_body_acc_ms2`` at the car-body points), a
    wheelset never in contact with the rail (its force never compressive: it left the rail at
    t = 0), or a deck that no wheel ever loaded. Each would otherwise read as a small response,
    and a small response passes."""
    parts = {
        "deck displacement": r.deck_disp_m,
        "deck acceleration": r.deck_acc_ms2,
        "wheel–rail force": r.contact_force_n,
        "body acceleration": r.body_acc_ms2,
        "car-body acceleration": car_body_acc_ms2,
    }
    bad = [k for k, a in parts.items() if a is not None and not np.isfinite(a).all()]
    if bad:
        return (
            f"the {', '.join(bad)} {'history is' if len(bad) == 1 else 'histories are'} not finite"
        )
    never = np.nonzero(~(r.contact_force_n > 0).any(axis=0))[0]
    if never.size:
        return (
            f"wheelset {int(never[0]) + 1} (of {r.contact_force_n.shape[1]}) is never in "
            "contact with the rail"
        )
    if r.deck_disp_m.size and not np.abs(r.deck_disp_m).max() > 0:
        return "no wheel ever loads the deck"
    return None


def _refuse(problem: str | None, train: str, v: float, k: int | str | None, model: str) -> None:
    if problem is not None:
        which = {None: "", SMOOTH: ", smooth rail"}.get(k, f", rail profile realisation {k}")
        raise ValueError(
            f"{model}: the passage of {train!r} at {v * 3.6:.4g} km/h{which} cannot be assessed: "
            f"{problem}; check the vehicle data (masses, suspensions) and the contact model"
        )


def _section_extremes(r: TTBIResult) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Largest sagging and hogging moment and |shear| at every point, the state at rest (0)
    included, as the moving-force model's point envelopes."""
    return (
        np.maximum(r.deck_moment_max_nm, 0.0),
        np.minimum(r.deck_moment_min_nm, 0.0),
        r.deck_shear_absmax_n,
    )


def _section_columns(pts, m_max, m_min, v_abs, m_stat_max, m_stat_min) -> dict[str, float]:
    """The moment and shear columns of an envelope row (as the moving-force model's)."""
    i_max, i_min, i_v = int(np.argmax(m_max)), int(np.argmin(m_min)), int(np.argmax(v_abs))
    return {
        "moment_max_nm": float(m_max[i_max]),
        "moment_min_nm": float(m_min[i_min]),
        "moment_static_max_nm": m_stat_max,
        "moment_static_min_nm": m_stat_min,
        "phi_dyn_moment": float(m_max[i_max]) / m_stat_max - 1.0 if m_stat_max > 0 else math.nan,
        "shear_max_n": float(v_abs[i_v]),
        **dict(zip(SECTION_LOCATION_COLUMNS, (float(pts[i]) for i in (i_max, i_min, i_v)),
                   strict=True)),
    }  # fmt: skip


def _reference_passage(args: tuple) -> list[TTBIResult]:
    """The passages of one batch without the bridge (module level so that it pickles)."""
    vehicles, speeds, setup, bridge_length_m, freqs, profiles, t_free, track_after = args
    return solve_ttbi_on_embankment_batch(
        vehicles,
        speeds,
        profiles=profiles,
        track=setup.track,
        bridge_length_m=bridge_length_m,
        reference_frequencies_hz=freqs,
        dt_s=setup.dt_s,
        x_start_m=-setup.approach_m,
        x_end_m=[passage_end_m(bridge_length_m, vehicles, v, t_free) for v in speeds],
        track_after_m=track_after,
        contact=setup.contact,
    )


def wheel_forces_n(r: TTBIResult) -> tuple[np.ndarray, np.ndarray]:
    """The force Q of one wheel of every wheelset (``n_t × n_wheelsets``) and its static load
    Q0 [N]: the solver's wheelset (both wheels) forces over
    :data:`~eurocheck.trains.vehicles.WHEELS_PER_WHEELSET`, as EN 14363 limits them."""
    n = WHEELS_PER_WHEELSET
    return r.contact_force_n / n, np.asarray(r.static_wheel_loads_n, dtype=float) / n


def _wheel_columns(r: TTBIResult, wheel_indices: WheelIndices) -> tuple[dict[str, float], int]:
    """The EN 14363 columns of the worst wheel (forces per wheel), and the index of the
    wheelset of largest ΔQ/Q0. The wheels go to ``wheel_indices`` at once (their forces as
    the columns of one array: one filter call instead of one per wheel)."""
    q, q0 = wheel_forces_n(r)
    per = wheel_indices(r.t_s, q, q0)
    unl = np.asarray(per["wheel_unloading_max"], dtype=float)
    worst = int(np.argmax(unl))
    return {
        "wheel_unloading_max": float(unl.max()),
        "contact_loss_max_s": float(np.max(per["contact_loss_max_s"])),
        "wheel_force_max_n": float(np.max(per["wheel_force_max_n"])),
        "wheel_force_min_n": float((q0 * (1.0 - unl)).min()),
        "contact_loss_count": float(sum(per["contact_loss_count"])),
        "contact_loss_total_s": float(np.max(per["contact_loss_total_s"])),
    }, worst


@dataclass(frozen=True)
class _VehicleColumns:
    """The wheel and car-body columns of one passage (with and without the bridge alike) and
    what the governing history needs of them."""

    columns: dict[str, float]
    worst_wheel: int
    car_body_names: tuple[str, ...]
    car_body_acc_ms2: np.ndarray  # histories at the car-body points (n_t × n_points)
    car_body_acc: np.ndarray  # max |acceleration| at every car-body point [m/s²]


def car_body_evaluation_text(setup: TTBISetup) -> str:
    """How the car-body accelerations of the rows are taken, as text."""
    band = (
        "unfiltered"
        if setup.car_body_lowpass_hz is None
        else f"low-pass filtered flat (0.5 %) up to {setup.car_body_lowpass_hz:g} Hz"
    )
    run_in = (
        "from the start of the passage"
        if not setup.car_body_run_in_periods
        else f"after a run-in of {setup.car_body_run_in_periods:g} × the period of the lowest "
        "car-body frequency from the start (the vehicles start from rest)"
    )
    return f"car-body acceleration {band}, {run_in}"


def car_body_run_in_s(vehicles: VehicleTrain, periods: float) -> float:
    """The run-in before the car-body comfort evaluation [s]: ``periods`` periods of the lowest
    car-body frequency of ``vehicles`` (0 without car bodies)."""
    f = car_body_frequency_hz(vehicles)
    return 0.0 if f is None else float(periods) / f


def _vehicle_columns(
    r: TTBIResult, vehicles: VehicleTrain, wheel_indices: WheelIndices, setup: TTBISetup
) -> _VehicleColumns:
    wheel, worst = _wheel_columns(r, wheel_indices)
    cbp = car_body_points(r, vehicles)
    acc = cbp.acc_ms2
    if setup.car_body_lowpass_hz is not None and acc.size:
        acc = flat_lowpass(r.t_s, acc, setup.car_body_lowpass_hz)
    after = r.t_s >= car_body_run_in_s(vehicles, setup.car_body_run_in_periods) - 1e-12
    cb_acc = np.abs(acc[after]).max(axis=0) if after.any() else np.full(acc.shape[1], math.nan)
    cols = {
        "car_body_acc_max_ms2": max_or_nan(cb_acc),
        "car_body_acc_centre_max_ms2": max_or_nan(cb_acc[cbp.centre]),
        "car_body_acc_pivot_max_ms2": max_or_nan(cb_acc[~cbp.centre]),
        **wheel,
    }
    return _VehicleColumns(cols, worst, cbp.names, acc, cb_acc)


def _envelope_row(model: str, train: str, v: float, values: dict[str, Any]) -> dict[str, Any]:
    """One envelope row: every contract column (NaN unless given), then the extra ones."""
    row: dict[str, Any] = {c: math.nan for c in ENVELOPE_COLUMNS}
    row.update(model=model, train=train, speed_kmh=v * 3.6, **values)
    return row


def _envelope_table(rows: list[dict[str, Any]]) -> pd.DataFrame:
    env = pd.DataFrame(rows)
    return env[list(ENVELOPE_COLUMNS) + [c for c in env.columns if c not in ENVELOPE_COLUMNS]]


def solve_ttbi_sweep(
    beam: BeamModel,
    modes: Modes,
    trains: Sequence[tuple[Train, VehicleTrain]],
    speeds_ms: np.ndarray,
    *,
    zeta: float,
    points_m: np.ndarray,
    setup: TTBISetup,
    wheel_indices: WheelIndices,
    model: str = ModelName.TTBI,
    jobs: int = 1,
    progress: Callable[[int, int], None] | None = None,
    smooth_alongside: bool = False,
) -> Response:
    """The TTBI model for every (train, speed): envelope rows, governing histories, facts.

    Parameters
    ----------
    beam, modes
        The deck and its modes (``modes.cutoff_hz`` is the acceleration filter frequency).
    trains
        Each train as the moving-force model sees it (name, axles for the static deflection)
        with its vehicles (same wheelset positions and static loads).
    speeds_ms
        Speeds [m/s].
    zeta
        Bridge damping ratio (Rayleigh at the first two bending modes of the bare deck).
    points_m
        Deck output points [m].
    setup
        Track, contact, vehicle model, time step and profile.
    wheel_indices
        ``f(t_s, Q_n, Q0_n) -> dict`` with ``wheel_unloading_max``, ``wheel_force_max_n``,
        ``contact_loss_count``, ``contact_loss_max_s``, ``contact_loss_total_s`` of every wheel
        (``Q_n`` n_t × n, ``Q0_n`` (n,): arrays of n; EN 14363:
        :func:`eurocheck.checks.en14363.wheel_force_indices`).
    jobs
        Worker processes over the passages; results are identical for any ``jobs``.
    progress
        ``progress(done, total)`` after each passage.
    smooth_alongside
        Also run every (train, speed) on the smooth rail, in the same batches as the rail
        profiles (one more lane, no idle worker while it runs alone): its rows, as a sweep of
        ``setup`` without profiles gives them, are ``Response.smooth_envelopes``; the
        envelopes, histories and facts are those of the profiles only.
    """
    speeds = np.atleast_1d(np.asarray(speeds_ms, dtype=float))
    pts = np.asarray(points_m, dtype=float)
    f_c = float(modes.cutoff_hz)
    profiles = setup.profiles()
    if smooth_alongside:
        profiles = [*profiles, (SMOOTH, None)]
    tasks = [(tr, vt, float(v), k, p) for tr, vt in trains for v in speeds for k, p in profiles]
    smooth_rows: list[dict[str, Any]] = []
    statics = {
        tr.name: static_deflection(beam, pts, tr.axle_positions_m, tr.axle_loads_n)
        for tr, _ in trains
    }
    static_moments = {
        tr.name: static_moment(beam, pts, tr.axle_positions_m, tr.axle_loads_n) for tr, _ in trains
    }
    t_free = (
        free_vibration_s(modes.frequencies_hz)
        if setup.free_vibration_s is None
        else float(setup.free_vibration_s)
    )

    def args_of(vt, vs, ps):
        after = _track_after_m(setup, beam.length_m, vt, speeds, t_free)
        return beam, vt, vs, zeta, pts, setup, ps, t_free, after

    limit = _batch_limit(trains, float(speeds.min()), setup, beam.length_m, t_free, pts.size)
    results_iter = batched(_passage, tasks, speeds.size * len(profiles), jobs, args_of, limit)
    rows: list[dict[str, Any]] = []
    # per row: down, up, |acc|, sagging, hogging, |shear| at every point
    per_point: list[tuple[np.ndarray, ...]] = []
    best: dict[str, tuple[float, dict[str, Any]]] = {}
    facts: dict[str, TTBITrainFacts] = {}
    tension = False
    for n, ((train, vt, v, k, _), r) in enumerate(zip(tasks, results_iter, strict=True)):
        vc = _vehicle_columns(r, vt, wheel_indices, setup)
        _refuse(passage_problem(r, vc.car_body_acc_ms2), train.name, v, k, model)
        acc_f = flat_lowpass(r.t_s, r.deck_acc_ms2, f_c)
        acc_pt = np.abs(acc_f).max(axis=0)
        ia = int(np.argmax(acc_pt))
        down = -r.deck_disp_m.min(axis=0)
        idn = int(np.argmax(down))
        # extremes at every deck point, including the state at rest (0) as the MF model
        sections = _section_extremes(r)
        stat, stat_at = statics[train.name]
        deck = {
            "deck_acc_max_ms2": float(acc_pt[ia]),
            "deck_acc_location_m": float(pts[ia]),
            "deck_disp_max_m": float(down[idn]),
            "deck_disp_location_m": float(pts[idn]),
            "deck_disp_static_max_m": float(stat.max()),
            "phi_dyn": float(down[idn] / stat.max() - 1.0) if stat.max() > 0 else math.nan,
            "deck_acc_unfiltered_max_ms2": float(np.abs(r.deck_acc_ms2).max()),
            "car_body_acc_max_ms2": vc.columns["car_body_acc_max_ms2"],
            "deck_disp_static_location_m": stat_at,
            **_section_columns(pts, *sections, *static_moments[train.name]),
        }
        if k == SMOOTH:  # the smooth rail marched alongside: its own table, nothing else
            smooth_rows.append(_envelope_row(model, train.name, v, {**deck, **vc.columns}))
            if progress is not None:
                progress(n + 1, len(tasks))
            continue
        per_point.append(
            (np.maximum(down, 0.0), np.minimum(-r.deck_disp_m.max(axis=0), 0.0), acc_pt,
             *sections)
        )  # fmt: skip
        realisation = {} if k is None else {"realisation": k}
        rows.append(_envelope_row(model, train.name, v, {**deck, **vc.columns, **realisation}))
        tension = tension or bool(r.info.get("contact_tension"))
        facts.setdefault(
            train.name,
            TTBITrainFacts(
                n_dofs=r.info["n_dofs"],
                n_vehicle_dofs=r.info["n_vehicle_dofs"],
                n_track_bridge_dofs=r.info["n_track_bridge_dofs"],
                n_wheels=r.info["n_wheels"],
                rail_extent_m=list(r.info["rail_extent_m"]),
                bridge_rayleigh=r.info.get("bridge_rayleigh"),
                reference_frequencies_hz=list(r.info["reference_frequencies_hz"]),
                car_body_run_in_s=car_body_run_in_s(vt, setup.car_body_run_in_periods),
                bridge_damping=r.info.get("bridge_damping"),
                coupled_bridge_modes=[
                    CoupledModeRow(**m) for m in r.info.get("coupled_bridge_modes", [])
                ],
            ),
        )
        facts[train.name].steps_max = max(facts[train.name].steps_max, int(r.info["n_steps"]))
        if train.name not in best or acc_pt[ia] > best[train.name][0]:
            worst = vc.worst_wheel
            body = int(np.argmax(vc.car_body_acc)) if vc.car_body_acc.size else None
            best[train.name] = (
                float(acc_pt[ia]),
                {
                    "speed_kmh": v * 3.6,
                    "realisation": k,
                    "location_m": float(pts[ia]),
                    "t_s": r.t_s,
                    "deck_acc_ms2": acc_f[:, ia].copy(),
                    "deck_disp_m": r.deck_disp_m[:, ia].copy(),
                    "wheel_force_n": wheel_forces_n(r)[0][:, worst].copy(),
                    "wheel": f"a wheel of wheelset {worst + 1}",
                    "car_body_acc_ms2": vc.car_body_acc_ms2[:, body].copy()
                    if body is not None
                    else None,
                    "car_body": vc.car_body_names[body] if body is not None else "",
                },
            )
        if progress is not None:
            progress(n + 1, len(tasks))
    env = _envelope_table(rows)
    histories = [
        TimeHistory(
            model=model,
            train=name,
            speed_kmh=h["speed_kmh"],
            location_m=h["location_m"],
            t_s=h["t_s"],
            deck_acc_ms2=h["deck_acc_ms2"],
            deck_disp_m=h["deck_disp_m"],
            quantity=f"deck acceleration (low-pass {f_c:.1f} Hz) and deflection at the governing "
            "point"
            + (
                "" if h["realisation"] is None else f", rail profile realisation {h['realisation']}"
            ),
            wheel_force_n=h["wheel_force_n"],
            wheel=h["wheel"],
            car_body_acc_ms2=h["car_body_acc_ms2"],
            car_body=h["car_body"],
        )
        for name, (_, h) in best.items()
    ]
    first = next(iter(facts.values()), None)
    coupled = first.coupled_bridge_modes if first is not None else []
    info = RunInfo(
        frequency_limit=deck_filter_text(f_c, setup.dt_s),
        time_step_s=setup.dt_s,
        time_step_rule=setup.dt_rule,
        free_vibration_s=t_free,
        element_length_m=float(beam.element_lengths_m.max()),
        n_points=int(pts.size),
        speeds_kmh=(speeds * 3.6).tolist(),
        ttbi=TTBIInfo(
            track=setup.track_name,
            approach_length_m=setup.approach_m if setup.track is not None else None,
            car_body_evaluation=car_body_evaluation_text(setup),
            passage_end=f"free vibration {t_free:.3g} s after the last wheelset leaves the deck "
            "(the moving-force rule), the vehicles running on beyond it",
            contact=setup.contact,
            vehicle_model=setup.vehicle_model,
            rail_irregularity=setup.profile_name,
            realisations=len(setup.realisations) or None,
            trains=facts,
            contact_tension=tension,
            static_deflection="static wheel loads crawling over the bare deck (FE influence lines)",
            track_bridge=track_bridge_facts(setup, modes.frequencies_hz, float(zeta), coupled),
        ),
    )
    damping = Damping(
        zeta=float(zeta),
        bridge_damping=setup.bridge_damping,
        how=(first.bridge_damping if first is not None else None)
        or "Rayleigh: bridge damping at its first two bending modes",
    )

    def stacked(i: int) -> np.ndarray:
        return np.array([p[i] for p in per_point]).reshape(-1, pts.size)

    points = PointEnvelopes(
        x_m=pts,
        deflection_max_m=stacked(0),
        deflection_min_m=stacked(1),
        acc_absmax_ms2=stacked(2),
        moment_max_nm=stacked(3),
        moment_min_nm=stacked(4),
        shear_absmax_n=stacked(5),
    )
    return Response(
        model=model,
        envelopes=env,
        modes=modes,
        histories=histories,
        damping=damping,
        info=info,
        point_envelopes=points,
        smooth_envelopes=_envelope_table(smooth_rows) if smooth_rows else None,
    )


def solve_ttbi_reference_sweep(
    trains: Sequence[tuple[Train, VehicleTrain]],
    speeds_ms: np.ndarray,
    *,
    setup: TTBISetup,
    bridge_length_m: float,
    reference_frequencies_hz: tuple[float, float],
    wheel_indices: WheelIndices,
    model: str = reference_model(ModelName.TTBI, Reference.NO_BRIDGE),
    jobs: int = 1,
    progress: Callable[[int, int], None] | None = None,
) -> pd.DataFrame:
    """The reference without the bridge: every (train, speed) of :func:`solve_ttbi_sweep` run
    on the same track on embankment over its whole length
    (:func:`~eurocheck.solvers.ttbi.solve_ttbi_on_embankment`): the same coordinates, start
    (``setup.approach_m`` before x = 0), end, time step, contact and profile.

    Parameters
    ----------
    trains, speeds_ms, setup, wheel_indices, jobs, progress
        As :func:`solve_ttbi_sweep`; ``setup.track`` must be a track (not ``None``).
    bridge_length_m
        Length of the bridge the track replaces [m] (the passage ends as with the bridge:
        :func:`passage_end_m`, the free vibration included).
    reference_frequencies_hz
        The Rayleigh reference frequencies of the passages with the bridge (the rail's
        damping): :func:`eurocheck.track.system.bridge_reference_frequencies` of the deck.
    model
        The ``model`` column of the rows.

    Returns
    -------
    pandas.DataFrame
        One row per (train, speed[, realisation]) with the columns of
        :func:`solve_ttbi_sweep`'s envelope rows: the wheel and car-body columns filled, the
        deck columns NaN.
    """
    if setup.track is None:
        raise ValueError("the reference without the bridge needs a track")
    speeds = np.atleast_1d(np.asarray(speeds_ms, dtype=float))
    tasks = [
        (tr, vt, float(v), k, p) for tr, vt in trains for v in speeds for k, p in setup.profiles()
    ]
    freqs = (float(reference_frequencies_hz[0]), float(reference_frequencies_hz[1]))
    t_free = (
        free_vibration_s(freqs[:1])
        if setup.free_vibration_s is None
        else float(setup.free_vibration_s)
    )
    rows = []

    def args_of(vt, vs, ps):
        after = _track_after_m(setup, float(bridge_length_m), vt, speeds, t_free)
        return vt, vs, setup, float(bridge_length_m), freqs, ps, t_free, after

    limit = _batch_limit(trains, float(speeds.min()), setup, float(bridge_length_m), t_free, 0)
    results = batched(_reference_passage, tasks, speeds.size * len(setup.profiles()), jobs,
                       args_of, limit)  # fmt: skip
    for n, ((train, vt, v, k, _), r) in enumerate(zip(tasks, results, strict=True)):
        vc = _vehicle_columns(r, vt, wheel_indices, setup)
        _refuse(passage_problem(r, vc.car_body_acc_ms2), train.name, v, k, model)
        deck = dict.fromkeys(("deck_disp_static_location_m", *SECTION_LOCATION_COLUMNS), math.nan)
        realisation = {} if k is None else {"realisation": k}
        rows.append(_envelope_row(model, train.name, v, {**deck, **vc.columns, **realisation}))
        if progress is not None:
            progress(n + 1, len(tasks))
    return _envelope_table(rows)
