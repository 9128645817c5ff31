"""The one helper that compares a value with a limit: unknown limit → info with the reason,
else pass/fail with the utilisation, for upper (``max``) and lower (``min``) limits."""

from __future__ import annotations

import math

import pytest

from eurocheck.checks.common import finding_against_limit
from eurocheck.checks.finding import Governing


def test_unknown_limit_gives_info_with_the_reason(rules):
    rule = rules["en14363.contact-loss"]
    f = finding_against_limit(
        rule, "ttbi", 0.02, None, "s", reason="against the limit", reason_if_unknown="no limit"
    )
    assert f.status == "info"
    assert f.id == "en14363.contact-loss[ttbi]"
    assert (f.value, f.limit, f.utilisation, f.unit) == (0.02, None, None, "s")
    assert f.reason == "no limit"
    assert f.required is False


def test_unknown_limit_without_a_reason_is_an_error(rules):
    with pytest.raises(ValueError, match="limit is unknown"):
        finding_against_limit(rules["en14363.contact-loss"], None, 0.02, None, "s")


def test_upper_limit_pass_and_fail_with_utilisation(rules):
    rule = rules["en1990-a2.deck-acceleration"]
    gov = Governing(model="moving-force", train="HSLM-A1")
    ok = finding_against_limit(rule, None, 2.8, 3.5, "m/s²", reason="r", governing=gov)
    assert (ok.status, ok.value, ok.limit, ok.reason) == ("pass", 2.8, 3.5, "r")
    assert ok.utilisation == pytest.approx(0.8)
    assert ok.governing == gov and ok.required is True
    bad = finding_against_limit(rule, None, 4.2, 3.5, "m/s²")
    assert bad.status == "fail" and bad.utilisation == pytest.approx(1.2)
    at = finding_against_limit(rule, None, 3.5, 3.5, "m/s²")
    assert at.status == "pass" and at.utilisation == 1.0


def test_lower_limit_sense_min(rules):
    rule = rules["en1990-a2.comfort-deflection"]
    ok = finding_against_limit(rule, None, 1200.0, 1000.0, "", sense="min")
    assert ok.status == "pass" and ok.utilisation == pytest.approx(1000 / 1200)
    bad = finding_against_limit(rule, None, 800.0, 1000.0, "", sense="min")
    assert bad.status == "fail" and bad.utilisation == pytest.approx(1.25)
    stiff = finding_against_limit(rule, None, math.inf, 1000.0, "", sense="min")
    assert stiff.status == "pass" and stiff.utilisation == 0.0


def test_zero_limit_scale_and_tolerance(rules):
    rule = rules["en1991-2.additional-damping"]
    assert finding_against_limit(rule, None, 0.0, 0.0, "%").utilisation == 0.0
    assert finding_against_limit(rule, None, 0.001, 0.0, "%").utilisation == math.inf
    f = finding_against_limit(rule, None, 0.0050000001, 0.005, "%", scale=100, rtol=1e-6)
    assert f.status == "pass"
    assert (f.value, f.limit) == pytest.approx((0.50000001, 0.5))
    assert f.utilisation == pytest.approx(0.0050000001 / 0.005)
    with pytest.raises(ValueError, match="sense"):
        finding_against_limit(rule, None, 1.0, 1.0, "%", sense="upper")
