"""EN 1990 A2.4.4.2.1(4)P: the mode that defines the cut-off max(30 Hz, 1.5 n0, n3) is always
kept. The cut-off is found from a first modal pass and the modes from a second one on a finer
mesh; the same n3 came out ~1e-10 Hz higher in the second pass and an exact comparison dropped
it (a 20 m span on springs lost 22 % of its peak deck acceleration)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from eurocheck.checks import load_ruleset
from eurocheck.checks.en1990_a2 import frequency_cutoff
from eurocheck.pipeline import run_case
from eurocheck.structure import Support, build_beam, modal_analysis

RS = load_ruleset()
SUPPORTS = {
    "pinned": [Support.pinned(), Support.pinned()],
    "fixed-pinned": [Support.fixed(), Support.pinned()],
    "fixed": [Support.fixed(), Support.fixed()],
    "springs": [Support(2e9, 0.0), Support(2e9, 1e10)],
}

CASE = """\
name: cut-off
bridge: {{spans: [{span} m], bending_stiffness: 1.6211e10 N*m**2, mass: 10 t/m, damping: 1 %,
         construction: prestressed-concrete, supports: {supports}, track: ballasted}}
line: {{max_line_speed: 300 km/h}}
analysis: {{trains: [{trains}], speeds: {{min: {vmin} km/h, max: {vmax} km/h, step: 5 km/h}}}}
"""


def _pipeline_modes(spans, supports, ei=1.6211e10, m=1e4):
    """The pipeline's two passes: cut-off from the first, modes up to it from the second."""
    first = modal_analysis(build_beam(spans, [ei], [m], supports), n_modes=3)
    cutoff, _ = frequency_cutoff(list(first.frequencies_hz), RS)
    beam = build_beam(spans, [ei], [m], supports, max_frequency_hz=cutoff)
    return first, cutoff, modal_analysis(beam, max_frequency_hz=cutoff)


@pytest.mark.parametrize("name", sorted(SUPPORTS))
def test_sweep_of_spans_keeps_the_cutoff_mode(name):
    """Spans 5..60 m in 1 m steps, two stiffness/mass pairs: every mode of the first pass at or
    below the cut-off is found again (in particular n3 when it defines the cut-off)."""
    lost = []
    for span in np.arange(5.0, 61.0, 1.0):
        for ei, m in ((1.6211e10, 1e4), (5e9, 8e3)):
            first, cutoff, modes = _pipeline_modes([span], SUPPORTS[name], ei, m)
            wanted = int(np.sum(first.frequencies_hz <= cutoff))
            if modes.frequencies_hz.size < wanted:
                lost.append((float(span), ei, cutoff))
    assert not lost


def test_cutoff_tolerance_is_relative():
    """A cut-off equal to a natural frequency to 1e-9 relative keeps that mode."""
    beam = build_beam([20.0], [1.6211e10], [1e4], SUPPORTS["pinned"])
    f3 = modal_analysis(beam, n_modes=3).frequencies_hz[2]
    for rel in (-1e-9, 0.0, 1e-9):
        assert modal_analysis(beam, max_frequency_hz=f3 * (1 - rel)).frequencies_hz.size == 3
    assert modal_analysis(beam, max_frequency_hz=f3 * (1 - 1e-3)).frequencies_hz.size == 2


def _run(tmp_path, **kw):
    p = tmp_path / "c.yaml"
    p.write_text(CASE.format(**kw))
    return run_case(p)


def test_pipeline_16m_pinned_keeps_the_70_hz_mode(tmp_path: Path):
    """A plain pinned 16 m span: n3 = 70.3 Hz defines the cut-off and must be analysed."""
    run = _run(tmp_path, span=16, supports="[pinned, pinned]", trains="HSLM-A1", vmin=300, vmax=310)
    f = run.results_json["modes"]["moving-force"]["frequency_hz"]
    assert len(f) == 3 and f[2] == pytest.approx(70.31, rel=1e-3)


def test_pipeline_springs_keeps_n3(tmp_path: Path):
    """Vertical springs 2e9 N/m, one rotational spring 1e10 N·m/rad (the issue's supports) on a
    22 m span: n3 = 32.9 Hz defines the cut-off; it was dropped, leaving 5.6 and 17.3 Hz."""
    sup = "[{vertical: 2e9 N/m}, {vertical: 2e9 N/m, rotational: 1e10 N*m/rad}]"
    run = _run(tmp_path, span=22, supports=sup, trains="HSLM-A1", vmin=300, vmax=310)
    f = run.results_json["modes"]["moving-force"]["frequency_hz"]
    assert len(f) == 3
    assert math.isclose(f[2], run.responses[0].modes.cutoff_hz, rel_tol=1e-6)
