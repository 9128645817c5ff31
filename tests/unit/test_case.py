"""The case file: a valid example loads to SI floats; each class of bad input gets a clear,
located message (file:line: key.path: message) and every problem is reported in one go."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from eurocheck.case import CaseError, load_case, parse_case_text

GOOD = textwrap.dedent(
    """\
    name: Simply supported 20 m span
    bridge:
      spans: [20 m]
      bending_stiffness: 1.6211e10 N*m**2
      mass: 10 t/m
      damping: 1 %
      construction: prestressed-concrete
      supports: [pinned, pinned]
      track: ballasted
    line:
      max_line_speed: 300 km/h
      track_maintenance: careful
    analysis:
      trains: [HSLM-A]
      speeds: {min: 140 km/h, max: 360 km/h, step: 5 km/h}
      models: [moving-force]
    """
)


def problems(text: str) -> list[str]:
    with pytest.raises(CaseError) as info:
        parse_case_text(text.encode(), "bridge.yaml")
    return [str(p) for p in info.value.problems]


def replace(old: str, new: str) -> str:
    assert old in GOOD
    return GOOD.replace(old, new)


def test_issue_example_loads_in_si():
    case = parse_case_text(GOOD, "bridge.yaml")
    assert case.bridge.spans == [20.0]
    assert case.bridge.bending_stiffness == pytest.approx(1.6211e10)
    assert case.bridge.mass == pytest.approx(10_000.0)  # 10 t/m
    assert case.bridge.damping == pytest.approx(0.01)  # 1 %
    assert case.line.max_line_speed == pytest.approx(300 / 3.6)
    assert case.analysis.speeds.min == pytest.approx(140 / 3.6)
    assert case.analysis.speeds.step == pytest.approx(5 / 3.6)


def test_units_are_converted_from_any_consistent_unit():
    case = parse_case_text(
        replace("mass: 10 t/m", "mass: 10000 kg/m").replace("20 m]", "20000 mm]")
    )
    assert case.bridge.mass == pytest.approx(10_000.0)
    assert case.bridge.spans == [pytest.approx(20.0)]


def test_multi_span_per_span_values_and_elastic_support():
    text = replace("spans: [20 m]", "spans: [15 m, 20 m, 15 m]")
    text = text.replace("mass: 10 t/m", "mass: [10 t/m, 12 t/m, 10 t/m]")
    text = text.replace(
        "supports: [pinned, pinned]",
        "supports: [pinned, {vertical: 2e9 N/m, rotational: 1e10 N*m/rad}, fixed, {vertical: 5e8 N/m}]",
    )
    case = parse_case_text(text)
    assert case.bridge.per_span("mass") == [10_000.0, 12_000.0, 10_000.0]
    assert case.bridge.per_span("bending_stiffness") == [pytest.approx(1.6211e10)] * 3
    assert case.bridge.supports[1].vertical == pytest.approx(2e9)
    assert case.bridge.supports[3].rotational is None
    assert case.bridge.is_continuous


def test_unknown_key_with_did_you_mean():
    out = problems(replace("bending_stiffness:", "bending_stifness:"))
    text = "\n".join(out)
    assert (
        "bridge.yaml:4: bridge.bending_stifness: unknown key 'bending_stifness'; did you mean 'bending_stiffness'?"
        in text
    )
    assert "bridge.bending_stiffness: required key is missing" in text


def test_missing_required_key():
    out = problems(replace("  track: ballasted\n", ""))
    assert out == ["bridge.yaml:2: bridge.track: required key is missing (track on the deck)"]


def test_wrong_dimension_names_value_and_expected_unit():
    (msg,) = problems(replace("mass: 10 t/m", "mass: 35 GPa"))
    assert msg.startswith("bridge.yaml:5: bridge.mass: '35 GPa'")
    assert "mass per length" in msg and "kg/m" in msg


def test_missing_unit():
    (msg,) = problems(replace("max_line_speed: 300 km/h", "max_line_speed: 300"))
    assert msg.startswith("bridge.yaml:11: line.max_line_speed: 300 has no unit")
    assert "km/h" in msg


def test_unknown_unit():
    (msg,) = problems(replace("mass: 10 t/m", "mass: 10 tonnez/m"))
    assert "bridge.yaml:5: bridge.mass" in msg and "cannot read" in msg


@pytest.mark.parametrize(
    ("old", "new", "expect"),
    [
        (
            "spans: [20 m]",
            "spans: [-20 m]",
            "bridge.yaml:3: bridge.spans[0]: must be greater than 0 m, got '-20 m'",
        ),
        (
            "damping: 1 %",
            "damping: 100 %",
            "bridge.yaml:6: bridge.damping: a damping ratio must be less than 100 %",
        ),
        ("damping: 1 %", "damping: -1 %", "bridge.yaml:6: bridge.damping: must be at least 0"),
        ("mass: 10 t/m", "mass: 0 t/m", "bridge.yaml:5: bridge.mass: must be greater than 0 kg/m"),
    ],
)
def test_non_physical_values(old, new, expect):
    out = problems(replace(old, new))
    assert any(p.startswith(expect) for p in out), out


def test_inconsistent_lists():
    out = problems(
        replace("spans: [20 m]", "spans: [15 m, 20 m, 15 m]").replace(
            "supports: [pinned, pinned]", "supports: [pinned, pinned, pinned]"
        )
    )
    # each at its own key's line, not at `bridge:`
    assert out == [
        "bridge.yaml:8: bridge.supports: 3 entries for 3 spans: give one per support line (4)"
    ]
    out = problems(replace("mass: 10 t/m", "mass: [10 t/m, 12 t/m]"))
    assert out == ["bridge.yaml:5: bridge.mass: 2 values for 1 span (give one value or 1)"]


def test_wrong_choice_lists_the_options():
    (msg,) = problems(replace("track: ballasted", "track: balasted"))
    assert (
        msg
        == "bridge.yaml:9: bridge.track: 'balasted' is not allowed: expected 'ballasted' or 'ballastless'"
    )


def test_all_problems_reported_at_once_in_line_order():
    text = (
        replace("mass: 10 t/m", "mass: 35 GPa")
        .replace("track: ballasted", "track: x")
        .replace("300 km/h", "300")
    )
    out = problems(text)
    assert len(out) == 3
    assert [int(p.split(":")[1]) for p in out] == [5, 9, 11]


def test_hslm_b_needs_n_and_d():
    (msg,) = problems(replace("trains: [HSLM-A]", "trains: [HSLM-B]"))
    assert "analysis.hslm_b is missing" in msg and "Figure 6.14" in msg


def test_ttbi_is_a_model():
    """TTBI is wired (it was refused before); its trains need vehicle data (HSLM-A has it)."""
    case = parse_case_text(replace("models: [moving-force]", "models: [ttbi]"), "bridge.yaml")
    assert case.analysis.models == ["ttbi"]


def test_malformed_yaml_has_a_line():
    (msg,) = problems(GOOD.replace("  mass: 10 t/m\n", "  mass: [10 t/m\n"))
    assert msg.startswith("bridge.yaml:") and "malformed YAML" in msg
    line = int(msg.split(":")[1])
    assert 5 <= line <= 7


def test_duplicate_key_is_malformed():
    (msg,) = problems(GOOD.replace("  mass: 10 t/m\n", "  mass: 10 t/m\n  mass: 12 t/m\n"))
    assert "malformed YAML" in msg


@pytest.mark.parametrize(
    ("content", "expect"),
    [
        (b"", "is empty"),
        (b"# only a comment\n\n", "is empty"),
        (b"\x89PNG\r\n\x1a\n\x00\x00\x00", "is a binary file"),
        (b"\xff\xfe\xfa not utf8", "is not UTF-8 text"),
        (b"- a\n- b\n", "expected a mapping"),
        (b"just a string", "expected a mapping"),
    ],
)
def test_unreadable_content(tmp_path: Path, content: bytes, expect: str):
    f = tmp_path / "case.yaml"
    f.write_bytes(content)
    with pytest.raises(CaseError) as info:
        load_case(f)
    assert expect in str(info.value)
    assert str(info.value).startswith(str(f))


def test_missing_file_and_folder(tmp_path: Path):
    with pytest.raises(CaseError, match="no such file"):
        load_case(tmp_path / "nope.yaml")
    with pytest.raises(CaseError, match="is a folder"):
        load_case(tmp_path)


def test_quantities_are_finite():
    (msg,) = problems(replace("mass: 10 t/m", "mass: inf t/m"))
    assert msg.startswith("bridge.yaml:5: bridge.mass:") and "not a finite number" in msg


FIGURE = """\
  figure_a23:
    source: illustrative test values, not EN 1990 Figure A2.3
    speeds: [200 km/h, 300 km/h]
    spans: [10 m, 20 m, 40 m]
    l_over_delta: [[800, 900, 1000], [1000, 1200, 1400]]
"""


def test_figure_a23_table_is_read_in_si():
    case = parse_case_text(GOOD + FIGURE)
    fig = case.analysis.figure_a23
    assert fig.speeds == [pytest.approx(200 / 3.6), pytest.approx(300 / 3.6)]
    assert fig.l_over_delta[1][2] == 1400


def test_figure_a23_table_shape_is_checked():
    out = problems(GOOD + FIGURE.replace("[1000, 1200, 1400]", "[1000, 1200]"))
    assert out == [
        "bridge.yaml:17: analysis.figure_a23: l_over_delta must have 2 rows (one per speed) of 3 values (one per span)"
    ]
