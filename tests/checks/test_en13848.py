"""EN 13848-5 / -6 classification of a rail-irregularity profile.

Synthetic profiles with known answers: sinusoids whose amplitudes the filters must keep (in the
pass band) or remove (outside it).
"""

from __future__ import annotations

import numpy as np
import pytest

from eurocheck.checks import load_ruleset
from eurocheck.checks.context import IrregularityProfile
from eurocheck.checks.en13848 import bandpass, classify_profile
from eurocheck.checks.evaluate import evaluate_checks

from .factories import by_id, ctx, mf_response, ttbi_response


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
