"""Bounded input: file size, YAML alias expansion, text length and model size each have a named
limit, and going over it is a located error that names the limit, found fast and in little
memory (the inputs here would take minutes and gigabytes without the limits)."""

from __future__ import annotations

import sys
import time
from pathlib import Path

import pytest

from eurocheck import case_checks
from eurocheck.case import (
    MAX_FILE_BYTES,
    MAX_NODES,
    MAX_SPANS,
    MAX_STRING_CHARS,
    CaseError,
    load_case,
    parse_case_text,
)
from eurocheck.study.spec import MAX_CELLS, load_study
from tests.unit.test_case import GOOD


def problems(text: str | bytes, name: str = "bridge.yaml") -> list[str]:
    with pytest.raises(CaseError) as info:
        parse_case_text(text, name)
    return [str(p) for p in info.value.problems]


def alias_bomb(levels: int = 9, width: int = 10) -> str:
    """A 'billion laughs': ``width ** levels`` values from a few hundred bytes."""
    lines = ["lol0: &a0 [" + ", ".join(["lol"] * width) + "]"]
    for i in range(1, levels):
        lines.append(f"lol{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * width) + "]")
    return "\n".join(lines) + "\n"


def test_an_alias_bomb_is_refused_fast():
    start = time.perf_counter()
    (msg,) = problems(GOOD + alias_bomb())
    assert time.perf_counter() - start < 2.0
    assert msg.startswith("bridge.yaml:")
    assert f"more than {MAX_NODES} values" in msg and "MAX_NODES" in msg


def test_an_alias_bomb_under_a_known_key_is_refused_fast():
    levels = ["&a0 [" + ", ".join(["lol"] * 10) + "]"]
    levels += [f"&a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 9)]
    start = time.perf_counter()
    out = problems(GOOD + f"rules:\n  overlays: [{', '.join(levels)}]\n")
    assert time.perf_counter() - start < 2.0
    (msg,) = out
    assert msg.startswith("bridge.yaml:18: rules.overlays[") and "MAX_NODES" in msg


def test_aliases_within_the_limit_still_work():
    text = GOOD.replace("speeds: {min: 140 km/h, max: 360 km/h, step: 5 km/h}", "speeds: *s")
    text = text.replace("analysis:\n", "x_speeds: &s {min: 140 km/h, max: 360 km/h}\nanalysis:\n")
    assert "x_speeds" in " ".join(problems(text))  # an unknown key, but no size problem


def test_a_large_file_is_not_read(tmp_path: Path):
    path = tmp_path / "big.yaml"
    path.write_bytes(GOOD.encode() + b"xx: " + b"x" * (50 * 1024 * 1024) + b"\n")
    start = time.perf_counter()
    with pytest.raises(CaseError) as info:
        load_case(path)
    assert time.perf_counter() - start < 2.0
    (problem,) = info.value.problems
    assert str(problem) == (
        f"{path}: is 50 MiB; a case file may have at most 1 MiB (MAX_FILE_BYTES): is it the "
        "right file?"
    )
    (msg,) = problems(b"x" * (MAX_FILE_BYTES + 1))  # text given directly, too
    assert "MAX_FILE_BYTES" in msg


def test_a_long_description_is_refused_at_its_line():
    text = GOOD.replace("bridge:\n", f"description: {'x' * (MAX_STRING_CHARS + 1)}\nbridge:\n")
    (msg,) = problems(text)
    assert msg == (
        f"bridge.yaml:2: description: a text of {MAX_STRING_CHARS + 1} characters; at most "
        f"{MAX_STRING_CHARS} are allowed (MAX_STRING_CHARS)"
    )
    ok = GOOD.replace("bridge:\n", f"description: {'x' * MAX_STRING_CHARS}\nbridge:\n")
    assert len(parse_case_text(ok).description) == MAX_STRING_CHARS


def test_a_long_value_under_an_unknown_key_is_refused():
    out = problems(GOOD + f"notes: {'y' * 100_000}\n")
    assert "bridge.yaml:17: notes: a text of 100000 characters" in out[0]


def test_too_many_spans():
    n = MAX_SPANS + 1
    text = GOOD.replace("spans: [20 m]", "spans: [" + ", ".join(["20 m"] * n) + "]").replace(
        "supports: [pinned, pinned]", "supports: [" + ", ".join(["pinned"] * (n + 1)) + "]"
    )
    (msg,) = problems(text)
    assert msg == (
        f"bridge.yaml:3: bridge.spans: at most {MAX_SPANS} values are allowed (MAX_SPANS: the "
        f"model size, run time and memory grow with the spans), got {n}"
    )
    ok = text.replace("20 m, " * 1, "", 1).replace("pinned, ", "", 1)
    assert len(parse_case_text(ok).bridge.spans) == MAX_SPANS


def test_too_many_speeds():
    text = GOOD.replace("step: 5 km/h", "step: 0.01 km/h")
    (msg,) = problems(text)
    assert msg.startswith("bridge.yaml:15: analysis.speeds.step: the step 0.01 km/h gives 22001")
    assert f"at most {case_checks.MAX_SPEEDS}" in msg and "MAX_SPEEDS" in msg


def test_too_many_output_points_and_elements():
    text = GOOD.replace(
        "models: [moving-force]", "models: [moving-force]\n  deck_point_spacing: 1 mm"
    )
    text = text.replace("track: ballasted", "track: ballasted\n  element_length: 1 mm")
    out = problems(text)
    assert out[0].startswith(
        "bridge.yaml:10: bridge.element_length: '1 mm' gives 20000 finite elements; "
        f"at most {case_checks.MAX_ELEMENTS}"
    )
    assert out[1].startswith(
        "bridge.yaml:18: analysis.deck_point_spacing: the deck of 20 m gets 20001 output points"
    )
    assert "MAX_DECK_POINTS" in out[1] and "MAX_ELEMENTS" in out[0]


def test_a_tiny_time_step_is_refused():
    text = GOOD.replace("models: [moving-force]", "models: [moving-force]\n  time_step: 1 ns")
    (msg,) = problems(text)
    assert msg == "bridge.yaml:17: analysis.time_step: must be at least 1e-05 s, got '1 ns'"


def test_an_overlay_alias_bomb_is_refused_fast(tmp_path: Path):
    (tmp_path / "bomb.yaml").write_text("changes: {}\n" + alias_bomb())
    case = tmp_path / "bridge.yaml"
    case.write_text(GOOD + "rules: {overlays: [bomb.yaml]}\n")
    start = time.perf_counter()
    with pytest.raises(CaseError) as info:
        load_case(case)
    assert time.perf_counter() - start < 2.0
    out = [str(p) for p in info.value.problems]
    assert any(p.startswith(f"{tmp_path}/bomb.yaml:") and "MAX_NODES" in p for p in out), out
    assert any("rules.overlays[0]" in p for p in out), out


def test_a_large_overlay_is_not_read(tmp_path: Path):
    (tmp_path / "big.yaml").write_bytes(b"changes: {}\n#" + b"x" * MAX_FILE_BYTES)
    case = tmp_path / "bridge.yaml"
    case.write_text(GOOD + "rules: {overlays: [big.yaml]}\n")
    with pytest.raises(CaseError) as info:
        load_case(case)
    assert any(
        "an overlay file may have at most 1 MiB (MAX_FILE_BYTES)" in str(p)
        for p in info.value.problems
    )


def test_a_study_alias_bomb_and_too_many_cells(tmp_path: Path):
    (tmp_path / "base.yaml").write_text(GOOD)
    study = tmp_path / "study.yaml"
    study.write_text("study: s\nbase: base.yaml\nvary: {bridge.mass: [1 t/m]}\n" + alias_bomb())
    start = time.perf_counter()
    with pytest.raises(CaseError, match="MAX_NODES"):
        load_study(study)
    assert time.perf_counter() - start < 2.0
    values = ", ".join(f"{i + 1} t/m" for i in range(101))
    study.write_text(
        "study: s\nbase: base.yaml\nvary:\n"
        f"  bridge.mass: [{values}]\n  bridge.damping: [{values}]\n"
    )
    with pytest.raises(CaseError) as info:
        load_study(study)
    (msg,) = [str(p) for p in info.value.problems]
    assert msg == (
        f"{study}:3: vary: the study has 10201 cells; at most {MAX_CELLS} are allowed "
        "(MAX_CELLS): vary fewer values, or split the study"
    )


def test_a_deck_too_long_for_the_default_elements():
    text = GOOD.replace("spans: [20 m]", "spans: [6 km]").replace(
        "models: [moving-force]", "models: [moving-force]\n  deck_point_spacing: 100 m"
    )
    (msg,) = problems(text)
    assert msg.startswith("bridge.yaml:3: bridge.spans: the deck of 6000 m needs at least 12000")
    assert "MAX_ELEMENTS" in msg


def test_deep_nesting_is_said_in_words():
    """Nesting deeper than Python's recursion allows. ruamel's composer recurses about four
    frames per level (under the default limit of 1000, 247 levels are already too deep), so half
    the limit is twice too deep; 5000 levels took 30 s to scan, for the same error."""
    depth = sys.getrecursionlimit() // 2
    (msg,) = problems(GOOD + "x: " + "[" * depth + "]" * depth + "\n")
    assert msg == (
        "bridge.yaml: is nested too deeply (lists or mappings hundreds of levels inside each "
        "other), expected a case file"
    )


def test_a_device_without_size_is_not_read_whole():
    with pytest.raises(CaseError) as info:
        load_case("/dev/zero")
    (problem,) = info.value.problems
    assert str(problem).startswith("/dev/zero: is more than 1 MiB; a case file may have at most")
