"""A user finite-element length or deck-point spacing may not under-resolve the highest
frequency analysed (the spatial counterparts of the time-step limit): ``element_length: 5 m``
on the 20 m example put n3 at 45.8 Hz instead of 45.0 (+1.8 %) and ran silently."""

from __future__ import annotations

from pathlib import Path

import pytest

from eurocheck.case import CaseError
from eurocheck.pipeline import run_case

ROOT = Path(__file__).resolve().parents[2]


def _case(tmp_path: Path, bridge: str = "", analysis: str = "") -> Path:
    text = (ROOT / "examples" / "simply-supported-20m.yaml").read_text()
    text = text.replace("trains: [HSLM-A] ", "trains: [HSLM-A1]")
    text = text.replace(
        "speeds: {min: 140 km/h, max: 360 km/h, step: 5 km/h}",
        "speeds: {min: 320 km/h, max: 330 km/h, step: 5 km/h, refine: false}",
    )
    if bridge:
        text = text.replace("  track: ballasted", f"  {bridge}\n  track: ballasted", 1)
    if analysis:
        text = text.replace("  models: [moving-force]", f"  models: [moving-force]\n  {analysis}")
    p = tmp_path / "c.yaml"
    p.write_text(text)
    return p


@pytest.mark.parametrize(
    "bridge, analysis, key, bound",
    [
        ("element_length: 5 m", "", "bridge.element_length", "1.65 m"),
        ("", "deck_point_spacing: 2 m", "analysis.deck_point_spacing", "1.11 m"),
    ],
)
def test_coarse_user_mesh_or_points_are_refused_located(tmp_path, bridge, analysis, key, bound):
    p = _case(tmp_path, bridge, analysis)
    written = (bridge or analysis).split(":")[0]
    line = next(i for i, t in enumerate(p.read_text().splitlines(), 1) if written + ":" in t)
    with pytest.raises(CaseError) as err:
        run_case(p)
    (problem,) = err.value.problems
    assert (problem.path, problem.line) == (key, line)
    assert f"must be <= {bound}" in problem.message


def test_fine_enough_user_mesh_and_points_run_and_agree(tmp_path):
    ref = run_case(_case(tmp_path)).envelopes.deck_acc_max_ms2.max()
    run = run_case(_case(tmp_path, "element_length: 1.6 m", "deck_point_spacing: 1 m"))
    assert run.envelopes.deck_acc_max_ms2.max() == pytest.approx(ref, rel=0.02)
