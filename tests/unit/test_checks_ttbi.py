"""Checks of a TTBI run: wheel-force indices from a time history, EN 13848 profile
classification, and the Figure A2.3 comfort route with a user table.

Synthetic signals with known answers: sinusoids whose amplitudes the filters must keep (in the
pass band) or remove (outside it).
"""

from __future__ import annotations

import numpy as np
import pytest

from eurocheck.checks import load_ruleset
from eurocheck.checks.context import FigureA23Table, IrregularityProfile
from eurocheck.checks.en13848 import bandpass, classify_profile
from eurocheck.checks.en14363 import wheel_force_indices
from eurocheck.checks.evaluate import evaluate_checks
from eurocheck.response import StaticEffects

from .test_checks_evaluate import by_id, ctx, mf_response, ttbi_response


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


def profile(dx=0.25, length=2000.0, a1=2e-3, a2=5e-3):
    # 10 m wavelength (in D1 = 3–25 m) of amplitude a1 and 45 m (in D2 = 25–70 m) of amplitude a2
    x = np.arange(0, length, dx)
    return x, a1 * np.sin(2 * np.pi * x / 10) + a2 * np.sin(2 * np.pi * x / 45)


def test_bandpass_separates_d1_and_d2():
    x, z = profile()
    d1 = bandpass(x, z, (3, 25))
    d2 = bandpass(x, z, (25, 70))
    mid = slice(len(x) // 4, 3 * len(x) // 4)  # away from the ends
    # each band keeps its own sinusoid: σ = a/√2 → 1.414 mm and 3.536 mm (±5 %, filter skirts)
    assert np.std(d1[mid]) == pytest.approx(2e-3 / np.sqrt(2), rel=0.05)
    assert np.std(d2[mid]) == pytest.approx(5e-3 / np.sqrt(2), rel=0.05)
    with pytest.raises(ValueError, match="too coarse"):
        bandpass(np.arange(0, 500, 2.0), np.zeros(250), (3, 25))
    with pytest.raises(ValueError, match="shorter"):
        bandpass(np.arange(0, 50, 0.25), np.zeros(200), (25, 70))


def test_classification_without_user_limits_is_not_assessed(rules):
    x, z = profile()
    c = classify_profile(x, z, 250 / 3.6, rules)
    assert c["D1"]["peak_m"] == pytest.approx(2e-3, rel=0.06)
    assert c["D1"]["level"] is None and c["quality_class"] is None
    assert "NOT verified" in c["D1"]["recalled"]
    prof = IrregularityProfile(x, z, "two sines")
    fs = by_id(evaluate_checks(ctx(irregularity=prof), [ttbi_response()], rules))
    f = fs["en13848-5.longitudinal-level-limits"]
    assert f.status == "not-assessed" and f.required is False
    assert "not encoded" in f.reason and "NOT verified" in f.reason
    # no profile with a moving-force run: not applicable
    fs = by_id(evaluate_checks(ctx(), [mf_response()], rules))
    assert fs["en13848-5.longitudinal-level-limits"].status == "not-applicable"


def test_classification_with_user_limits(tmp_path):
    # user-supplied (illustrative) limits for V ≤ 300 km/h: D1 AL 1.5 / IL 3 / IAL 6 mm;
    # D2 AL 6 / IL 9 / IAL 12 mm; the profile's D1 peak ≈ 2 mm → 'AL', D2 ≈ 5 mm → 'below AL'
    over = tmp_path / "track.yaml"
    over.write_text(
        "changes:\n"
        "  en13848-5.longitudinal-level-limits:\n"
        "    table:\n"
        "      columns: {band: '', v_max: km/h, AL: mm, IL: mm, IAL: mm}\n"
        "      rows: [[D1, 300, 1.5, 3, 6], [D2, 300, 6, 9, 12]]\n"
        "  en13848-6.quality-classes:\n"
        "    table:\n"
        "      columns: {class: '', v_max: km/h, sd_max: mm}\n"
        "      rows: [[A, 300, 1.0], [B, 300, 1.6], [C, 300, 2.5]]\n",
        encoding="utf-8",
    )
    rules = load_ruleset(overlays=[over])
    x, z = profile()
    c = classify_profile(x, z, 250 / 3.6, rules)
    assert (c["D1"]["level"], c["D2"]["level"]) == ("AL", "below AL")
    # D1 σ ≈ 1.414 mm (largest over 200 m windows) → class B (≤ 1.6 mm)
    assert c["quality_class"] == "B"
    fs = by_id(
        evaluate_checks(ctx(irregularity=IrregularityProfile(x, z, "p")), [ttbi_response()], rules)
    )
    f = fs["en13848-5.longitudinal-level-limits"]
    assert f.status == "info" and f.value == "D1: AL, D2: below AL" and f.provenance == "user"
    assert fs["en13848-6.quality-classes"].value == "B"


# An illustrative user table (NOT Figure A2.3's values, which are not known): two speed curves.
A23 = FigureA23Table(
    speeds_kmh=[200.0, 300.0],
    spans_m=[10.0, 30.0, 60.0],
    l_over_delta=[[800.0, 1200.0, 1400.0], [1000.0, 1800.0, 2200.0]],
    source="test table, illustrative",
)


def test_figure_a23_route_with_user_table(rules):
    # V = 250 km/h → the 300 km/h curve (next higher speed); L = 20 m: interpolate 1000..1800
    # at 10 → 30 m: 1000 + 0.5 × 800 = 1400; b_v = 1.0 (very good); one span: × 0.7 = 980.
    # δ = Φ3(20) × δ(LM71) = 1.2356019 × 0.02 = 0.0247120 m (α = 1.0) → L/δ = 809.3 < 980: fail
    fs = by_id(evaluate_checks(ctx(figure_a23_table=A23, alpha=1.33), [mf_response()], rules))
    f = fs["en1990-a2.comfort-deflection"]
    assert f.status == "fail"
    assert f.limit == pytest.approx(980.0)
    assert f.value == pytest.approx(20 / (1.2356019 * 0.02), rel=1e-6)  # α not applied
    assert f.required is True  # no TTBI comfort result: this route is the one that counts
    # a stiffer deck: δ(LM71) = 0.01 m → L/δ = 20 / 0.012356 = 1618.6 ≥ 980: pass
    stiff = {"LM71": StaticEffects("LM71", [0.01], [10.0], 5e6, 0.0, 1e6, 1e-3)}
    f = by_id(evaluate_checks(ctx(figure_a23_table=A23, static_effects=stiff), [], rules))[
        "en1990-a2.comfort-deflection"
    ]
    assert f.status == "pass"
    # three continuous spans of 20 m: × 0.9 → 1400 × 0.9 = 1260; at 120 km/h the 200 km/h curve
    three = {
        "LM71": StaticEffects("LM71", [0.01, 0.01, 0.01], [10.0, 30.0, 50.0], 5e6, -3e6, 1e6, 1e-3)
    }
    f = by_id(evaluate_checks(ctx(figure_a23_table=A23, static_effects=three, spans_m=[20.0] * 3,
                                  continuous=True), [], rules))["en1990-a2.comfort-deflection"]  # fmt: skip
    assert f.limit == pytest.approx(1260.0)
    # 'good' level (1.3 m/s²) by overlay would divide by 1.3; without a table: not assessed
    f = by_id(evaluate_checks(ctx(), [mf_response()], rules))["en1990-a2.comfort-deflection"]
    assert f.status == "not-assessed" and "not encoded" in f.reason


def test_figure_a23_outside_table(rules):
    # V = 350 km/h is above the highest curve → not assessed (never extrapolated)
    fs = by_id(evaluate_checks(ctx(figure_a23_table=A23, max_line_speed_ms=350 / 3.6), [], rules))
    f = fs["en1990-a2.comfort-deflection"]
    assert f.status == "not-assessed" and "above the highest curve" in f.reason


def test_continuous_deck_static_route_uses_sw0(rules):
    # 2 continuous spans of 20 m: L_Φ = max(1.2 × 20, 20) = 24 m;
    # Φ3(24) = 2.16 / (4.898979 − 0.2) + 0.73 = 0.459674 + 0.73 = 1.189674.
    # SW/0 moment 6e6 > LM71 5e6 → static route = 1.189674 × 1.0 × 6e6 = 7.13804e6 N·m
    se = {
        "LM71": StaticEffects("LM71", [0.01, 0.01], [8.0, 32.0], 5e6, -4e6, 1e6, 1e-3),
        "SW/0": StaticEffects("SW/0", [0.012, 0.012], [8.0, 32.0], 6e6, -5e6, 1e6, 1e-3),
    }
    c = ctx(spans_m=[20.0, 20.0], continuous=True, static_effects=se)
    fs = by_id(evaluate_checks(c, [mf_response()], rules))
    f = fs["en1991-2.design-load-effect[moment]"]
    assert f.limit == pytest.approx(1.189674 * 6e6, rel=1e-6)
    assert "SW/0" in f.reason
    d = fs["en1990-a2.vertical-deflection"]
    # SW/0 deflection governs: 1.189674 × 0.012 = 0.014276 m vs 20/600 = 0.033333 m
    assert d.value == pytest.approx(1.189674 * 0.012, rel=1e-6) and d.governing.train == "SW/0"
