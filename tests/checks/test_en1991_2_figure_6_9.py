"""EN 1991-2 Figure 6.9: the decision on a table of cases covering every encoded branch.

The Figure 6.10 limits used: L = 20 m → 4.00 Hz ≤ n0 ≤ 10.08 Hz; L = 45 m → lower
23.58 × 45^−0.592 = 2.46 Hz, upper 94.76 × 45^−0.748 = 5.53 Hz.
"""

from __future__ import annotations

import pytest

from eurocheck.checks import load_ruleset
from eurocheck.checks.context import CheckContext
from eurocheck.checks.en1991_2 import check_dynamic_analysis_required, dynamic_analysis_required

KMH = 1 / 3.6


def ctx(v_kmh, spans=(20.0,), continuous=False, n0=6.0, simple=None, nT=None, freqs=None):
    return CheckContext(
        spans_m=list(spans), continuous=continuous, construction="steel", track="ballasted",
        max_line_speed_ms=v_kmh * KMH, track_maintenance="standard", alpha=1.0, n0_hz=n0,
        frequencies_hz=list(freqs or ([] if n0 is None else [n0])), simple_structure=simple,
        torsional_frequency_hz=nT,
    )  # fmt: skip


# (case, context, required, conservative, text in the outcome or path)
CASES = [
    ("A yes, B continuous", ctx(160, spans=(20, 20), continuous=True), False, False, "note 5"),
    ("A yes, C within", ctx(160, n0=6.0), False, False, "within Figure 6.10"),
    ("A yes, C above upper (note 7)", ctx(160, n0=12.0), True, False, "above the upper limit"),
    ("A yes, C below lower (uncertain wiring)", ctx(160, n0=3.0), True, True,
     "conservative: Figure 6.9 wiring not confirmed"),
    ("A yes, n0 unknown", ctx(160, n0=None), True, True, "n0 unknown"),
    ("A yes, L outside Figure 6.10", ctx(160, spans=(3.0,), n0=30.0), True, True, "outside"),
    ("A yes, exactly 200 km/h", ctx(200, n0=6.0), False, False, "≤ 200 km/h"),
    ("A no, D not simple", ctx(250, simple=False), True, False, "simple structure: no"),
    ("A no, D unknown", ctx(250, simple=None), True, True, "not stated"),
    ("A no, D simple but continuous", ctx(250, spans=(20, 20), continuous=True, simple=True),
     True, False, "continuous deck"),
    ("A no, F n_T unknown", ctx(250, simple=True), True, True, "n_T unknown"),
    ("A no, F n_T ≤ 1.2 n0", ctx(250, simple=True, n0=6.0, nT=7.0), True, False, "≤ 1.2·n0"),
    ("A no, G Annex F not encoded", ctx(250, simple=True, n0=6.0, nT=10.0), True, True,
     "Annex F not encoded"),
    ("A no, E not applied by default", ctx(250, spans=(45,), simple=True, n0=4.0, nT=10.0),
     True, True, "E: not applied"),
]  # fmt: skip


@pytest.mark.parametrize(("case", "context", "required", "conservative", "text"), CASES,
                         ids=[c[0] for c in CASES])  # fmt: skip
def test_figure_6_9_branches(rules, case, context, required, conservative, text):
    d = dynamic_analysis_required(context, rules)
    assert d.required is required, d
    assert d.conservative is conservative, d
    assert text in d.outcome + " " + d.reason


def test_n0_from_the_modes_when_not_given(rules):
    # n0 unknown in the context but the first mode is 6 Hz → within the limits at L = 20 m
    d = dynamic_analysis_required(ctx(160, n0=None, freqs=[6.0, 24.0]), rules)
    assert d.required is False


def test_node_e_switched_on_by_overlay(tmp_path):
    # the [R] branch E: L = 45 m ≥ 40 m and 2.46 ≤ n0 = 4.0 ≤ 5.53 Hz → no dynamic analysis
    over = tmp_path / "node-e.yaml"
    over.write_text(
        "overlay: confirm node E\nchanges:\n  en1991-2.dynamic-analysis-required:\n"
        "    params: {apply_long_span_branch: true}\n    source: checked against the licensed text\n",
        encoding="utf-8",
    )
    rules = load_ruleset(overlays=[over])
    d = dynamic_analysis_required(ctx(250, spans=(45,), simple=True, n0=4.0, nT=10.0), rules)
    assert d.required is False and "node E" in d.outcome
    # n0 = 6 Hz is above the upper limit 5.53 Hz at 45 m: E not met, continues to F/G
    d = dynamic_analysis_required(ctx(250, spans=(45,), simple=True, n0=6.0, nT=10.0), rules)
    assert d.required is True


def test_finding_says_why_and_that_it_is_conservative(rules):
    f = check_dynamic_analysis_required(ctx(160, n0=3.0), rules)
    assert f.status == "info" and f.id == "en1991-2.dynamic-analysis-required"
    assert f.value == "dynamic analysis required (conservative: Figure 6.9 wiring not confirmed)"
    assert "not confirmed" in f.reason and "conservatively" in f.reason
    assert f.details["path"][0].startswith("A:")
