"""Unit traps: ``t`` and ``tonne`` are metric tonnes; units a bridge engineer could type meaning
something else than pint reads (``ton`` is the US short ton, 9.3 % light) are refused with a
message naming the metric unit to write."""

from __future__ import annotations

import pytest

from eurocheck.case import CaseError, parse_case_text
from eurocheck.trains.real import TrainFileError, parse_train_text
from eurocheck.units import UnitError, parse_quantity
from tests.unit.test_case import GOOD


@pytest.mark.parametrize(
    ("text", "unit", "si"),
    [
        ("10 t/m", "kg/m", 10_000.0),
        ("10 tonne/m", "kg/m", 10_000.0),
        ("10 tonnes/m", "kg/m", 10_000.0),
        ("10 Mg/m", "kg/m", 10_000.0),
        ("10000 kg/m", "kg/m", 10_000.0),
        ("100 kN/m", "N/m", 100_000.0),
        ("2 tf", "N", 2 * 9806.65),  # metric tonne-force
        ("10 kip", "N", 44_482.216152605),  # unambiguous imperial units stay readable
        ("10 ft", "m", 3.048),
        ("100 mph", "m/s", 44.704),
    ],
)
def test_metric_tonnes_and_unambiguous_units(text, unit, si):
    assert parse_quantity(text, unit) == pytest.approx(si)


@pytest.mark.parametrize(
    ("text", "unit", "write"),
    [
        ("10 ton/m", "kg/m", "write t"),
        ("10 tons/m", "kg/m", "write t"),
        ("10 short_ton/m", "kg/m", "write t"),
        ("10 long_ton/m", "kg/m", "write t"),
        ("10 US_ton/m", "kg/m", "write t"),
        ("10 UK_ton/m", "kg/m", "write t"),
        ("10 kiloton/m", "kg/m", "write t"),
        ("10 mt/m", "kg/m", "write t"),  # "metric ton" to some; a millitonne to pint
        ("10 T/m", "kg/m", "write t"),  # tesla
        ("200 cwt/m", "kg/m", "write kg or t"),
        ("200 hundredweight/m", "kg/m", "write kg or t"),
        ("200 long_hundredweight/m", "kg/m", "write kg or t"),
        ("20 ton_force", "N", "write kN"),
        ("20 long_ton_force", "N", "write kN"),
    ],
)
def test_ambiguous_units_are_refused_naming_the_metric_unit(text, unit, write):
    with pytest.raises(UnitError, match="ambiguous") as info:
        parse_quantity(text, unit)
    assert write in str(info.value) and repr(text) in str(info.value)


def test_ton_in_a_case_file_is_a_located_error():
    text = GOOD.replace("mass: 10 t/m", "mass: 10 ton/m")
    with pytest.raises(CaseError) as info:
        parse_case_text(text, "bridge.yaml")
    (problem,) = [str(p) for p in info.value.problems]
    assert problem.startswith("bridge.yaml:5: bridge.mass: '10 ton/m'")
    assert "US short ton" in problem and "write t" in problem


@pytest.mark.parametrize(
    "train",
    [
        "name: x\nunits: {position: m, load: ton}\naxles: [[0, 17], [3, 17]]\n",
        "name: x\naxles: [[0 m, 17 ton], [3 m, 17 ton]]\n",
    ],
)
def test_ton_in_a_train_file_is_refused(train):
    with pytest.raises(TrainFileError, match=r"ambiguous.*write t"):
        parse_train_text(train, "t.yaml")


def test_ton_in_an_overlay_is_refused_at_its_line(tmp_path):
    from eurocheck.case import load_case

    (tmp_path / "mine.yaml").write_text(
        "changes:\n  en1991-2.hslm-b:\n    params:\n      P: 19 ton\n"
    )
    case = tmp_path / "bridge.yaml"
    case.write_text(GOOD + "rules: {overlays: [mine.yaml]}\n")
    with pytest.raises(CaseError) as info:
        load_case(case)
    out = [str(p) for p in info.value.problems]
    assert out[1] == (
        f"{tmp_path}/mine.yaml:4: changes.en1991-2.hslm-b.params.P: '19 ton': the unit 'ton' is "
        "ambiguous (pint reads it as the US short ton (907.18 kg)); write t (or tonne, Mg) for "
        "metric tonnes of 1000 kg"
    )
    assert out[0].startswith(f"{case}:17: rules.overlays[0]: the overlay file")
