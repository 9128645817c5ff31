"""The rigid-contact passage without a track made cheaper with the same numbers: the kernel's
wheel rows ``N_V`` taken by their nonzeros and the wheelsets off the deck skipped in the beam-side
sums, the wheel path's shape functions evaluated only on the beam, the factorised track–bridge
block kept for the next speeds, the car-body recovery in one compiled loop over time, the wheels'
EN 14363 indices filtered in one call.

The reference ``ttbi_rigid_reference.npz`` beside this file holds the histories the code gave
before these changes (commit 986db8d; written by running this file as a script with that tree
on ``PYTHONPATH``): every 20th step of a Manchester pair and of HSLM-A1 on a bare 12 m bridge,
wheels entering and leaving it, with and without a rail irregularity. Where the order of the
floating-point operations is unchanged (the kernel, the wheel path) the results are the same bit
for bit; the compiled car-body loop sums in another order (1e-12 of the peak).
"""

from __future__ import annotations

import functools
import sys
from pathlib import Path

import numpy as np
import pytest

from eurocheck.checks import en14363, load_ruleset
from eurocheck.solvers import ttbi_kernels
from eurocheck.solvers.car_body import car_body_points, car_body_response
from eurocheck.solvers.ttbi import solve_ttbi
from eurocheck.solvers.ttbi_sweep import wheel_forces_n
from eurocheck.solvers.ttbi_system import TrackFactor, WheelPath
from eurocheck.structure import Support, build_beam
from eurocheck.track.profiles import SplineProfile
from eurocheck.track.system import RunningBeam
from eurocheck.trains.hslm_vehicles import hslm_a_vehicles
from eurocheck.trains.vehicles import BogieVehicle, VehicleTrain

REFERENCE = Path(__file__).with_name("ttbi_rigid_reference.npz")
RULES = load_ruleset()
BRIDGE = build_beam(
    [12.0], [35e9 * 2.0], [20000.0], [Support.pinned(), Support.pinned()], element_length_m=0.3
)
XP = np.linspace(-500.0, 80.0, 2901)
PROFILE = SplineProfile(XP, 1e-3 * np.sin(XP / 3.0) * np.exp(-((XP / 200.0) ** 2)))
#: (name, train, speed [m/s], dt [s], profile)
CASES = {
    "manchester-rough": ("manchester", 60.0, 1e-3, PROFILE),
    "manchester-smooth": ("manchester", 60.0, 1e-3, None),
    "hslm-rough": ("hslm", 80.0, 2e-3, PROFILE),
}
EVERY = 20
FIELDS = ("deck_disp_m", "deck_acc_ms2", "contact_force_n", "body_acc_ms2")


@functools.cache
def train(name: str) -> VehicleTrain:
    if name == "manchester":
        return VehicleTrain.coupled([BogieVehicle.manchester_benchmark()] * 2)
    return hslm_a_vehicles("A1", RULES)


@functools.cache
def passage(case: str):
    name, v, dt, profile = CASES[case]
    return solve_ttbi(BRIDGE, train(name), v, bridge_damping_ratio=0.02, dt_s=dt, profile=profile)


def wheel_columns(r) -> np.ndarray:
    """The EN 14363 indices of every wheel, one wheel at a time (the per-wheel function)."""
    q, q0 = wheel_forces_n(r)
    per = [en14363.wheel_force_indices(r.t_s, q[:, i], float(q0[i]), RULES) for i in range(q0.size)]
    return np.array([[p[k] for k in sorted(p)] for p in per])


def arrays(case: str) -> dict[str, np.ndarray]:
    r = passage(case)
    out = {f"{case}/{f}": getattr(r, f)[::EVERY] for f in FIELDS}
    out[f"{case}/car_body"] = car_body_points(r, train(CASES[case][0])).acc_ms2[::EVERY]
    out[f"{case}/wheels"] = wheel_columns(r)
    return out


@functools.cache
def reference() -> dict[str, np.ndarray]:
    with np.load(REFERENCE) as z:
        return dict(z)


needs_numba = pytest.mark.skipif(not ttbi_kernels.HAVE_NUMBA, reason="numba not installed")


@needs_numba
@pytest.mark.parametrize("case", list(CASES))
def test_rigid_kernel_gives_the_reference_bit_for_bit(case):
    r, ref = passage(case), reference()
    assert r.info["contact"] == "rigid" and not r.info["counts"].get("rail")
    for f in FIELDS:
        assert np.array_equal(getattr(r, f)[::EVERY], ref[f"{case}/{f}"]), f


@needs_numba
@pytest.mark.parametrize("case", list(CASES))
def test_car_body_points_and_wheel_indices_give_the_reference(case):
    r, ref = passage(case), reference()
    got = car_body_points(r, train(CASES[case][0])).acc_ms2[::EVERY]
    want = ref[f"{case}/car_body"]
    assert got.shape == want.shape
    assert np.abs(got - want).max() <= 1e-12 * np.abs(want).max()
    assert np.array_equal(wheel_columns(r), ref[f"{case}/wheels"])


if __name__ == "__main__":  # write the reference with the tree on PYTHONPATH
    data = {k: a for case in CASES for k, a in arrays(case).items()}
    np.savez_compressed(sys.argv[1] if len(sys.argv) > 1 else REFERENCE, **data)
    print({k: a.shape for k, a in data.items()})


def test_wheel_force_indices_of_all_wheels_at_once_are_each_wheels():
    """The 2-D call (one filter over the wheels' columns) gives every wheel's indices as the
    call for that wheel alone, bit for bit, contact losses included."""
    r = passage("hslm-rough")
    q, q0 = wheel_forces_n(r)
    q = q.copy()
    q[100:130, 3] = 0.0  # two losses on wheel 3, one on wheel 7
    q[400:405, 3] = -1.0
    q[-20:, 7] = 0.0
    both = en14363.wheel_force_indices(r.t_s, q, q0, RULES)
    for i in range(q0.size):
        one = en14363.wheel_force_indices(r.t_s, q[:, i], float(q0[i]), RULES)
        assert {k: float(v[i]) for k, v in both.items()} == one
    assert both["contact_loss_count"][[3, 7]].tolist() == [2.0, 1.0]


@needs_numba
def test_factor_is_computed_once_per_block_and_gives_the_same_passage(monkeypatch):
    """The second speed of a train reuses the factorised track–bridge block of the first (same
    block, same time step), bit for bit the passage of a fresh factorisation; another time step
    is another block. (Time steps no other test uses, so the first passage factorises.)"""
    calls = []
    of = TrackFactor.of.__func__

    def counted(cls, S, nm):
        calls.append(nm.a0)
        return of(cls, S, nm)

    monkeypatch.setattr(TrackFactor, "of", classmethod(counted))

    def run(v, dt=1.1e-3):
        return solve_ttbi(BRIDGE, train("manchester"), v, bridge_damping_ratio=0.02, dt_s=dt)

    fresh = run(50.0)
    assert len(calls) == 1
    run(60.0)
    again = run(50.0)
    assert len(calls) == 1
    for f in FIELDS:
        assert np.array_equal(getattr(fresh, f), getattr(again, f)), f
    assert fresh.info["columns_computed"] == again.info["columns_computed"] > 0
    run(50.0, dt=0.9e-3)
    assert len(calls) == 2


def test_car_body_recursion_without_numba_agrees(monkeypatch):
    """The numpy path of the car-body recovery (without numba) and the compiled loop agree to
    rounding."""
    r, vt = passage("hslm-rough"), train("hslm")
    a = car_body_points(r, vt).acc_ms2
    monkeypatch.setattr(ttbi_kernels, "HAVE_NUMBA", False)
    b = car_body_points(r, vt).acc_ms2
    assert np.abs(a - b).max() <= 1e-12 * np.abs(b).max()


def test_wheel_path_block_is_the_shape_functions_of_every_wheel():
    """The wheel path evaluates the shape functions only for the wheels on the beam; the block
    is the running beam's shape functions of every wheel, zero off the beam, bit for bit (the
    DOFs of a wheel off the beam those of the end element it is clipped to)."""
    beam = RunningBeam(
        np.array([0.0, 0.5, 1.2]), np.array([0.5, 0.7]), np.array([-1, 0, 1, 2, -1, 3])
    )
    x = np.array([-30.0, -1e-12, 0.0, 0.1, 0.5, 1.1, 1.2, 1.2 + 1e-12, 1.3, 40.0, np.nan])
    wp = WheelPath(beam, x, np.array([0.0, 0.25]), None)
    on, dofs, N0, N1, N2, r, r1, r2 = wp.block(0, x.size)
    for w, off in enumerate((0.0, 0.25)):
        xw = x - off
        d, n0, n1, n2 = beam.shape(xw)
        keep = beam.on_beam(xw)
        assert np.array_equal(on[:, w], keep)
        assert np.array_equal(dofs[:, w], d)
        for got, want in ((N0, n0), (N1, n1), (N2, n2)):
            assert np.array_equal(got[:, w], np.where(keep[:, None], want, 0.0))
    assert not on[[0, 8, 9, 10], 0].any() and on[1:8, 0].all()
    assert not (r.any() or r1.any() or r2.any())


@pytest.mark.parametrize("numba_on", [True, False])
def test_car_body_response_of_no_step_and_one_step(monkeypatch, numba_on):
    """No sample gives empty histories, one sample the rest it starts from (both paths)."""
    if not numba_on:
        monkeypatch.setattr(ttbi_kernels, "HAVE_NUMBA", False)
    mb = BogieVehicle.manchester_benchmark().multibody()
    for n_t in (0, 1):
        bounce, pitch = car_body_response(mb, np.zeros((n_t, 2)), 1e-3)
        assert bounce.shape == pitch.shape == (n_t, 1)
        assert not bounce.any() and not pitch.any()
