"""Train–track–bridge interaction (TTBI) solver: coupled vehicle–track–bridge time integration
with rigid wheel–rail contact (Arvidsson 2018, thesis Part A, §2.1.1, eqs. 2.2–2.6).

Mechanics
---------
The wheelset DOFs are eliminated by the rigid-contact constraint (eq. 2.2): the wheel follows the
rail at the contact point plus the irregularity, ``u_w = N u_T + r`` with its velocity and
acceleration (``N'``, ``N''``: x-derivatives of the Hermite shape functions, constant speed v).
The coupled system (eq. 2.3) is

    [M_V 0; 0 M_S + M_w] ü + [C_V C_VT; C_TV C_S + C_w] u̇ + [K_V K_VT; K_TV K_S + K_w] u = f

with, per wheelset on the rail, ``M_w = m_w NᵀN``, ``K_w = k_p NᵀN + c_p v NᵀN' + m_w v² NᵀN''``,
``C_w = c_p NᵀN + 2 m_w v NᵀN'`` (eq. 2.4), ``K_VT = -k_p N_Vᵀ N - c_p v N_Vᵀ N'``,
``K_TV = -k_p Nᵀ N_V``, ``C_VT = C_TVᵀ = -c_p N_Vᵀ N`` (eq. 2.5), and the loads
``f_V = N_Vᵀ (k_p r + c_p v r')``, ``f_T = -Nᵀ (m_w g + F + m_w v² r'' + k_p r + c_p v r')``
(eq. 2.6, upward positive, gravity included; ``F`` a constant force applied on the wheelset,
non-zero only for the wheel model of thesis Figure 2.5 (d)); ``S`` is the track–bridge subsystem of
:mod:`eurocheck.track`. Off the running beam (before or after the modelled rail; for track
``none``, off the bridge) a wheel runs on rigid ground: only its ``f_V`` remains.

The contact force (compressive positive) is recovered from the wheelset's equation of motion:
``Q = m_w (ü_w + g) + F + k_p (u_w - N_V u_V) + c_p (u̇_w - N_V u̇_V)``.

Time integration: Newmark average acceleration (γ = 1/2, β = 1/4) with the matrices evaluated at
the new time (as TTB-2D). The initial state is the static equilibrium of train, track and bridge
under gravity at the start position (the ``K`` of that instant, velocities and accelerations
zero — which satisfies the equation of motion exactly, so there is no start-up transient).

Linear algebra
--------------
Only the wheel terms change from step to step, and they touch the vehicle DOFs and the four DOFs
of each contact element. Two methods:

``"woodbury"`` (default)
    The effective matrix is ``A0 + U Wᵀ``: ``A0 = blockdiag(K_V + a0 M_V + a1 C_V,
    K_S + a0 M_S + a1 C_S)`` is constant and factorised once (banded Cholesky after a reverse
    Cuthill–McKee ordering for the symmetric positive definite track–bridge block, sparse LU
    if it is not banded; a dense inverse for the small vehicle block); the wheel terms are a
    rank-``2 n_wheels`` update (one column ``Nᵀ`` and one column ``N_Vᵀ`` per wheelset). Each
    step costs two solves with ``A0`` and a ``2 n_w`` capacitance system (Sherman–Morrison–
    Woodbury). The capacitance needs ``A_S⁻¹`` between the contact DOFs: the columns of the
    rail DOFs under the wheels are computed once, when a wheel first reaches them, kept for the
    rail rows only, and dropped behind the train.
``"splu"``
    The effective matrix is assembled and factorised afresh at every step (the TTB-2D
    approach, with a sparse LU). For cross-checking and timing.

With numba (the extra ``fast``; ``EUROCHECK_NO_NUMBA=1`` disables it) and a banded factor, the
Woodbury time march runs in one fused kernel per block of steps
(:mod:`eurocheck.solvers.ttbi_kernels`): the same arithmetic in another summation order
(results agree with the numpy loop to rounding), in the reordered DOF numbering of the factor,
with the substitutions on the factor's envelope, the column cache in the kernel (columns computed
in batches, a few rail nodes ahead of the wheels) and the wheel-pair blocks of ``A_S⁻¹`` re-read
only when a wheel moves to another element. The loop makes no BLAS calls.

Nothing of size DOFs × steps is stored: only the histories of the deck points, the contact
forces and the vehicle accelerations.

Modules
-------
This module sets a passage up (the modelled track, the bridge damping, the time grid and the
recorded rows) and runs it; :mod:`eurocheck.solvers.ttbi_rigid` and
:mod:`eurocheck.solvers.ttbi_hertz` march the two contact models;
:mod:`eurocheck.solvers.ttbi_system` holds what both share (the result, the Newmark constants,
the passage and its histories, the factorised track–bridge block and the kernel driver);
:mod:`eurocheck.solvers.ttbi_kernels` the numba kernels.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Sequence

import numpy as np
import scipy.sparse as sp

from eurocheck.solvers.ttbi_hertz import HertzContact, hertz_passages
from eurocheck.solvers.ttbi_rigid import rigid_passage
from eurocheck.solvers.ttbi_system import BETA, GAMMA, Passage, TTBIResult, WheelPath
from eurocheck.structure.beam import BeamModel
from eurocheck.track.ballasted import BallastedTrack, build_ballasted_system
from eurocheck.track.profiles import Profile
from eurocheck.track.slab import SlabTrack, build_slab_system
from eurocheck.track.system import (
    ModalBridgeDamping,
    TrackBridgeSystem,
    bare_bridge_system,
    bridge_neighbourhood_dofs,
    bridge_reference_frequencies,
    coupled_bridge_modes,
    modal_bridge_damping_of,
)
from eurocheck.trains.vehicles import GRAVITY_M_S2, VehicleTrain

__all__ = [
    "BETA",
    "DEFAULT_APPROACH_M",
    "EXTRA_TRACK_SLEEPERS",
    "GAMMA",
    "HertzContact",
    "TTBIResult",
    "default_track_after_m",
    "solve_ttbi",
    "solve_ttbi_batch",
    "solve_ttbi_on_embankment",
    "solve_ttbi_on_embankment_batch",
]

#: Default distance of the first wheelset before the bridge at t = 0 with a modelled track [m]
#: (TTB-2D ``Calc.Profile.minL_Approach = 30``).
DEFAULT_APPROACH_M = 30.0
#: Track modelled behind the last wheelset at the start and ahead of the first at the end, in
#: sleeper spacings (TTB-2D ``Track.Rail.Options.num_add_sleepers = 10``).
EXTRA_TRACK_SLEEPERS = 10


def default_track_after_m(
    track: BallastedTrack | SlabTrack, bridge_length_m: float, x_end_m: float
) -> float:
    """Track modelled after the bridge end by default [m]: to the first wheelset's last
    position ``x_end_m`` and ``EXTRA_TRACK_SLEEPERS`` sleeper spacings beyond it."""
    return max(0.0, x_end_m - bridge_length_m + EXTRA_TRACK_SLEEPERS * track.sleeper_spacing_m)


def _track_bridge_system(
    bridge: BeamModel | None,
    length_m: float,
    track: BallastedTrack | SlabTrack | None,
    damping_ratio: float,
    freqs: tuple[float, float],
    x0: float,
    x1: float,
    train_len: float,
    track_before_m: float | None,
    track_after_m: float | None,
) -> TrackBridgeSystem:
    """The track–bridge system of a passage from ``x0`` to ``x1`` over a bridge of
    ``length_m``: the bare bridge without a track, else the track modelled far enough that the
    whole train stays on it; ``bridge=None`` the same track on embankment throughout (the same
    coordinates and rail nodes, no bridge DOFs)."""
    if track is None:
        return bare_bridge_system(bridge, damping_ratio, freqs)
    L = length_m
    extra = EXTRA_TRACK_SLEEPERS * track.sleeper_spacing_m
    before = max(0.0, -x0 + train_len + extra) if track_before_m is None else track_before_m
    after = default_track_after_m(track, L, x1) if track_after_m is None else track_after_m
    build = build_slab_system if isinstance(track, SlabTrack) else build_ballasted_system
    if bridge is None:  # the track after x = 0 is the bridge length and the track after it
        S = build(None, damping_ratio, track, before, L + after, freqs)
    else:
        S = build(bridge, damping_ratio, track, before, after, freqs)
    if x0 - train_len < S.rail.start_m - 1e-9 or x1 > S.rail.end_m + 1e-9:
        raise ValueError(
            f"the train leaves the modelled track ({S.rail.start_m:.2f}..{S.rail.end_m:.2f}"
            f" m); lengthen track_before_m / track_after_m"
        )
    return S


#: Bridge damping of the last systems, keyed on the bridge and the track near it
#: (:func:`~eurocheck.track.system.bridge_neighbourhood_dofs`, all that the coupled bridge
#: modes depend on), so that the passages of a sweep share it: their systems differ in the
#: length of the modelled track only. key → the modal damping, or the coupled modes (Rayleigh).
_DAMPED: dict[tuple, ModalBridgeDamping | list] = {}


def _neighbourhood_key(S: TrackBridgeSystem, *head) -> tuple:
    """``head`` and the content of K, M and C on the bridge and the track near it."""
    ix = bridge_neighbourhood_dofs(S)
    parts = (m.tocsc()[ix][:, ix] for m in (S.K, S.M, S.C))
    return (
        *head,
        ix.size,
        *(hash((p.indptr.tobytes(), p.indices.tobytes(), p.data.tobytes())) for p in parts),
    )


def _bridge_damping(S: TrackBridgeSystem, how: str, zeta: float, n_modes: int) -> TrackBridgeSystem:
    """The system with the bridge damping ``how``: ``"rayleigh"`` as assembled (ζ at the bare
    deck's first two modes), ``"modal"`` ζ in each of the first ``n_modes`` coupled bridge modes
    (:func:`~eurocheck.track.system.modal_bridge_damping`); with ``n_modes`` the coupled modes
    and the ζ they have are in ``info["coupled_bridge_modes"]``. Computed once per bridge and
    track near it (``_DAMPED``)."""
    if how not in ("rayleigh", "modal"):
        raise ValueError(f"bridge_damping must be 'rayleigh' or 'modal', got {how!r}")
    if S.bridge is None or n_modes < 1:
        if how == "modal":
            raise ValueError("modal bridge damping needs a bridge and bridge_modes >= 1")
        return S
    key = _neighbourhood_key(S, how, zeta, n_modes)
    if key not in _DAMPED:
        if how == "modal":
            _DAMPED[key] = modal_bridge_damping_of(S, zeta, n_modes)
        else:
            _DAMPED[key] = coupled_bridge_modes(S, n_modes)
        while len(_DAMPED) > 4:
            _DAMPED.pop(next(iter(_DAMPED)))
    done = _DAMPED[key]
    if isinstance(done, ModalBridgeDamping):
        return done.apply(S)
    how_text = f"Rayleigh: ζ = {zeta:.4g} at the bare deck's first two modes"
    return dataclasses.replace(
        S, info={**S.info, "coupled_bridge_modes": done, "bridge_damping": how_text}
    )


def _check_options(v: float, dt_s: float, method: str, contact: str) -> None:
    if not v > 0 or not dt_s > 0:
        raise ValueError("speed and time step must be positive")
    if method not in ("woodbury", "splu"):
        raise ValueError(f"method must be 'woodbury' or 'splu', got {method!r}")
    if contact not in ("rigid", "hertz"):
        raise ValueError(f"contact must be 'rigid' or 'hertz', got {contact!r}")


def _lanes(speed_ms, x_end_m, n: int, x_end_default: float, x0: float, dt_s: float,
           method: str, contact: str) -> list[tuple[float, float]]:  # fmt: skip
    """(speed, end) of each of the ``n`` passages of a batch: ``speed_ms`` and ``x_end_m`` are
    one value for all or a sequence of one per passage (``x_end_m=None``: ``x_end_default``)."""

    def each(x, name: str) -> list:
        if isinstance(x, Sequence | np.ndarray):
            if len(x) != n:
                raise ValueError(f"{name} needs one value per profile ({n}), got {len(x)}")
            return list(x)
        return [x] * n

    out = []
    for v, x1 in zip(each(speed_ms, "speed_ms"), each(x_end_m, "x_end_m"), strict=True):
        _check_options(float(v), dt_s, method, contact)
        x1 = x_end_default if x1 is None else float(x1)
        if not x1 > x0:
            raise ValueError("x_end_m must be beyond x_start_m")
        out.append((float(v), x1))
    return out


def _run(ps: list[Passage], contact: str, hertz: HertzContact | None, max_iter: int
         ) -> list[TTBIResult]:  # fmt: skip
    if contact == "hertz":
        return hertz_passages(ps, hertz or HertzContact(), max_iter)
    return [rigid_passage(p) for p in ps]


def solve_ttbi(
    bridge: BeamModel,
    train: VehicleTrain,
    speed_ms: float,
    *,
    profile: Profile | None = None,
    **options,
) -> TTBIResult:
    """One passage of a train over the bridge with vehicle–track–bridge interaction: rigid
    wheel–rail contact, thesis §2.1.1 eqs. (2.2)–(2.6), Newmark average acceleration.

    :func:`solve_ttbi_batch` with the one rail ``profile`` (``None``: smooth); ``options`` are
    its keyword arguments (``bridge_damping_ratio`` is required)."""
    return solve_ttbi_batch(bridge, train, speed_ms, profiles=[profile], **options)[0]


def solve_ttbi_batch(
    bridge: BeamModel,
    train: VehicleTrain,
    speed_ms: float | Sequence[float],
    *,
    profiles: Sequence[Profile | None],
    bridge_damping_ratio: float,
    dt_s: float = 1e-3,
    track: BallastedTrack | SlabTrack | None = None,
    x_start_m: float | None = None,
    x_end_m: float | Sequence[float] | None = None,
    track_before_m: float | None = None,
    track_after_m: float | None = None,
    points_m: Sequence[float] | None = None,
    method: str = "woodbury",
    gravity_m_s2: float = GRAVITY_M_S2,
    reference_frequencies_hz: tuple[float, float] | None = None,
    contact: str = "rigid",
    hertz: HertzContact | None = None,
    max_contact_iterations: int = 50,
    bridge_damping: str = "rayleigh",
    bridge_modes: int = 0,
) -> list[TTBIResult]:
    """Passages of a train over the bridge with vehicle–track–bridge interaction, one per rail
    profile of ``profiles`` (rigid wheel–rail contact: thesis §2.1.1 eqs. (2.2)–(2.6); Hertz
    contact §2.1.2), Newmark average acceleration; each at its own speed and end if
    ``speed_ms`` and ``x_end_m`` are sequences (one per profile). The passages share the
    system, its factorisation and the time step; with Hertz contact and the numba kernels they
    are marched together (:func:`~eurocheck.solvers.ttbi_hertz.hertz_passages`), each equal to
    its single passage on the same system to the last bit.

    Parameters
    ----------
    bridge
        The bridge beam (``eurocheck.structure.beam.build_beam``); x = 0 at its start.
    train
        The vehicles and their positions (:class:`eurocheck.trains.vehicles.VehicleTrain`).
    speed_ms
        Constant train speed [m/s] (> 0): one for all passages, or one per profile.
    bridge_damping_ratio
        Rayleigh damping ratio of the bridge at its first two bending modes [-].
    dt_s
        Time step [s] (TTB-2D: 1/(2·500 Hz) = 1 ms).
    track
        Ballasted track (e.g. ``BallastedTrack.zhai_2004()``), slab track (e.g.
        ``SlabTrack.paper_v()``), or ``None``: the wheels run directly on the bridge beam and on
        rigid ground off it.
    x_start_m
        Position of the first wheelset at t = 0 from the bridge start [m]. Default 0 without a
        track (the train enters at t = 0) and ``-DEFAULT_APPROACH_M`` with one.
    x_end_m
        Position of the first wheelset at the last step [m] (one for all passages, or one per
        profile); default: the last wheelset at the end of the bridge.
    track_before_m, track_after_m
        Track modelled before the bridge start and after its end [m]. Default: the whole
        train on the track at the start and at the (latest) end, plus
        ``EXTRA_TRACK_SLEEPERS`` sleeper spacings. Passages that are to equal their single
        runs on another batch's system give it explicitly.
    profiles
        Vertical rail irregularities (``eurocheck.track.profiles``), ``None`` = smooth: one
        passage each.
    points_m
        Deck output points [m]; default the middle of every span.
    method
        ``"woodbury"`` (constant factorisation + low-rank wheel update) or ``"splu"``
        (refactorise every step).
    gravity_m_s2
        Gravitational acceleration [m/s²].
    reference_frequencies_hz
        Rayleigh reference frequencies [Hz]; default the first two of the bare bridge.
    contact
        ``"rigid"`` (thesis §2.1.1, eqs. 2.2–2.6) or ``"hertz"``: a linearised Hertz spring per
        wheelset that acts only in compression, with the contact state iterated within every
        step (thesis §2.1.2, eqs. 2.9–2.13, Figure 2.3); the wheelsets are then DOFs of their
        own and must have a mass or a primary suspension.
    hertz
        Hertz constants for ``contact="hertz"``; default :class:`HertzContact` ().
    max_contact_iterations
        Limit of the contact-state iterations within one step (Figure 2.3); a step that does
        not settle keeps its last state and is counted in ``info["contact_unsettled_steps"]``.
    bridge_damping
        ``"rayleigh"`` (ζ at the bare deck's first two modes, as TTB-2D) or ``"modal"``
        (ζ in each of the first ``bridge_modes`` coupled bridge modes: EN 1991-2 Table 6.6
        applies to every mode up to the cut-off).
    bridge_modes
        Bridge modes up to the cut-off; the coupled modes and their ζ are then recorded in
        ``info["coupled_bridge_modes"]`` (0: not computed; ``"modal"`` needs >= 1).

    Returns
    -------
    list[TTBIResult]
        One per profile, in their order.

    Raises
    ------
    ValueError
        For a non-positive speed or time step, an unknown method, or (with a track) a wheelset
        leaving the modelled rail.
    """
    t_wall0 = time.perf_counter()
    L = bridge.length_m
    train_len = train.length_m
    x0 = (0.0 if track is None else -DEFAULT_APPROACH_M) if x_start_m is None else x_start_m
    lanes = _lanes(speed_ms, x_end_m, len(profiles), L + train_len, x0, dt_s, method, contact)
    freqs = reference_frequencies_hz or bridge_reference_frequencies(bridge)
    S = _track_bridge_system(bridge, L, track, bridge_damping_ratio, freqs, x0,
                             max(x1 for _, x1 in lanes), train_len, track_before_m,
                             track_after_m)  # fmt: skip
    S = _bridge_damping(S, bridge_damping, bridge_damping_ratio, bridge_modes)
    pts = (
        0.5 * (bridge.span_bounds_m[:-1] + bridge.span_bounds_m[1:])
        if points_m is None
        else np.asarray(points_m, dtype=float)
    )
    tm = train.matrices(gravity_m_s2)
    ps = [_passage(S, tm, v, dt_s, x0, x1, pts, prof, gravity_m_s2, method, freqs, t_wall0)
          for (v, x1), prof in zip(lanes, profiles, strict=True)]  # fmt: skip
    return _run(ps, contact, hertz, max_contact_iterations)


def solve_ttbi_on_embankment(
    train: VehicleTrain,
    speed_ms: float,
    *,
    profile: Profile | None = None,
    **options,
) -> TTBIResult:
    """The reference passage without the bridge: :func:`solve_ttbi_on_embankment_batch` with
    the one rail ``profile`` (``None``: smooth); ``options`` are its keyword arguments."""
    return solve_ttbi_on_embankment_batch(train, speed_ms, profiles=[profile], **options)[0]


def solve_ttbi_on_embankment_batch(
    train: VehicleTrain,
    speed_ms: float | Sequence[float],
    *,
    profiles: Sequence[Profile | None],
    track: BallastedTrack | SlabTrack,
    bridge_length_m: float,
    reference_frequencies_hz: tuple[float, float],
    dt_s: float = 1e-3,
    x_start_m: float | None = None,
    x_end_m: float | Sequence[float] | None = None,
    track_before_m: float | None = None,
    track_after_m: float | None = None,
    method: str = "woodbury",
    gravity_m_s2: float = GRAVITY_M_S2,
    contact: str = "rigid",
    hertz: HertzContact | None = None,
    max_contact_iterations: int = 50,
) -> list[TTBIResult]:
    """The reference passages without the bridge, one per profile of ``profiles``
    (:func:`solve_ttbi_batch`): the same train, speed and profile on the same track, lying on embankment over its whole modelled length (the embankment layout of
    :mod:`eurocheck.track.ballasted` / :mod:`eurocheck.track.slab`, no bridge DOFs).

    The coordinates are those of :func:`solve_ttbi` over a bridge of ``bridge_length_m``:
    x = 0 where the bridge would start, the same default start (``-DEFAULT_APPROACH_M``) and
    end (the last wheelset at x = ``bridge_length_m``), the same modelled track and so the same
    rail nodes and profile positions. The rail's Rayleigh damping is set at the bridge's
    reference frequencies as in the passage with the bridge
    (:func:`eurocheck.track.system.bridge_reference_frequencies` of the bridge).

    Returns
    -------
    list[TTBIResult]
        One per profile. No deck points (``points_m``, ``deck_disp_m``, ``deck_acc_ms2`` empty); the contact
        forces and body accelerations as with the bridge.
    """
    t_wall0 = time.perf_counter()
    L = float(bridge_length_m)
    train_len = train.length_m
    x0 = -DEFAULT_APPROACH_M if x_start_m is None else x_start_m
    lanes = _lanes(speed_ms, x_end_m, len(profiles), L + train_len, x0, dt_s, method, contact)
    freqs = (float(reference_frequencies_hz[0]), float(reference_frequencies_hz[1]))
    S = _track_bridge_system(None, L, track, 0.0, freqs, x0, max(x1 for _, x1 in lanes),
                             train_len, track_before_m,
                             track_after_m)  # fmt: skip
    tm = train.matrices(gravity_m_s2)
    ps = [_passage(S, tm, v, dt_s, x0, x1, np.zeros(0), prof, gravity_m_s2, method, freqs,
                   t_wall0) for (v, x1), prof in zip(lanes, profiles, strict=True)]  # fmt: skip
    return _run(ps, contact, hertz, max_contact_iterations)


def _passage(S, tm, v, dt_s, x0, x1, pts, profile, gravity_m_s2, method, freqs, t_wall0):
    """The time grid, the wheel path and the deck output rows of one passage."""
    n_steps = math.ceil((x1 - x0) / (v * dt_s) - 1e-9)
    t = dt_s * np.arange(n_steps + 1)
    xf = x0 + v * t
    return Passage(
        S=S,
        tm=tm,
        speed_ms=v,
        dt_s=dt_s,
        t_s=t,
        x_front_m=xf,
        x_start_m=x0,
        x_end_m=x1,
        points_m=pts,
        deck_rows=_deck_rows(S, pts),
        wheels=WheelPath(S.rail, xf, tm.wheel_offsets_m, profile),
        gravity_m_s2=gravity_m_s2,
        method=method,
        reference_frequencies_hz=freqs,
        t_wall0=t_wall0,
    )


def _deck_rows(S: TrackBridgeSystem, pts: np.ndarray) -> sp.csr_matrix:
    """The rows recorded at every step: deck displacement at the points, then their bending
    moment, then their shear just right and just left (``bridge_section_rows``)."""
    moment, shear = S.bridge_section_rows(pts)
    return sp.vstack([S.bridge_interpolation(pts), moment, shear]).tocsr()
