"""A study's invalid cells are blamed on the study line that caused them, once, in the case file's
words; what a cell refers to (trains) is checked when the grid is expanded."""

from __future__ import annotations

from pathlib import Path

import pytest

from eurocheck.case import CaseError
from eurocheck.study.grid import expand
from eurocheck.study.spec import load_study
from tests.unit.test_case import GOOD


def problems(tmp_path: Path, study: str) -> list[str]:
    (tmp_path / "base.yaml").write_text(GOOD)
    path = tmp_path / "study.yaml"
    path.write_text("study: s\nbase: base.yaml\n" + study)
    with pytest.raises(CaseError) as info:
        expand(load_study(path))
    return [str(p) for p in info.value.problems]


def test_a_negative_varied_mass_is_blamed_once_at_its_line(tmp_path):
    out = problems(
        tmp_path,
        "vary:\n  bridge.mass: [-5 t/m, 15 t/m]\n"
        "derive:\n  bridge.bending_stiffness: {first_frequency: 8 Hz}\n",
    )
    assert out == [
        f"{tmp_path}/study.yaml:4: vary.bridge.mass[0]: bridge.mass: must be greater than 0 kg/m, "
        "got '-5 t/m' (cell 0)"
    ]


def test_a_stiffness_list_of_the_wrong_length_is_blamed_at_its_own_line(tmp_path):
    out = problems(
        tmp_path,
        "vary:\n  bridge.mass: [5 t/m, 6 t/m]\n"
        "  bridge.bending_stiffness: [[1e10 N*m**2, 1e10 N*m**2], 2e10 N*m**2]\n",
    )
    assert out == [
        f"{tmp_path}/study.yaml:5: vary.bridge.bending_stiffness[0]: bridge.bending_stiffness: "
        "2 values for 1 span (give one value or 1) (cells 0, 2)"
    ]


def test_an_unknown_train_of_a_cell_is_found_when_the_grid_is_expanded(tmp_path):
    (tmp_path / "empty.csv").write_text("# name: empty\nposition [m], load [kN]\n0, 0\n")
    out = problems(
        tmp_path, "vary:\n  analysis.trains: [[HSLM-A1], [no-such-train], [empty.csv]]\n"
    )
    assert out[0].startswith(f"{tmp_path}/empty.csv:3: axle load '0' is zero")
    assert out[1].startswith(
        f"{tmp_path}/study.yaml:4: vary.analysis.trains[1]: analysis.trains[0]: unknown train "
        "'no-such-train'"
    )
    assert out[2].startswith(
        f"{tmp_path}/study.yaml:4: vary.analysis.trains[2]: analysis.trains[0]: the train file"
    )
    assert len(out) == 3


def test_a_value_not_a_list_is_said_in_words(tmp_path):
    (tmp_path / "base.yaml").write_text(GOOD)
    path = tmp_path / "study.yaml"
    path.write_text("study: s\nbase: base.yaml\nvary:\n  bridge.spans: 5 m\n")
    with pytest.raises(CaseError) as info:
        load_study(path)
    (msg,) = [str(p) for p in info.value.problems]
    assert msg == f"{path}:4: vary.bridge.spans: expected a list, e.g. [a, b] (got '5 m')"
