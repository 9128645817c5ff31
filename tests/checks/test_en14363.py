"""EN 14363 / EN 14067-6 running safety: wheel-force indices from a time history (a synthetic
signal with a known answer) and the findings of a TTBI response."""

from __future__ import annotations

import numpy as np
import pytest

from eurocheck.checks.en14363 import wheel_force_indices
from eurocheck.checks.evaluate import evaluate_checks

from .factories import by_id, ctx, mf_response, ttbi_response


def test_running_safety_not_applicable_for_moving_force(rules):
    fs = by_id(evaluate_checks(ctx(), [mf_response()], rules))
    for rid in ("en14363.wheel-unloading", "en14363.wheel-force-max", "en14363.contact-loss"):
        assert fs[rid].status == "not-applicable"
        assert "moving-force" in fs[rid].reason
    assert fs["en1990-a2.comfort-levels"].status == "not-applicable"


def test_wheel_unloading_pass_fail_and_reference_levels(rules):
    # governing ΔQ/Q0 = 0.3 + 0.1 = 0.4 ≤ 0.6 -> pass
    fs = by_id(evaluate_checks(ctx(), [ttbi_response()], rules))
    f = fs["en14363.wheel-unloading[ttbi]"]
    assert (f.status, f.governing.train, f.governing.speed_kmh) == ("pass", "HSLM-A2", 300.0)
    assert f.value == pytest.approx(0.4) and f.limit == pytest.approx(0.6)
    assert f.details["levels"]["reference_crosswind_en14067_6"] == pytest.approx(0.9)
    # 0.65 + 0.1 = 0.75 > 0.6 -> fail, though below the 0.8 and 0.9 reference levels
    f2 = by_id(evaluate_checks(ctx(), [ttbi_response(wu=0.65)], rules))[
        "en14363.wheel-unloading[ttbi]"
    ]
    assert f2.status == "fail"
    assert f2.details["reference_transient"] is True


def test_contact_loss_info_without_limit(rules):
    fs = by_id(evaluate_checks(ctx(), [ttbi_response(closs=0.004)], rules))
    f = fs["en14363.contact-loss[ttbi]"]
    assert f.status == "info" and f.value == pytest.approx(0.004)
    assert fs["en14363.wheel-force-max[ttbi]"].status == "not-assessed"


def test_wheel_unloading_from_filtered_force(rules):
    # Q = Q0 (1 − 0.5 sin(2π·2t)) + 0.3 Q0 sin(2π·150t): the 150 Hz part is removed by the 20 Hz
    # low-pass, so min Q_f = 0.5 Q0 → ΔQ/Q0 = 0.5 (the raw signal would give 0.8)
    t = np.arange(0, 2.0, 1e-4)
    Q0 = 80e3
    Q = Q0 * (1 - 0.5 * np.sin(2 * np.pi * 2 * t)) + 0.3 * Q0 * np.sin(2 * np.pi * 150 * t)
    ind = wheel_force_indices(t, Q, Q0, rules)
    assert ind["wheel_unloading_max"] == pytest.approx(0.5, abs=0.01)
    assert ind["wheel_force_max_n"] == pytest.approx(1.5 * Q0, rel=0.01)
    assert ind["contact_loss_count"] == 0 and ind["contact_loss_max_s"] == 0.0


def test_contact_loss_count_and_durations(rules):
    # two losses of contact: 10 ms and 25 ms (dt = 1 ms)
    t = np.arange(0, 1.0, 1e-3)
    Q = np.full_like(t, 50e3)
    Q[100:110] = 0.0
    Q[500:525] = 0.0
    ind = wheel_force_indices(t, Q, 50e3, rules)
    assert ind["contact_loss_count"] == 2
    assert ind["contact_loss_max_s"] == pytest.approx(0.025)
    assert ind["contact_loss_total_s"] == pytest.approx(0.035)
