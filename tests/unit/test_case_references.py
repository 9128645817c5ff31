"""What a case file refers to is checked when it is loaded, before any analysis, and every
problem is located (file:line: key: message) and reported with the schema's problems at once:
trains (names, files, load), the annex and overlay files, the speed range with its defaults from
the rules, the output point spacing; and the schema's messages are in the case file's words."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from eurocheck.case import CaseError, load_case, parse_case_text
from tests.unit.test_case import GOOD


def problems_of(path: Path) -> list[str]:
    with pytest.raises(CaseError) as info:
        load_case(path)
    return [str(p) for p in info.value.problems]


def write(folder: Path, text: str, name: str = "bridge.yaml") -> Path:
    path = folder / name
    path.write_text(text, encoding="utf-8")
    return path


def test_everything_the_issue_lists_is_reported_at_once_with_its_line(tmp_path):
    text = (
        GOOD.replace("trains: [HSLM-A]", "trains: [HSLM-A, NO-SUCH-TRAIN, trains/none.yaml]")
        .replace("speeds: {min: 140 km/h, max: 360 km/h, step: 5 km/h}", "speeds: {min: 400 km/h}")
        .replace("mass: 10 t/m", "mass: -10 t/m")
    )
    text += "  deck_point_spacing: 100 m\nrules: {annex: nonexistent, overlays: [my-na.yaml]}\n"
    case = write(tmp_path, text)
    start = time.perf_counter()
    out = problems_of(case)
    assert time.perf_counter() - start < 10  # no modal analysis
    name = str(case)
    assert out[0] == f"{name}:5: bridge.mass: must be greater than 0 kg/m, got '-10 t/m'"
    assert out[1].startswith(f"{name}:14: analysis.trains[1]: unknown train 'NO-SUCH-TRAIN'")
    assert out[2] == (
        f"{name}:14: analysis.trains[2]: no such train file {tmp_path.resolve()}/trains/none.yaml"
    )
    assert out[3].startswith(
        f"{name}:15: analysis.speeds.min: min 400 km/h is above the default max 360 km/h "
        "(1.2 × line.max_line_speed, EN 1991-2 6.4.6.2)"
    )
    assert out[4].startswith(f"{name}:17: analysis.deck_point_spacing: '100 m' is more than 1/10")
    assert "use at most 2 m" in out[4]
    assert out[5].startswith(f"{name}:18: rules.annex: no annex overlay 'nonexistent'")
    assert "shipped: example-na" in out[5]
    assert (
        out[6]
        == f"{name}:18: rules.overlays[0]: no such overlay file {tmp_path.resolve()}/my-na.yaml"
    )
    assert len(out) == 7


def test_default_speed_range_follows_the_annex(tmp_path):
    text = GOOD.replace(
        "speeds: {min: 140 km/h, max: 360 km/h, step: 5 km/h}", "speeds: {min: 340 km/h}"
    )
    assert load_case(write(tmp_path, text)).analysis.speeds.min == pytest.approx(340 / 3.6)
    (msg,) = problems_of(write(tmp_path, text + "rules: {annex: example-na}\n"))
    assert "above the default max 330 km/h (1.1 × line.max_line_speed" in msg


def test_max_below_the_default_min(tmp_path):
    text = GOOD.replace(
        "speeds: {min: 140 km/h, max: 360 km/h, step: 5 km/h}", "speeds: {max: 100 km/h}"
    )
    (msg,) = problems_of(write(tmp_path, text))
    assert msg.endswith("give analysis.speeds.min as well, or a higher max")
    assert ":15: analysis.speeds.max: max 100 km/h is below the default min 144 km/h" in msg


def test_train_file_problems_are_listed_with_their_own_file_and_line(tmp_path):
    (tmp_path / "empty.csv").write_text("# name: empty\nposition [m], load [kN]\n0, 0\n3, 0\n")
    text = GOOD.replace("trains: [HSLM-A]", "trains: [empty.csv]").replace(
        "track: ballasted", "track: gravel"
    )
    case = write(tmp_path, text)
    out = problems_of(case)
    assert out[0].startswith(f"{case}:9: bridge.track: 'gravel' is not allowed")
    assert out[1] == (
        f"{case}:14: analysis.trains[0]: the train file {tmp_path}/empty.csv has 2 problem(s), "
        "listed with it"
    )
    assert out[2].startswith(f"{tmp_path}/empty.csv:3: axle load '0' is zero")
    assert out[3].startswith(f"{tmp_path}/empty.csv:4: axle load '0' is zero")


def test_an_overlay_that_cannot_be_applied_is_located(tmp_path):
    (tmp_path / "mine.yaml").write_text("changes:\n  en1990-a2.no-such-rule: {params: {x: 1}}\n")
    (tmp_path / "folder.yaml").mkdir()
    case = write(tmp_path, GOOD + "rules: {overlays: [mine.yaml]}\n")
    (msg,) = problems_of(case)
    assert msg.startswith(f"{case}:17: rules.overlays: mine.yaml:2: changes.en1990-a2.no-such-rule")
    (msg,) = problems_of(write(tmp_path, GOOD + "rules: {overlays: [folder.yaml]}\n"))
    assert "rules.overlays[0]" in msg and "is a folder" in msg


def test_valid_references_load(tmp_path):
    (tmp_path / "t.yaml").write_text("name: t\naxles: [[0 m, 170 kN], [3 m, 170 kN]]\n")
    text = GOOD.replace("trains: [HSLM-A]", "trains: [HSLM-A1, ICE2, t.yaml]")
    case = load_case(write(tmp_path, text + "rules: {annex: example-na}\n"))
    assert case.analysis.trains == ["HSLM-A1", "ICE2", "t.yaml"]


def test_references_are_relative_to_the_case_file_not_the_working_folder(tmp_path, monkeypatch):
    (tmp_path / "t.yaml").write_text("name: t\naxles: [[0 m, 170 kN], [3 m, 170 kN]]\n")
    case = write(tmp_path, GOOD.replace("trains: [HSLM-A]", "trains: [t.yaml]"))
    monkeypatch.chdir("/")
    assert load_case(case).analysis.trains == ["t.yaml"]


# --------------------------------------------------------------------------- schema wording


def problems(text: str) -> list[str]:
    with pytest.raises(CaseError) as info:
        parse_case_text(text, "bridge.yaml")
    return [str(p) for p in info.value.problems]


@pytest.mark.parametrize(
    ("old", "new", "expect"),
    [
        (
            "models: [moving-force]",
            "models: moving-force",
            "bridge.yaml:16: analysis.models: expected a list, e.g. [a, b] (got 'moving-force')",
        ),
        (
            "mass: 10 t/m",
            "mass: -10 t/m",
            "bridge.yaml:5: bridge.mass: must be greater than 0 kg/m, got '-10 t/m'",
        ),
        (
            "spans: [20 m]",
            "spans: []",
            "bridge.yaml:3: bridge.spans: give at least 1 value, got 0",
        ),
        (
            "name: Simply supported 20 m span",
            "name: ''",
            "bridge.yaml:1: name: must not be empty",
        ),
    ],
)
def test_no_parser_wording(old, new, expect):
    out = problems(GOOD.replace(old, new))
    assert out == [expect]
    for words in ("Input should", "CommentedSeq", "CommentedMap", "instance of"):
        assert words not in out[0]


def test_a_section_given_as_a_list_is_named_in_words():
    out = problems(GOOD.replace("bridge:\n", "bridge: [1]\nold_bridge:\n"))
    assert out[0].startswith("bridge.yaml:2: bridge: expected a mapping of keys (spans, ")
    assert out[0].endswith(", got a list")
    (msg,) = problems("- a\n- b\n")
    assert msg == "bridge.yaml:1: expected a mapping of keys (name:, bridge:, ...), found a list"


@pytest.mark.parametrize(
    ("supports", "vertical"),
    [
        ("[{vertical: 0 N/m}, {vertical: 0 N/m}]", 0),
        ("[pinned, {vertical: 0 N/m}]", 1),
        ("[{vertical: 0 N/m, rotational: 1e10 N*m}, {vertical: 0 N/m}]", 0),
    ],
)
def test_a_deck_that_is_a_mechanism_is_refused_at_its_supports(supports, vertical):
    (msg,) = problems(GOOD.replace("supports: [pinned, pinned]", f"supports: {supports}"))
    assert msg.startswith(
        f"bridge.yaml:8: bridge.supports: the deck is a mechanism ({vertical} support line"
    )


@pytest.mark.parametrize(
    "supports",
    [
        "[fixed, {vertical: 0 N/m}]",  # a cantilever
        "[{vertical: 2e9 N/m}, {vertical: 2e9 N/m}]",
        "[{rotational: 1e10 N*m}, pinned]",
    ],
)
def test_stable_supports_load(supports):
    parse_case_text(GOOD.replace("supports: [pinned, pinned]", f"supports: {supports}"))


def test_a_train_folder_is_named_as_a_folder(tmp_path):
    (tmp_path / "trains").mkdir()
    case = write(tmp_path, GOOD.replace("trains: [HSLM-A]", "trains: [trains/]"))
    (msg,) = problems_of(case)
    assert msg == (
        f"{case}:14: analysis.trains[0]: {tmp_path.resolve()}/trains is a folder, expected a "
        "train file (.yaml or .csv)"
    )
