"""A vehicle model the train cannot be reduced to is a located case error (exit 2, nothing
written): the wheel model needs one wheelset mass, and the Eurostar of TTB-2D has two."""

from __future__ import annotations

from pathlib import Path

from tests.fixtures.cases import wheel_model_case
from tests.fixtures.cli import run

CASE = wheel_model_case("eurostar wheel model", train="Eurostar")


def test_wheel_model_of_a_train_with_two_wheelset_masses_is_located(tmp_path: Path):
    case = tmp_path / "case.yaml"
    case.write_text(CASE, encoding="utf-8")
    line = CASE.splitlines().index("  vehicle_model: wheel") + 1
    proc = run(str(case), "--out", str(tmp_path / "out"), "--quiet")
    assert proc.returncode == 2, proc.stderr
    assert f"case.yaml:{line}: ttbi.vehicle_model: wheel:" in proc.stderr
    assert "one wheelset mass" in proc.stderr
    assert not (tmp_path / "out").exists()
