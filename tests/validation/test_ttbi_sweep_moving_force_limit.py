"""The TTBI sweep in its moving-force limit equals the moving-force solver.

Reference: a train of massless wheels carrying constant forces (the wheel model of thesis
Figure 2.5 (d) with zero wheel mass) running directly on the deck (``track: none``) is exactly
the moving-force model of EN 1991-2 6.4.6 (constant point forces at constant speed): the
interaction terms of eqs. (2.4)–(2.6) vanish. The two solvers differ only in method (modal
superposition to the EN 1990 cut-off with exact integration, against the full FE beam with
Newmark average acceleration and Rayleigh damping at the first two modes, equal to the modal
damping in mode 1), so the peak deck deflection — governed by mode 1 — must agree within
0.5 %. Measured: < 0.1 %.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from eurocheck.checks import en14363, load_ruleset
from eurocheck.solvers.moving_force import solve_moving_force
from eurocheck.solvers.ttbi_sweep import TTBISetup, solve_ttbi_sweep
from eurocheck.structure import Support, build_beam
from eurocheck.structure.modal import modal_analysis
from eurocheck.trains.catalogue import MANCHESTER_BENCHMARK, resolve_trains, vehicles_for
from eurocheck.trains.vehicles import VehicleTrain, WheelModelVehicle


def test_massless_wheels_on_no_track_are_the_moving_force_model():
    rules = load_ruleset()
    beam = build_beam(
        [20.0], [1.6e10], [15000.0], [Support.pinned(), Support.pinned()], max_frequency_hz=40
    )
    points = np.linspace(0.0, 20.0, 41)
    modes = modal_analysis(beam, max_frequency_hz=40.0, points_m=points)
    (train,) = resolve_trains([MANCHESTER_BENCHMARK], rules)
    tm = vehicles_for(train, rules).matrices()
    wheels = VehicleTrain.single(
        WheelModelVehicle(tuple(tm.wheel_offsets_m), tuple(tm.static_wheel_loads_n), 0.0)
    )
    speeds = np.array([180.0, 210.0]) / 3.6
    mf = solve_moving_force(beam, modes, [train], speeds, 0.01, points_m=points)
    setup = TTBISetup(
        track=None,
        track_name="none",
        approach_m=0.0,
        contact="rigid",
        vehicle_model="wheel",
        dt_s=5e-4,
        dt_rule="test",
    )
    ttbi = solve_ttbi_sweep(
        beam,
        modes,
        [(train, wheels)],
        speeds,
        zeta=0.01,
        points_m=points,
        setup=setup,
        wheel_indices=functools.partial(en14363.wheel_force_indices, ruleset=rules),
    )
    a, b = mf.envelopes, ttbi.envelopes
    assert list(b["model"]) == ["ttbi", "ttbi"]
    rel = b["deck_disp_max_m"].to_numpy() / a["deck_disp_max_m"].to_numpy() - 1
    assert np.all(np.abs(rel) < 0.005), rel
    # the static deflection of the same axles: influence lines in both
    assert b["deck_disp_static_max_m"].to_numpy() == pytest.approx(
        a["deck_disp_static_max_m"].to_numpy(), rel=1e-3
    )
    # constant forces: no unloading, no contact loss, no car body
    assert np.all(np.abs(b["wheel_unloading_max"]) < 1e-6)
    assert np.all(b["contact_loss_max_s"] == 0)
    assert b["car_body_acc_max_ms2"].isna().all()
    assert "low-pass filter at 40.0 Hz" in ttbi.info["frequency_limit"]
