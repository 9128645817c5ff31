"""``bridge.continuous: false``: a series of simply supported spans is modelled with a hinge
(rotational release) at every pier, not as a continuous beam. Two 20 m spans were solved as a
continuous beam (modes 5.000, 7.811, 20.0, 25.3 Hz; an LM71 hogging moment of −4.9 MN·m) while
the checks treated them as simple spans."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from eurocheck.checks.ruleset import load_ruleset
from eurocheck.pipeline import run_case
from eurocheck.structure import Support, build_beam, modal_analysis
from eurocheck.structure.influence import influence_lines
from eurocheck.trains.static_models import static_envelope

EI, M = 1.6211e10, 1.0e4
P = Support.pinned()


def _closed_form(spans, n_max=4):
    """f_n = (n² π / 2 L²) √(EI/m) of every span, sorted."""
    return np.sort(
        [
            n * n * math.pi / (2 * L * L) * math.sqrt(EI / M)
            for L in spans
            for n in range(1, n_max + 1)
        ]
    )


@pytest.mark.parametrize("spans", [[20.0, 20.0], [15.0, 20.0, 25.0]])
def test_modes_are_those_of_independent_simple_spans(spans):
    beam = build_beam(
        spans, [EI], [M], [P] * (len(spans) + 1), continuous=False, max_frequency_hz=90.0
    )
    assert beam.description.endswith("simply supported spans (hinge at each pier)")
    f = modal_analysis(beam, max_frequency_hz=70.0).frequencies_hz
    ref = _closed_form(spans)
    ref = ref[ref <= 70.0]
    np.testing.assert_allclose(f, ref, rtol=1e-4)


def test_influence_lines_and_lm71_of_a_series_of_simple_spans():
    spans = [15.0, 20.0]
    beam = build_beam(spans, [EI], [M], [P, P, P], continuous=False)
    x = np.linspace(0.0, 35.0, 701)
    pts = np.array([7.5, 15.0, 25.0])
    il = influence_lines(beam, x, pts)
    # the pier carries no moment, whatever the load position
    assert np.max(np.abs(il.moment[:, 1])) < 1e-9 and np.max(np.abs(il.moment_left[:, 1])) < 1e-9
    # midspan of the 20 m span: M = a (L - a) / L for a load at a in the span, 0 elsewhere
    a = x - 15.0
    exact = np.where(
        (a >= 0) & (a <= 20.0), np.minimum(a, 10.0) * (20.0 - np.maximum(a, 10.0)) / 20.0, 0.0
    )
    np.testing.assert_allclose(il.moment[:, 2], exact, atol=1e-9)
    # deflection at midspan of the 15 m span under a unit load there: L³ / (48 EI)
    i = int(np.argmin(np.abs(x - 7.5)))
    assert il.deflection[i, 0] == pytest.approx(15.0**3 / (48 * EI), rel=1e-9)
    # LM71: no hogging; the sagging maximum is that of the 20 m span on its own
    rs = load_ruleset()
    lm = static_envelope(il, "LM71", rs, spans)
    single = build_beam([20.0], [EI], [M], [P, P])
    xs = np.linspace(0.0, 20.0, 401)
    one = static_envelope(influence_lines(single, xs, np.array([10.0])), "LM71", rs, [20.0])
    assert lm.moment_min_nm > -1e-3
    assert lm.moment_max_nm == pytest.approx(one.moment_max_nm, rel=1e-6)


CASE = """\
name: two simple spans
bridge: {{spans: [20 m, 20 m], bending_stiffness: 1.6211e10 N*m**2, mass: 10 t/m, damping: 1 %,
         construction: prestressed-concrete, supports: [pinned, pinned, pinned], track: ballasted{extra}}}
line: {{max_line_speed: 300 km/h}}
analysis: {{trains: [HSLM-A1], speeds: {{min: 300 km/h, max: 310 km/h, step: 5 km/h}}}}
"""


def test_pipeline_models_continuous_false_with_hinges(tmp_path: Path):
    p = tmp_path / "c.yaml"
    p.write_text(CASE.format(extra=", continuous: false"))
    run = run_case(p)
    assert run.results_json["bridge"]["model"] == "2 simply supported spans (hinge at each pier)"
    f = run.results_json["modes"]["moving-force"]["frequency_hz"]
    np.testing.assert_allclose(f, _closed_form([20.0, 20.0], 3), rtol=1e-4)  # 5, 5, 20, 20, 45, 45
    lm = run.results_json["static"]["LM71"]
    assert lm["moment_min_nm"] > -1e-3  # was -4.9 MN·m
    assert lm["moment_max_nm"] == pytest.approx(
        run_case(_single(tmp_path)).results_json["static"]["LM71"]["moment_max_nm"], rel=1e-6
    )
    p.write_text(CASE.format(extra=""))
    cont = run_case(p)
    assert cont.results_json["bridge"]["model"] == "continuous beam over 2 spans"
    assert cont.results_json["static"]["LM71"]["moment_min_nm"] < -4e6


def _single(tmp_path: Path) -> Path:
    p = tmp_path / "one.yaml"
    p.write_text(
        CASE.format(extra="")
        .replace("[20 m, 20 m]", "[20 m]")
        .replace("[pinned, pinned, pinned]", "[pinned, pinned]")
    )
    return p
