"""The report says how the deck was modelled (a continuous beam, or simply supported spans with
a hinge at each pier for ``bridge.continuous: false``)."""

from __future__ import annotations

from pathlib import Path

from eurocheck.pipeline import run_case
from eurocheck.report.render import render_html

ROOT = Path(__file__).resolve().parents[2]


def test_report_states_the_hinged_model(tmp_path: Path):
    text = (ROOT / "examples" / "simply-supported-20m.yaml").read_text()
    text = text.replace("spans: [20 m]", "spans: [20 m, 20 m]\n  continuous: false")
    text = text.replace("supports: [pinned, pinned]", "supports: [pinned, pinned, pinned]")
    text = text.replace("trains: [HSLM-A]", "trains: [HSLM-A1]").replace(
        "step: 5 km/h}", "step: 40 km/h, refine: false}"
    )
    case = tmp_path / "two.yaml"
    case.write_text(text)
    run = run_case(case)
    assert run.results.bridge.model == "2 simply supported spans (hinge at each pier)"
    html = render_html(run.results, run.responses)
    assert "modelled as" in html and "2 simply supported spans (hinge at each pier)" in html
