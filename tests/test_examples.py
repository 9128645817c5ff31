"""Every shipped example case runs end to end and writes the contract's outputs (scikit-fem habit:
each example is exercised by a test)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from eurocheck.pipeline import run_case, write_outputs

ROOT = Path(__file__).resolve().parents[1]
#: Case examples; study files (``study-*.yaml``) are exercised by tests/unit/test_study.py.
EXAMPLES = sorted(p for p in (ROOT / "examples").glob("*.yaml") if not p.name.startswith("study-"))


def test_there_are_examples():
    assert len(EXAMPLES) >= 3


@pytest.mark.parametrize("case", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_example_runs(case: Path, tmp_path: Path):
    local = tmp_path / case.name
    shutil.copy(case, local)
    for extra in case.parent.glob("*"):
        if extra.suffix in (".csv", ".yaml") and extra != case:
            shutil.copy(extra, tmp_path / extra.name)
    run = run_case(local)
    written = write_outputs(run, tmp_path / "out")
    names = {p.name for p in written}
    assert {"results.json", "envelopes.csv", "report.pdf", "report.html"} <= names
    results = json.loads((tmp_path / "out" / "results.json").read_text())
    assert results["verdict"] in ("pass", "fail", "incomplete")
    assert len(results["checks"]) >= 5
    models = set(run.envelopes["model"])
    assert models == set(run.case.analysis.models)
    assert (tmp_path / "out" / "report.pdf").stat().st_size > 20_000


def test_readme_example_passes_every_assessed_check(tmp_path: Path):
    """The README's first command runs examples/box-girder-20m.yaml: exit status 0 (its verdict is
    'incomplete' only because of checks a 2D moving-force model cannot assess); the issue's light
    5 Hz span fails the deck acceleration (exit status 1)."""
    box = run_case(ROOT / "examples" / "box-girder-20m.yaml")
    assert box.exit_status == 0
    assert box.results.verdict == "incomplete"
    assert not [f for f in box.results.checks if f.status == "fail"]
    acc = box.results.finding("en1990-a2.deck-acceleration[moving-force]")
    assert acc is not None
    assert acc.status == "pass" and acc.value < acc.limit
