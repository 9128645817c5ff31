"""HSLM-A universal trains against the published table (EN 1991-2 Table 6.3, Figure 6.12).

References
----------
* EN 1991-2:2003 Table 6.3 (Table 8.4 in EN 1991-2:2024): N, D, d, P of A1..A10; the axle
  count (2N + 14), first-to-last axle length and total load below follow from the layout.
* R. Karoumi, ``HSLMA.m`` (2003, "prEN 1991-2:2002 final draft p. 83"), repository
  Kawkabi1/HSR_Bridge_dynamic, MATLAB_FEM/HSLMA.m; A. Andersson, KTH BeamDyn, repository
  addeKTH/BeamDyn, ``trainloads.js`` (EN 1991-2:2024 Figure 8.12 / Table 8.4). Both give the
  same layout: power car axles 0, 3, 14, 17 m, 3.525 m to the end coach, N + 1 Jacobs bogies D
  apart.

The lengths are sums of a few decimal numbers, so they are compared to 1e-9 m (round-off only);
the axle counts and totals are exact.
"""

from __future__ import annotations

import numpy as np
import pytest

from eurocheck.trains import hslm_a

# Table 6.3 trains laid out as in HSLMA.m / BeamDyn: train, axles (2N+14), first->last axle [m],
# total [kN]
TABLE = [
    ("A1", 50, 397.525, 8500),
    ("A2", 48, 398.525, 9600),
    ("A3", 46, 397.525, 8280),
    ("A4", 44, 394.525, 8360),
    ("A5", 42, 389.525, 7140),
    ("A6", 40, 382.525, 7200),
    ("A7", 40, 397.525, 7600),
    ("A8", 38, 387.525, 7220),
    ("A9", 36, 375.525, 7560),
    ("A10", 36, 388.525, 7560),
]


@pytest.mark.parametrize(("name", "axles", "length_m", "total_kn"), TABLE)
def test_hslm_a_row(rules, name, axles, length_m, total_kn):
    """Axle count, first-to-last axle length and total load of one row of the table above."""
    (train,) = hslm_a(rules, [name])
    assert train.name == f"HSLM-{name}"
    assert train.n_axles == axles
    assert train.length_m == pytest.approx(length_m, abs=1e-9)
    assert train.total_load_n == pytest.approx(total_kn * 1e3, rel=1e-12)


def test_hslm_a_range_from_rule_params(rules):
    """EN 1991-2 states the universal trains are 375.5 to 398.5 m long and weigh 7140 to
    9600 kN (rule params ``train_length_range``, ``total_load_range``; BeamDyn's validation
    statement). Lengths are quoted to 0.1 m, so the length range is checked to 0.05 m."""
    rule = rules["en1991-2.hslm-a"]
    lengths = [t.length_m for t in hslm_a(rules)]
    totals = [t.total_load_n for t in hslm_a(rules)]
    lo, hi = rule.param("train_length_range")
    assert min(lengths) == pytest.approx(lo, abs=0.05)
    assert max(lengths) == pytest.approx(hi, abs=0.05)
    plo, phi = rule.param("total_load_range")
    assert min(totals) == pytest.approx(plo, rel=1e-12)
    assert max(totals) == pytest.approx(phi, rel=1e-12)


def test_hslm_a_geometry_a1(rules):
    """The first axles of HSLM-A1 as in Karoumi's HSLMA.m (d = 2 m, D = 18 m): power car 0, 3,
    14, 17 m; end coach bogie at 20.525 and 22.525 m; first Jacobs bogie centred at
    17 + 3.525/2 + 18 = 36.7625 m; the train is symmetric and its Jacobs bogies are D apart."""
    (t,) = hslm_a(rules, ["HSLM-A1"])
    x = t.axle_positions_m
    np.testing.assert_allclose(x[:8], [0, 3, 14, 17, 20.525, 22.525, 35.7625, 37.7625], atol=1e-12)
    assert t.is_symmetric
    centres = (x[6:-6:2] + x[7:-6:2]) / 2
    np.testing.assert_allclose(np.diff(centres), 18.0, atol=1e-9)
    assert centres.size == 18 + 1
    assert t.regular_spacings_m == (18.0,)
