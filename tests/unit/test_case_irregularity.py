"""The ``ttbi.irregularity`` spectrum form and ``reference_without_bridge`` of the case file:
accepted values, and bad values as located errors (file:line: key: message)."""

from __future__ import annotations

import pytest

from eurocheck.case import SPECTRUM_NAMES, CaseError, parse_case_text
from eurocheck.track.irregularity import SPECTRA
from tests.fixtures.cases import wheel_model_case

BASE = wheel_model_case("irregularity case", ttbi_extra=["irregularity: IRR"])
LINE = BASE.splitlines().index("  irregularity: IRR") + 1


def case(irregularity: str):
    return parse_case_text(BASE.replace("IRR", irregularity), "c.yaml")


def test_the_case_names_every_spectrum_the_track_package_has():
    assert set(SPECTRUM_NAMES) == set(SPECTRA)


def test_spectrum_form_with_every_key():
    irr = case(
        "{spectrum: german-low, sigma_d1: 1.0 mm, wavelengths: [1 m, 150 m], realisations: 24,"
        " seed: 7, statistic: quantile 0.95}"
    ).ttbi.irregularity
    assert irr.spectrum == "german-low"
    assert irr.sigma_d1 == pytest.approx(1e-3)
    assert irr.wavelengths == [1.0, 150.0]
    assert (irr.realisations, irr.seed, irr.statistic) == (24, 7, "quantile 0.95")


def test_spectrum_form_defaults():
    irr = case("{spectrum: fra-6}").ttbi.irregularity
    assert (irr.realisations, irr.seed, irr.statistic, irr.sigma_d1) == (1, 1, "max", None)


@pytest.mark.parametrize(
    ("irregularity", "key", "words"),
    [
        ("{spectrum: german-low, realisations: 0}", "realisations", "at least 1"),
        ("{spectrum: german-low, realisations: 1001}", "realisations", "1000"),
        ("{spectrum: german-lo}", "spectrum", "german-low"),
        ("{spectrum: fra-6, sigma_d1: -1 mm}", "sigma_d1", "greater than 0"),
        ("{spectrum: fra-6, sigma_d1: 1}", "sigma_d1", "unit"),
        ("{spectrum: fra-6, wavelengths: [150 m, 1 m]}", "wavelengths", "empty"),
        ("{spectrum: fra-6, wavelengths: [1 m]}", "wavelengths", "2"),
        ("{spectrum: fra-6, statistic: quantile 1.5}", "statistic", "0 < q < 1"),
        ("{spectrum: fra-6, statistic: median}", "statistic", "max, mean"),
        ("{spectrum: fra-6, seed: -1}", "seed", "at least 0"),
        ("{profile: p.csv, seed: 1}", "seed", "unknown key"),
    ],
)
def test_bad_values_are_located(irregularity: str, key: str, words: str):
    with pytest.raises(CaseError) as err:
        case(irregularity)
    text = str(err.value)
    assert f"c.yaml:{LINE}: ttbi.irregularity.{key}" in text, text
    assert words in text, text


def test_reference_without_bridge_is_a_flag():
    c = parse_case_text(
        BASE.replace("IRR", "none")
        .replace(
            "  vehicle_model: wheel\n", "  vehicle_model: wheel\n  reference_without_bridge: true\n"
        )
        .replace("track: {type: none}", "track: {type: ballastless}"),
        "c.yaml",
    )
    assert c.ttbi.reference_without_bridge is True
    assert case("none").ttbi.reference_without_bridge is False


def test_reference_without_bridge_needs_a_track():
    text = BASE.replace("IRR", "none").replace(
        "  vehicle_model: wheel\n", "  vehicle_model: wheel\n  reference_without_bridge: true\n"
    )
    line = text.splitlines().index("  reference_without_bridge: true") + 1
    with pytest.raises(CaseError, match=rf"c.yaml:{line}: ttbi.reference_without_bridge: .*track"):
        parse_case_text(text, "c.yaml")
