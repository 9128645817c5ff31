"""Passages marched together (``solve_ttbi_batch``: one system, train and time grid, one rail
profile each) equal the single passages (issue 25: "the batched march equals the
single-passage march to 1e-9 relative"): Hertz contact with contact loss on the slab track and
the ballasted track, smooth and irregular lanes in one batch, and the reference without the
bridge. Tolerance 1e-12 of the peak, tighter than the issue's 1e-9: a lane's arithmetic does not
depend on the batch size (the multi-right-hand-side substitutions and products sum every lane in
one order), so the lanes agree with the passages marched alone to the last bits; a lane mixed up
with another, or a contact state shared between lanes, gives O(1) differences. The kernel itself
is checked against the numpy step loop in test_ttbi_kernels.py."""

from __future__ import annotations

import numpy as np
import pytest

from eurocheck.solvers import ttbi_kernels
from eurocheck.solvers.ttbi import (
    solve_ttbi,
    solve_ttbi_batch,
    solve_ttbi_on_embankment,
    solve_ttbi_on_embankment_batch,
)
from eurocheck.structure import Support, build_beam
from eurocheck.track import BallastedTrack, SlabTrack
from eurocheck.track.profiles import SplineProfile
from eurocheck.trains.vehicles import BogieVehicle, VehicleTrain

BRIDGE = build_beam(
    [12.0], [35e9 * 2.0], [20000.0], [Support.pinned(), Support.pinned()], element_length_m=0.3
)
TRAIN = VehicleTrain.coupled([BogieVehicle.manchester_benchmark()] * 2)
XP = np.linspace(-80.0, 80.0, 801)


def profile(amplitude_m: float, wavelength_m: float) -> SplineProfile:
    return SplineProfile(
        XP, amplitude_m * np.sin(2 * np.pi * XP / wavelength_m) * np.exp(-((XP / 30.0) ** 2))
    )


# smooth, a mild profile, and one rough enough that wheels lose contact
PROFILES = [None, profile(1e-3, 19.0), profile(4e-3, 2.5)]
KW = dict(bridge_damping_ratio=0.02, contact="hertz", dt_s=5e-4, x_start_m=-4.0, x_end_m=30.0)


def close(x, y, rtol=1e-12):
    assert np.abs(x - y).max() <= rtol * max(np.abs(y).max(), 1e-300)


def same_passage(b, a):
    """Lane ``b`` of a batch is passage ``a`` marched alone: histories, contact loss, iterations."""
    close(b.deck_disp_m, a.deck_disp_m)
    close(b.deck_acc_ms2, a.deck_acc_ms2)
    close(b.contact_force_n, a.contact_force_n)
    close(b.body_acc_ms2, a.body_acc_ms2)
    close(b.deck_moment_max_nm, a.deck_moment_max_nm)
    assert np.array_equal(b.contact_loss_s, a.contact_loss_s)
    assert b.info["contact_iterations_total"] == a.info["contact_iterations_total"]


@pytest.mark.skipif(not ttbi_kernels.HAVE_NUMBA, reason="the batched march is a numba kernel")
@pytest.mark.parametrize("track", [SlabTrack.paper_v(), BallastedTrack.zhai_2004()])
def test_batch_equals_single_passages(track):
    batch = solve_ttbi_batch(BRIDGE, TRAIN, 70.0, profiles=PROFILES, track=track, **KW)
    assert [r.info["batch_size"] for r in batch] == [3, 3, 3]
    lost = 0.0
    for prof, b in zip(PROFILES, batch, strict=True):
        a = solve_ttbi(BRIDGE, TRAIN, 70.0, profile=prof, track=track, **KW)
        assert a.info["batch_size"] == 1
        same_passage(b, a)
        lost = max(lost, float(a.contact_loss_s.max()))
    assert lost > 0  # the rough lane does lose contact: the per-lane contact sets are tested
    # the lanes differ (a batch that marched one lane three times would pass the rest)
    assert np.abs(batch[2].contact_force_n - batch[0].contact_force_n).max() > 1e3


@pytest.mark.skipif(not ttbi_kernels.HAVE_NUMBA, reason="the batched march is a numba kernel")
def test_speeds_batch_equals_single_passages():
    """Passages at different speeds (different wheel positions at every step, different
    lengths: the fastest lane ends first and leaves the batch) and profiles in one batch, each
    against its single passage on the same modelled track (``track_after_m`` given, as the
    sweeps do, so that the system does not depend on the batch)."""
    speeds = [55.0, 70.0, 70.0, 90.0]
    profs = [PROFILES[1], PROFILES[0], PROFILES[2], PROFILES[2]]
    ends = [30.0, 30.0, 30.0, 36.0]  # the 90 m/s lane runs further, yet ends first
    kw = {**KW, "track": SlabTrack.paper_v(), "track_after_m": 32.0}
    kw.pop("x_end_m")
    batch = solve_ttbi_batch(BRIDGE, TRAIN, speeds, profiles=profs, x_end_m=ends, **kw)
    n_steps = [r.info["n_steps"] for r in batch]
    assert n_steps[3] < n_steps[1] < n_steps[0]  # lanes of three lengths
    for v, prof, x1, b in zip(speeds, profs, ends, batch, strict=True):
        a = solve_ttbi(BRIDGE, TRAIN, v, profile=prof, x_end_m=x1, **kw)
        assert b.t_s.size == a.t_s.size and b.info["speed_ms"] == v
        same_passage(b, a)
    assert batch[3].contact_loss_s.max() > 0
    with pytest.raises(ValueError, match="one value per profile"):
        solve_ttbi_batch(BRIDGE, TRAIN, speeds[:2], profiles=profs, x_end_m=ends, **kw)


@pytest.mark.skipif(not ttbi_kernels.HAVE_NUMBA, reason="the batched march is a numba kernel")
def test_embankment_batch_equals_single_passages():
    kw = dict(track=SlabTrack.paper_v(), bridge_length_m=12.0, contact="hertz", dt_s=5e-4,
              reference_frequencies_hz=(5.0, 20.0), x_start_m=-4.0, x_end_m=30.0)  # fmt: skip
    batch = solve_ttbi_on_embankment_batch(TRAIN, 70.0, profiles=PROFILES[1:], **kw)
    for prof, b in zip(PROFILES[1:], batch, strict=True):
        a = solve_ttbi_on_embankment(TRAIN, 70.0, profile=prof, **kw)
        close(b.contact_force_n, a.contact_force_n)
        close(b.body_acc_ms2, a.body_acc_ms2)


def test_batch_without_kernels_runs_the_passages_one_by_one(monkeypatch):
    """Without numba the batch is the single passages, one after the other (same results)."""
    monkeypatch.setattr(ttbi_kernels, "HAVE_NUMBA", False)
    kw = {**KW, "x_end_m": 6.0}
    batch = solve_ttbi_batch(BRIDGE, TRAIN, 70.0, profiles=PROFILES[:2], track=None, **kw)
    for prof, b in zip(PROFILES[:2], batch, strict=True):
        a = solve_ttbi(BRIDGE, TRAIN, 70.0, profile=prof, track=None, **kw)
        close(b.contact_force_n, a.contact_force_n, 1e-12)


def test_sweep_batches_keep_every_worker_busy():
    from eurocheck.solvers.ttbi_batches import MAX_BATCH, batches

    assert batches(8, 1, 1) == [range(0, 8)]  # one worker: one batch
    # two workers, one train: the lanes (ordered by speed) dealt in turn, slow and fast in each
    assert batches(8, 1, 2) == [range(0, 8, 2), range(1, 8, 2)]
    assert batches(8, 2, 2) == [range(0, 8)]  # two trains: one batch each
    assert batches(3, 1, 8) == [range(0, 1), range(1, 2), range(2, 3)]
    assert [len(b) for b in batches(40, 1, 1)] == [14, 13, 13]  # at most MAX_BATCH
    assert sorted(i for b in batches(40, 1, 1) for i in b) == list(range(40))
    assert MAX_BATCH == 16
    assert batches(1, 5, 2) == [range(0, 1)]
    assert batches(8, 1, 1, max_size=3) == [range(0, 8, 3), range(1, 8, 3), range(2, 8, 3)]


def test_batch_memory_is_bounded():
    """A batch's histories stay within MAX_BATCH_SAMPLES (0.8 GB): long passages (a slow
    speed, a long approach) are marched in smaller batches, down to one at a time."""
    from eurocheck.solvers.ttbi_batches import MAX_BATCH, MAX_BATCH_SAMPLES, batch_size_limit

    assert batch_size_limit(2.8e6) == MAX_BATCH  # the irregular example's passage: 16 lanes
    assert batch_size_limit(2e7) == 5
    assert batch_size_limit(2e7) * 2e7 <= MAX_BATCH_SAMPLES
    assert batch_size_limit(5e8) == 1
