"""The ordered list of checks and the verdict: every finding well formed, the verdict rules."""

from __future__ import annotations

from eurocheck.checks.evaluate import evaluate_checks, verdict
from eurocheck.checks.finding import Finding

from .factories import ctx, mf_response, ttbi_response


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
