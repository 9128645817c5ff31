"""Findings on synthetic responses: pass, fail, not-applicable, not-assessed, governing case.

The responses are built by hand here, so every expected value is known exactly.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from eurocheck.checks.context import CheckContext
from eurocheck.checks.evaluate import evaluate_checks, verdict
from eurocheck.checks.finding import Finding
from eurocheck.response import ENVELOPE_COLUMNS, Modes, Response, StaticEffects


def envelope(model: str, rows: list[dict]) -> pd.DataFrame:
    """An envelope with every contract column; unspecified values NaN."""
    full = []
    for r in rows:
        row = {c: np.nan for c in ENVELOPE_COLUMNS}
        row["model"] = model
        row.update(r)
        full.append(row)
    return pd.DataFrame(full, columns=list(ENVELOPE_COLUMNS))


def modes(freqs=(5.0, 20.0, 45.1), cutoff=45.1) -> Modes:
    f = np.asarray(freqs, dtype=float)
    x = np.linspace(0, 20, 5)
    return Modes(f, np.ones_like(f), x, np.zeros((5, f.size)), cutoff, "max(30 Hz, 1.5·n0, n3)")


def hslm_rows(acc: dict[tuple[str, float], float], **extra) -> list[dict]:
    rows = []
    for i in range(1, 11):
        for v in (140.0, 200.0, 300.0):
            rows.append(
                {
                    "train": f"HSLM-A{i}",
                    "speed_kmh": v,
                    "deck_acc_max_ms2": acc.get((f"HSLM-A{i}", v), 1.0),
                    "deck_acc_location_m": 10.0,
                    "deck_disp_max_m": 0.004,
                    "deck_disp_location_m": 10.0,
                    "deck_disp_static_max_m": 0.003,
                    "phi_dyn": 0.2,
                    "moment_static_max_nm": 4.0e6,
                    "phi_dyn_moment": 0.2,
                    **extra,
                }
            )
    return rows


def mf_response(acc=None, model="moving-force", damping=None, speeds=(140.0, 200.0, 300.0)):
    env = envelope(model, hslm_rows(acc or {}))
    env = env[env["speed_kmh"].isin(speeds)].reset_index(drop=True)
    return Response(
        model=model,
        envelopes=env,
        modes=modes(),
        damping=damping or {"zeta": 0.01, "delta_zeta": 0.0, "zeta_total": 0.01, "source": "table"},
        info={"frequency_limit": "mode truncation at 45.1 Hz", "speeds_kmh": list(speeds)},
    )


def ctx(**kw) -> CheckContext:
    base = dict(
        spans_m=[20.0],
        continuous=False,
        construction="prestressed-concrete",
        track="ballasted",
        max_line_speed_ms=250 / 3.6,
        track_maintenance="standard",
        alpha=1.0,
        n0_hz=5.0,
        frequencies_hz=[5.0, 20.0, 45.1],
        static_effects={
            "LM71": StaticEffects("LM71", [0.02], [10.0], 5e6, 0.0, 1e6, 1e-3),
        },
    )
    base.update(kw)
    return CheckContext(**base)


def by_id(findings: list[Finding]) -> dict[str, Finding]:
    ids = [f.id for f in findings]
    assert len(ids) == len(set(ids)), "finding ids are unique"
    return {f.id: f for f in findings}


def test_deck_acceleration_pass_and_governing_case(rules):
    # the largest acceleration 2.9 m/s² (HSLM-A4, 300 km/h) < 3.5 m/s² (ballasted)
    r = mf_response({("HSLM-A4", 300.0): 2.9})
    f = by_id(evaluate_checks(ctx(), [r], rules))["en1990-a2.deck-acceleration[moving-force]"]
    assert f.status == "pass"
    assert f.value == pytest.approx(2.9)
    assert f.limit == pytest.approx(3.5)
    assert f.utilisation == pytest.approx(2.9 / 3.5)
    assert (
        f.governing.model,
        f.governing.train,
        f.governing.speed_kmh,
        f.governing.location_m,
    ) == (
        "moving-force",
        "HSLM-A4",
        300.0,
        10.0,
    )
    assert "mode truncation at 45.1 Hz" in f.reason


def test_deck_acceleration_fail_ballastless_limit(rules):
    # 5.6 m/s² > 5 m/s² on a direct-fastened deck; 4.5 m/s² would pass there
    r = mf_response({("HSLM-A2", 200.0): 5.6})
    fs = evaluate_checks(ctx(track="ballastless"), [r], rules)
    f = by_id(fs)["en1990-a2.deck-acceleration[moving-force]"]
    assert (f.status, f.limit, f.governing.train) == ("fail", 5.0, "HSLM-A2")
    assert verdict(fs) == "fail"
    r2 = mf_response({("HSLM-A2", 200.0): 4.5})
    f2 = by_id(evaluate_checks(ctx(track="ballastless"), [r2], rules))[
        "en1990-a2.deck-acceleration[moving-force]"
    ]
    assert f2.status == "pass"


def test_running_safety_not_applicable_for_moving_force(rules):
    fs = by_id(evaluate_checks(ctx(), [mf_response()], rules))
    for rid in ("en14363.wheel-unloading", "en14363.wheel-force-max", "en14363.contact-loss"):
        assert fs[rid].status == "not-applicable"
        assert "moving-force" in fs[rid].reason
    assert fs["en1990-a2.comfort-levels"].status == "not-applicable"


def test_deflection_not_assessed_without_static_effects(rules):
    fs = evaluate_checks(ctx(static_effects={}), [mf_response()], rules)
    f = by_id(fs)["en1990-a2.vertical-deflection"]
    assert f.status == "not-assessed" and "static_effects" in f.reason
    assert verdict(fs) == "incomplete"


def test_vertical_deflection_l600(rules):
    # L = 20 m, Φ3(20) = 2.16/(sqrt(20) - 0.2) + 0.73 = 1.2356; α = 1.1;
    # δ = 1.2356 × 1.1 × 0.02 m = 0.027183 m; limit 20/600 = 0.033333 m -> pass, u = 0.8155
    fs = by_id(evaluate_checks(ctx(alpha=1.1), [mf_response()], rules))
    f = fs["en1990-a2.vertical-deflection"]
    assert f.status == "pass"
    assert f.value == pytest.approx(1.2356019 * 1.1 * 0.02, rel=1e-6)
    assert f.limit == pytest.approx(20 / 600)
    assert f.utilisation == pytest.approx(0.8155, abs=1e-4)
    # δ(LM71) = 0.03 m: 1.2356 × 0.03 = 0.03707 > 0.03333 -> fail
    big = {"LM71": StaticEffects("LM71", [0.03], [10.0], 5e6, 0.0, 1e6, 1e-3)}
    f2 = by_id(evaluate_checks(ctx(static_effects=big), [], rules))["en1990-a2.vertical-deflection"]
    assert f2.status == "fail"


def test_twist_and_transverse_not_assessed_but_not_required(rules):
    fs = by_id(evaluate_checks(ctx(), [mf_response()], rules))
    for rid in ("en1990-a2.deck-twist", "en1990-a2.transverse-deformation"):
        assert fs[rid].status == "not-assessed"
        assert "2D" in fs[rid].reason
        assert fs[rid].required is False


def test_verdict_rules():
    def f(status, required=True):
        reason = "" if status in ("pass", "fail", "info") else "why"
        return Finding("x", "s", "c", "t", status, reason=reason, required=required)

    assert verdict([f("pass"), f("info")]) == "pass"
    assert verdict([f("pass"), f("not-assessed", required=False)]) == "pass"
    assert verdict([f("pass"), f("not-assessed")]) == "incomplete"
    assert verdict([f("fail"), f("not-assessed")]) == "fail"
    assert verdict([f("not-applicable")]) == "pass"


def test_every_finding_is_well_formed(rules):
    fs = evaluate_checks(ctx(), [mf_response(), ttbi_response()], rules)
    for f in fs:
        d = f.to_dict()
        assert d["id"].split("[")[0] in rules, f"finding id {f.id} names a rule"
        assert d["status"] in ("pass", "fail", "not-applicable", "not-assessed", "info")
        assert d["clause"] and d["standard"]
        if f.status in ("pass", "fail"):
            assert f.value is not None and f.limit is not None


def ttbi_response(wu=0.3, closs=0.0, cba=0.8):
    rows = hslm_rows({}, wheel_unloading_max=wu, contact_loss_max_s=closs, car_body_acc_max_ms2=cba)
    env = envelope("ttbi", rows)
    env.loc[5, "wheel_unloading_max"] = wu + 0.1  # governing row: HSLM-A2 at 300 km/h
    env.loc[5, "car_body_acc_max_ms2"] = cba + 0.1
    return Response(
        model="ttbi",
        envelopes=env,
        modes=modes(),
        damping={"zeta": 0.01, "delta_zeta": 0.0, "source": "table"},
        info={"frequency_limit": "low-pass filter at 45.1 Hz", "speeds_kmh": [140.0, 200.0, 300.0]},
    )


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


def test_car_body_comfort_levels(rules):
    # governing b_v = 0.8 + 0.1 = 0.9 ≤ 1.0 (very good, the default required level)
    fs = by_id(evaluate_checks(ctx(), [ttbi_response()], rules))
    f = fs["en1990-a2.comfort-levels[ttbi]"]
    assert (f.status, f.limit, f.details["level_reached"]) == ("pass", 1.0, "very-good")
    # 1.2 + 0.1 = 1.3 > 1.0 -> fail, level reached 'good' (1.3 ≤ 1.3)
    f2 = by_id(evaluate_checks(ctx(), [ttbi_response(cba=1.2)], rules))[
        "en1990-a2.comfort-levels[ttbi]"
    ]
    assert f2.status == "fail" and f2.details["level_reached"] == "good"


def test_additional_damping_findings(rules):
    # L = 15 m < 30 m: Δζ = 0.65 % expected; the run used it -> pass
    dz = 0.0065271966527
    r = mf_response(
        model="moving-force+additional-damping",
        damping={"zeta": 0.01, "delta_zeta": dz, "source": "table"},
    )
    c = ctx(spans_m=[15.0], n0_hz=6.0)
    f = by_id(evaluate_checks(c, [r], rules))[
        "en1991-2.additional-damping[moving-force+additional-damping]"
    ]
    assert f.status == "pass" and f.value == pytest.approx(0.6527, abs=1e-3)
    # L = 35 m ≥ 30 m with Δζ = 0 -> not applicable
    r0 = mf_response(
        model="moving-force+additional-damping", damping={"zeta": 0.01, "delta_zeta": 0.0}
    )
    f0 = by_id(evaluate_checks(ctx(spans_m=[35.0]), [r0], rules))[
        "en1991-2.additional-damping[moving-force+additional-damping]"
    ]
    assert f0.status == "not-applicable" and "30" in f0.reason
    # Δζ with TTBI -> fail; no Δζ with TTBI -> no finding
    t = ttbi_response()
    t.damping["delta_zeta"] = 0.003
    assert (
        by_id(evaluate_checks(ctx(), [t], rules))["en1991-2.additional-damping[ttbi]"].status
        == "fail"
    )
    assert "en1991-2.additional-damping[ttbi]" not in by_id(
        evaluate_checks(ctx(), [ttbi_response()], rules)
    )


def test_damping_above_table_fails(rules):
    # Table 6.6 prestressed concrete L = 20 m: ζ = 1.0 %; the case used 2 % -> fail
    r = mf_response(damping={"zeta": 0.02, "source": "case"})
    f = by_id(evaluate_checks(ctx(), [r], rules))["en1991-2.damping[moving-force]"]
    assert f.status == "fail" and f.limit == pytest.approx(1.0)
    r = mf_response(damping={"zeta": 0.01, "source": "table"})
    assert (
        by_id(evaluate_checks(ctx(), [r], rules))["en1991-2.damping[moving-force]"].status == "pass"
    )


def test_speed_range_and_cutoff_coverage(rules):
    # V = 250 km/h: 40 m/s = 144 km/h ... 1.2 × 250 = 300 km/h; speeds 140..300 cover it
    fs = by_id(evaluate_checks(ctx(), [mf_response()], rules))
    assert fs["en1991-2.speed-range[moving-force]"].status == "pass"
    assert fs["en1990-a2.frequency-cutoff[moving-force]"].status == "pass"
    # speeds up to 200 km/h only -> fail; modes up to 20 Hz only -> fail (cut-off 45.1 Hz? no:
    # with modes 5, 20 Hz the cut-off is max(30, 7.5) = 30 Hz > 20 Hz)
    r = mf_response(speeds=(140.0, 200.0))
    r.modes = modes((5.0, 20.0), cutoff=20.0)
    fs = by_id(evaluate_checks(ctx(), [r], rules))
    assert fs["en1991-2.speed-range[moving-force]"].status == "fail"
    f = fs["en1990-a2.frequency-cutoff[moving-force]"]
    assert f.status == "fail" and f.limit == pytest.approx(30.0)
    # modes 5, 20, 28 Hz searched up to 30 Hz: complete up to the cut-off max(30, 7.5, 28) = 30
    r.modes = modes((5.0, 20.0, 28.0), cutoff=30.0)
    f = by_id(evaluate_checks(ctx(), [r], rules))["en1990-a2.frequency-cutoff[moving-force]"]
    assert f.status == "pass" and f.value == pytest.approx(30.0)


def test_hslm_selection(rules):
    fs = by_id(evaluate_checks(ctx(), [mf_response()], rules))
    assert fs["en1991-2.hslm-selection"].status == "pass"
    # L = 5 m simply supported: HSLM-B required, not analysed -> not assessed
    fs = by_id(evaluate_checks(ctx(spans_m=[5.0]), [mf_response()], rules))
    f = fs["en1991-2.hslm-selection"]
    assert f.status == "not-assessed" and "HSLM-B" in f.reason


def test_design_load_effect_eq_6_15(rules):
    # L_Φ = 20 m, n0 = 5 Hz, v > 22 m/s so α' = 1:
    # φ″ = 0.01 × [56 e^(-(20/10)²) + 50 (20·5/80 − 1) e^(-(20/20)²)]
    #    = 0.01 × [56 × 0.0183156 + 50 × 0.25 × 0.3678794] = 0.01 × [1.025674 + 4.598493] = 0.0562417
    # dynamic route: (1 + 0.2 + 0.0562417/2) × 0.003 m = 0.00368436 m
    # static route: Φ3(20) × α × δ(LM71) = 1.2356019 × 1 × 0.02 = 0.0247120 m -> static governs
    fs = by_id(evaluate_checks(ctx(), [mf_response()], rules))
    f = fs["en1991-2.design-load-effect[deflection]"]
    assert f.status == "info"
    assert f.value == pytest.approx((1.2 + 0.0562417 / 2) * 0.003, rel=1e-5)
    assert f.limit == pytest.approx(1.2356019 * 0.02, rel=1e-6)
    assert "static route" in f.reason
    m = fs["en1991-2.design-load-effect[moment]"]
    # moment: (1.2281209) × 4e6 = 4.91248e6 vs 1.2356 × 5e6 = 6.178e6
    assert m.value == pytest.approx(1.2281209 * 4e6, rel=1e-5)
    assert m.limit == pytest.approx(1.2356019 * 5e6, rel=1e-6)
    assert not math.isnan(m.value)


def test_additional_damping_several_spans(rules):
    # spans 10 m and 15 m: Δζ(10) = 0.329 %, Δζ(15) = 0.653 % → at most the smaller, 0.329 %
    model = "moving-force+additional-damping"
    fid = f"en1991-2.additional-damping[{model}]"
    c = ctx(spans_m=[10.0, 15.0])
    ok = mf_response(model=model, damping={"zeta": 0.01, "delta_zeta": 0.00328})
    assert by_id(evaluate_checks(c, [ok], rules))[fid].status == "pass"
    too_much = mf_response(model=model, damping={"zeta": 0.01, "delta_zeta": 0.0065272})
    f = by_id(evaluate_checks(c, [too_much], rules))[fid]
    assert f.status == "fail" and f.limit == pytest.approx(0.32888, abs=1e-4)
    # a 35 m span: no Δζ allowed
    used = mf_response(model=model, damping={"zeta": 0.01, "delta_zeta": 0.003})
    f = by_id(evaluate_checks(ctx(spans_m=[15.0, 35.0]), [used], rules))[fid]
    assert f.status == "fail" and f.limit == 0.0


def test_deck_acceleration_info_when_figure_6_9_needs_no_dynamic_analysis(rules):
    # V = 160 km/h, simply supported L = 20 m, n0 = 5 Hz within 4.0..10.08 Hz: no acceleration
    # check (Figure 6.9); a 4 m/s² result is reported as info, not as a fail
    r = mf_response({("HSLM-A1", 200.0): 4.0})
    fs = evaluate_checks(ctx(max_line_speed_ms=160 / 3.6), [r], rules)
    f = by_id(fs)["en1990-a2.deck-acceleration[moving-force]"]
    assert f.status == "info" and f.details["status_if_required"] == "fail"
    assert f.required is False and "not required" in f.reason


def test_speed_range_failure_shows_the_bound_that_fails(rules):
    """EN 1991-2 6.4.6.2(1): speeds 150–400 km/h on a 300 km/h line cover 1.2·V = 360 km/h but
    start above v_min = 40 m/s = 144 km/h; the finding's value and limit are that lower bound,
    not the (satisfied) upper one."""
    r = mf_response(speeds=(150.0, 200.0, 300.0))
    r.envelopes.loc[r.envelopes["speed_kmh"] == 300.0, "speed_kmh"] = 400.0
    r.info["speeds_kmh"] = [150.0, 200.0, 400.0]
    f = by_id(evaluate_checks(ctx(max_line_speed_ms=300 / 3.6), [r], rules))[
        "en1991-2.speed-range[moving-force]"
    ]
    assert f.status == "fail"
    assert f.value == pytest.approx(150.0) and f.limit == pytest.approx(144.0)
    assert "above v_min" in f.reason and "below" not in f.reason
    # the upper bound missing alone: its numbers are shown
    f = by_id(evaluate_checks(ctx(max_line_speed_ms=300 / 3.6), [mf_response()], rules))[
        "en1991-2.speed-range[moving-force]"
    ]
    assert f.status == "fail" and f.value == pytest.approx(300.0)
    assert f.limit == pytest.approx(360.0)
