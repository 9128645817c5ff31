"""Static load models (EN 1991-2 6.3.2 LM71, 6.3.3 SW/0, SW/2) and crawling trains on closed-form
influence lines, against hand calculations and independent brute-force placements.

The influence lines are those of Euler-Bernoulli beams in closed form (any structural-analysis
textbook, e.g. Hibbeler, *Structural Analysis*, ch. 6; Roark's *Formulas for Stress and Strain*,
Table 8.1, case 1e), sampled on a 0.05 m load grid. The load-model numbers are read from the rules
in the tests too, so an overlay cannot make the test and the code disagree silently.
"""

from __future__ import annotations

import numpy as np
import pytest

from eurocheck.trains import Train, hslm_b
from eurocheck.trains.static_models import (
    InfluenceArrays,
    lm71_effects,
    static_envelope,
    static_envelope_and_along_deck,
    train_static_envelope,
)

L = 20.0  # span [m]
EI = 1.0e10  # bending stiffness [N m^2]


def w_ss(a, x, span=L, ei=EI):
    """Deflection at x of a simply supported span under a unit load at a (downward positive):
    w = b x (L^2 - b^2 - x^2) / (6 L EI) for x <= a, b = L - a; mirrored for x > a."""
    a, x = np.broadcast_arrays(np.asarray(a, float), np.asarray(x, float))
    b = span - a
    left = b * x * (span**2 - b**2 - x**2) / (6 * span * ei)
    right = a * (span - x) * (span**2 - a**2 - (span - x) ** 2) / (6 * span * ei)
    out = np.where(x <= a, left, right)
    return np.where((a < 0) | (a > span), 0.0, out)


def m_ss(a, x, span=L):
    """Sagging moment at x of a simply supported span, unit load at a (triangle)."""
    a, x = np.broadcast_arrays(np.asarray(a, float), np.asarray(x, float))
    out = np.where(x <= a, x * (span - a) / span, a * (span - x) / span)
    return np.where((a < 0) | (a > span), 0.0, out)


def simply_supported(points, dx=0.05):
    x = np.linspace(0.0, L, round(L / dx) + 1)
    pts = np.asarray(points, float)
    a, p = x[:, None], pts[None, :]
    shear = np.where(a < p, -a / L, (L - a) / L)
    rot = np.column_stack(
        [x * (L - x) * (2 * L - x) / (6 * L * EI), x * (L - x) * (L + x) / (6 * L * EI)]
    )
    return InfluenceArrays(x, pts, w_ss(a, p), m_ss(a, p), shear, rot)


def lm71_numbers(rules):
    r = rules["en1991-2.lm71"]
    return (
        r.param("Q_vk"),
        round(r.param("axle_count")),
        r.param("axle_spacing"),
        r.param("q_vk"),
        r.param("q_gap"),
    )


def test_lm71_midspan_moment_by_hand(rules):
    """LM71 on a simply supported span L = 20 m: largest mid-span moment.

    Hand calculation (moment influence line at mid-span: a triangle of height L/4 = 5 m, area
    L^2/8 = 50 m^2; Q = 250 kN at 1.6 m, q = 80 kN/m from 0.8 m beyond the outer axles):

    * With two axles on each side of mid-span (or one on it) the axle term is constant:
      Q (3.8 + 4.6 + 4.6 + 3.8) = Q (4.2 + 5.0 + 4.2 + 3.4) = 250 x 16.8 = 4200 kN m.
    * Axles symmetric about mid-span (7.6, 9.2, 10.8, 12.4 m): the UDL is off [6.8, 13.2], where
      the triangle holds 2 (10^2 - 6.8^2)/4 = 26.88 m^2; UDL term 80 (50 - 26.88) = 1849.6 kN m;
      total 6049.6 kN m.
    * One axle at mid-span (8.4, 10.0, 11.6, 13.2 m): the UDL is off [7.6, 14.0], holding
      (10^2 - 7.6^2)/4 + 16 = 26.56 m^2; UDL term 80 x 23.44 = 1875.2 kN m; total 6075.2 kN m.
      Moving the group further loses 250 kN m/m on the axles and gains only 64 kN m/m of UDL,
      so this is the maximum: M = 6075.2 kN m.

    The influence line is exactly piecewise linear on the grid (its kink at 10 m is a grid
    point), and the placement is exact for such lines, so only round-off remains: rel 1e-9.
    """
    Q, n, a, q, gap = lm71_numbers(rules)
    assert (Q, n, a, q, gap) == pytest.approx((250e3, 4, 1.6, 80e3, 0.8))  # the hand numbers
    fx = lm71_effects(simply_supported([10.0]), rules)
    assert fx.moment_max_nm == pytest.approx(6075.2e3, rel=1e-9)
    assert fx.moment_min_nm == pytest.approx(0.0, abs=1e-6)
    assert fx.load_model == "LM71"


def test_lm71_deflection_vs_brute_force(rules):
    """LM71 on L = 20 m: largest deflection vs an independent brute force.

    Reference: for every first-axle position s (0.01 m steps) and every point x (0.05 m
    steps near mid-span), sum Q w(a_k, x) with the closed-form point-load deflection
    w = P b x (L^2 - b^2 - x^2)/(6 L EI), plus q times the integral of w(a, x) over the loaded
    length a < s - 0.8 and a > s + 5.6 (trapezoid rule, 0.002 m); the whole span is
    unfavourable for a deflection, so the UDL covers everything outside the axle zone. As a
    bound check, the full-span UDL alone gives 5 q L^4 / (384 EI).

    Tolerance 2e-4 relative: the code interpolates the cubic influence line linearly between
    0.05 m grid points (error ~ dx^2/8 |w''| / w ~ 1e-5), the brute force samples s every
    0.01 m (an error quadratic in the step at a smooth maximum, ~1e-6).
    """
    Q, n, a, q, gap = lm71_numbers(rules)
    xs = np.arange(9.0, 11.0 + 1e-9, 0.05)
    fx = static_envelope(simply_supported(np.linspace(0, L, 401)), "LM71", rules, [L])
    aa = np.linspace(0.0, L, 10001)
    W = w_ss(aa[:, None], xs[None, :])  # (n_a, n_x)
    cum = np.concatenate(
        [np.zeros((1, xs.size)), np.cumsum(0.5 * (W[1:] + W[:-1]) * np.diff(aa)[:, None], axis=0)]
    )
    best = 0.0
    for s in np.arange(4.0, 12.0, 0.01):
        axles = s + a * np.arange(n)
        point = Q * w_ss(axles[:, None], xs[None, :]).sum(axis=0)
        lo = np.array([np.interp(s - gap, aa, c) for c in cum.T])
        hi = np.array([np.interp(s + (n - 1) * a + gap, aa, c) for c in cum.T])
        udl = q * (lo + cum[-1] - hi)
        best = max(best, float((point + udl).max()))
    assert fx.deflection_max_m[0] == pytest.approx(best, rel=2e-4)
    assert fx.deflection_location_m[0] == pytest.approx(10.0, abs=0.5)
    udl_only = 5 * q * L**4 / (384 * EI)
    assert udl_only < fx.deflection_max_m[0] < udl_only + Q * n * L**3 / (48 * EI)


def test_lm71_absolute_moment_vs_brute_force(rules):
    """The largest moment anywhere (not only at mid-span) vs a brute force over points (0.05 m)
    and positions (0.01 m), with the triangle influence line integrated in closed form.
    It must exceed the mid-span value 6075.2 kN m (the peak sits under an axle off mid-span).
    Tolerance 1e-5: the brute force misses the optimum by at most one 0.01 m step on a line
    of slope ~ 250 kN m/m (~ 2.5 kN m ~ 4e-4 absolute, far less at the kinks it hits exactly)."""
    Q, n, a, q, gap = lm71_numbers(rules)
    xs = np.arange(5.0, 15.0 + 1e-9, 0.05)
    fx = static_envelope(simply_supported(xs), "LM71", rules, [L])

    def tri_integral(lo, hi, x):  # integral of the moment IL at x from lo to hi (within [0, L])
        def F(t):  # antiderivative of m_ss(t, x) in t
            t = np.clip(t, 0.0, L)
            left = np.minimum(t, x)
            right = np.maximum(t, x)
            return (L - x) / L * left**2 / 2 + x / L * (
                (L * right - right**2 / 2) - (L * x - x**2 / 2)
            )

        return F(hi) - F(lo)

    best = 0.0
    for s in np.arange(0.0, 16.0, 0.01):
        axles = s + a * np.arange(n)
        point = Q * m_ss(axles[:, None], xs[None, :]).sum(axis=0)
        udl = q * (tri_integral(0.0, s - gap, xs) + tri_integral(s + (n - 1) * a + gap, L, xs))
        best = max(best, float((point + udl).max()))
    assert fx.moment_max_nm > 6075.2e3
    assert fx.moment_max_nm == pytest.approx(best, rel=1e-5)


def test_sw2_full_span_closed_form(rules):
    """SW/2 (a = 25 m > L) on L = 20 m loads the whole span: M = q L^2/8, V = q L/2,
    w = 5 q L^4/(384 EI), end rotation q L^3/(24 EI) (Roark Table 8.1). Moment and shear
    influence lines are linear, so those are exact (1e-9); deflection and rotation influence
    lines are cubic, linearly interpolated on 0.05 m: 1e-4."""
    r = rules["en1991-2.sw2"]
    q = r.param("q_vk")
    assert r.param("a") > L
    fx = static_envelope(simply_supported(np.linspace(0, L, 81)), "SW/2", rules, [L])
    assert fx.moment_max_nm == pytest.approx(q * L**2 / 8, rel=1e-9)
    assert fx.shear_max_n == pytest.approx(q * L / 2, rel=1e-9)
    assert fx.deflection_max_m[0] == pytest.approx(5 * q * L**4 / (384 * EI), rel=1e-4)
    assert fx.end_rotation_max_rad == pytest.approx(q * L**3 / (24 * EI), rel=1e-4)


# --- two-span continuous beam --------------------------------------------------------------

L1 = L2 = 30.0


def mb_influence(a):
    """Moment at the middle support B of a two-span beam (EI constant, spans L1, L2), unit load
    at a from A. Three-moment (Clapeyron) equation with M_A = M_C = 0:
    2 M_B (L1 + L2) = -[P a (L1^2 - a^2)/L1 (span 1) + P b (L2^2 - b^2)/L2 (span 2, b from C)]."""
    a = np.asarray(a, float)
    b = L1 + L2 - a
    t1 = a * (L1**2 - a**2) / L1
    t2 = b * (L2**2 - b**2) / L2
    out = np.where(a <= L1, t1, t2)
    out = np.where((a < 0) | (a > L1 + L2), 0.0, out)
    return -out / (2 * (L1 + L2))


def mb_udl(lo, hi):
    """M_B of a unit UDL on [lo, hi]: the three-moment load terms integrated in closed form,
    int a (L^2 - a^2)/L da = (L^2 a^2/2 - a^4/4)/L."""

    def F(t, span):
        t = np.clip(t, 0.0, span)
        return (span**2 * t**2 / 2 - t**4 / 4) / span

    s1 = F(np.minimum(hi, L1), L1) - F(np.minimum(lo, L1), L1)
    # span 2 in the coordinate b measured from C
    b_hi, b_lo = L1 + L2 - np.maximum(lo, L1), L1 + L2 - np.maximum(hi, L1)
    s2 = F(b_hi, L2) - F(b_lo, L2)
    return -(s1 + s2) / (2 * (L1 + L2))


def test_sw2_two_span_hogging_three_moment(rules):
    """SW/2 on a two-span continuous beam (2 x 30 m): largest hogging moment at the middle
    support vs the three-moment equation with the UDL load terms in closed form, maximised by a
    brute-force scan of the block position (0.005 m steps).

    The optimum found by the scan: blocks on [1.5, 26.5] and [33.5, 58.5] m, the gap centred
    on B, M_B = -15976.0 kN m.

    Tolerance 1e-5 relative: the influence line of M_B is a cubic that the code interpolates
    linearly on a 0.05 m grid (the loaded areas are then trapezoid sums, relative error
    ~ dx^2/12 |g''|/|g| ~ 2e-6, as observed); the scan, at a smooth optimum, errs by O(step^2).
    """
    r = rules["en1991-2.sw2"]
    q, a, c = r.param("q_vk"), r.param("a"), r.param("c")
    x = np.linspace(0.0, L1 + L2, 1201)
    g = mb_influence(x)[:, None]
    il = InfluenceArrays(
        x, np.array([L1]), np.zeros_like(g), g, np.zeros_like(g), np.zeros((x.size, 2))
    )
    fx = static_envelope(il, "SW/2", rules, [L1, L2])
    s = np.arange(-(2 * a + c), L1 + L2, 0.005)
    mb = q * (mb_udl(s, s + a) + mb_udl(s + a + c, s + 2 * a + c))
    ref = float(mb.min())
    assert ref < 0
    assert fx.moment_min_nm == pytest.approx(ref, rel=1e-5)
    assert fx.moment_max_nm == pytest.approx(0.0, abs=1e-6)  # the M_B line has one sign


def test_alpha_applies_to_lm71_and_sw0_only(rules):
    """EN 1991-2 6.3.2(3)P: alpha multiplies LM71 and SW/0, not SW/2 (rule
    en1991-2.classification-factor). The effects are linear in the loads: exact to 1e-12."""
    il = simply_supported(np.linspace(0, L, 41))
    for model in ("LM71", "SW/0"):
        one = static_envelope(il, model, rules, [L])
        scaled = static_envelope(il, model, rules, [L], alpha=1.33)
        assert scaled.moment_max_nm == pytest.approx(1.33 * one.moment_max_nm, rel=1e-12)
    one = static_envelope(il, "SW/2", rules, [L])
    scaled = static_envelope(il, "SW/2", rules, [L], alpha=1.33)
    if "en1991-2.classification-factor" in rules:
        assert scaled.moment_max_nm == pytest.approx(one.moment_max_nm, rel=1e-12)
        assert "not applied" in scaled.notes
    with pytest.raises(ValueError, match="LM71, SW/0 or SW/2"):
        static_envelope(il, "LM72", rules, [L])


def test_train_two_axles_by_hand():
    """Two axles P = 100 kN, 4 m apart, crawling over L = 20 m: the mid-span moment is largest
    with one axle at mid-span, M = P L/4 + P (L/2 - 4)/2 = 500 + 300 = 800 kN m (influence line
    triangle). Exact (piecewise-linear line, breakpoints on the grid): 1e-9. The deflection
    under two loads at mid-span and 4 m off (Roark) is checked to 1e-4 (cubic interpolated)."""
    t = Train("two", np.array([0.0, 4.0]), np.array([100e3, 100e3]))
    fx = train_static_envelope(simply_supported([10.0]), t, [L])
    assert fx.moment_max_nm == pytest.approx(800e3, rel=1e-9)
    x = np.linspace(8.0, 12.0, 4001)
    w = 100e3 * (w_ss(x, 10.0) + w_ss(x - 4.0, 10.0))
    assert fx.deflection_max_m[0] == pytest.approx(w.max(), rel=1e-4)


def test_train_hslm_b_shear_by_hand(rules):
    """HSLM-B (N = 10, d = 3 m) on L = 20 m: the largest end shear has the first axle at the
    support and the following axles at 3, 6, ..., 18 m: V = P sum (L - 3k)/L, k = 0..6
    = P (7 - 63/20) = 3.85 P (triangle influence line of the reaction; exact: 1e-9)."""
    t = hslm_b(rules, 10, 3.0)
    p = rules.param("en1991-2.hslm-b", "P")
    fx = train_static_envelope(simply_supported([0.0, 10.0]), t, [L])
    assert fx.shear_max_n == pytest.approx(3.85 * p, rel=1e-9)


def test_with_fe_influence_lines(rules):
    """The same two hand/three-moment results from the FE influence lines of
    ``eurocheck.structure`` (exact for Euler-Bernoulli beams): LM71 mid-span moment on 20 m,
    6075.2 kN m (derived above), and SW/2 hogging on 2 x 30 m, -15976.0 kN m (three-moment
    scan above). Both are exact up to the linear interpolation of the influence lines between
    0.05 m load positions: 1e-6 for the linear moment line, 1e-5 for the cubic M_B line."""
    from eurocheck import structure

    pin = structure.Support.pinned
    beam = structure.build_beam([L], [EI], [1.0e4], [pin(), pin()])
    il = structure.influence_lines(beam, np.linspace(0.0, L, 401), np.array([10.0]))
    assert static_envelope(il, "LM71", rules, [L]).moment_max_nm == pytest.approx(
        6075.2e3, rel=1e-6
    )
    beam = structure.build_beam([L1, L2], [EI], [1.0e4], [pin(), pin(), pin()])
    x = np.linspace(0.0, L1 + L2, 1201)
    il = structure.influence_lines(beam, x, np.array([L1]))
    r = rules["en1991-2.sw2"]
    q, a, c = r.param("q_vk"), r.param("a"), r.param("c")
    s = np.arange(-(2 * a + c), L1 + L2, 0.005)
    ref = float((q * (mb_udl(s, s + a) + mb_udl(s + a + c, s + 2 * a + c))).min())
    fx = static_envelope(il, "SW/2", rules, [L1, L2])
    assert fx.moment_min_nm == pytest.approx(ref, rel=1e-5)


@pytest.mark.parametrize("model", ["LM71", "SW/2"])
def test_along_deck_is_each_point_on_its_own(rules, model):
    """The envelope along the deck (one load placement for every point) equals, bit for bit,
    :func:`static_envelope` of each point's influence lines alone (the report's LM71 envelope
    was computed point by point before), on the two-span FE beam with supports among the
    points (jumps of the shear there); the envelope that comes with it is
    :func:`static_envelope`'s of all points."""
    import dataclasses

    from eurocheck import structure

    pin = structure.Support.pinned
    beam = structure.build_beam([L1, L2], [EI], [1.0e4], [pin(), pin(), pin()])
    pts = np.linspace(0.0, L1 + L2, 25)
    il = structure.influence_lines(beam, np.linspace(0.0, L1 + L2, 601), pts)
    whole, along = static_envelope_and_along_deck(il, model, rules, [L1, L2])
    assert whole == static_envelope(il, model, rules, [L1, L2])
    for p in range(pts.size):
        one = dataclasses.replace(
            il,
            points_m=pts[[p]],
            **{k: getattr(il, k)[:, [p]] for k in ("deflection", "moment", "moment_left")},
            **{k: getattr(il, k)[:, [p]] for k in ("shear", "shear_left")},
        )
        s = static_envelope(one, model, rules, [L1 + L2])
        assert along["deflection_max_m"][p] == s.deflection_max_m[0]
        assert along["moment_max_nm"][p] == s.moment_max_nm
        assert along["moment_min_nm"][p] == s.moment_min_nm
        assert along["shear_max_n"][p] == s.shear_max_n
