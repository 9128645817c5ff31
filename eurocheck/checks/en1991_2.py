"""EN 1991-2:2003 railway dynamics procedures (6.4.4 to 6.4.6, Annex C).

Every number comes from the rule set (``rules/en1991-2.yaml`` and its overlays); this module
implements the procedures: the determinant length, the dynamic factors, the Figure 6.9 decision,
the Figure 6.10 limits, the Annex C factors, damping, speeds and the HSLM selection.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from eurocheck.checks.common import KMH
from eurocheck.checks.context import CheckContext
from eurocheck.checks.ruleset import RuleSet

__all__ = [
    "Decision",
    "DynamicFactor",
    "SpanPhi",
    "additional_damping",
    "damping_ratio",
    "determinant_length",
    "dynamic_analysis_required",
    "dynamic_factor",
    "hslm_required",
    "n0_estimate",
    "n0_limits",
    "phi_2",
    "phi_3",
    "phi_double_prime",
    "phi_prime",
    "resonant_speeds",
    "speed_range",
]

R = "en1991-2."


def phi_2(L_phi: float, ruleset: RuleSet) -> float:
    """EN 1991-2 6.4.5.2(3), eq. (6.4): Φ2 for carefully maintained track.

    Parameters
    ----------
    L_phi
        Determinant length L_Φ [m].

    Returns
    -------
    float
        Φ2 [-], within its bounds.
    """
    return ruleset[R + "phi2"].formula(L_phi=L_phi)


def phi_3(L_phi: float, ruleset: RuleSet) -> float:
    """EN 1991-2 6.4.5.2(3), eq. (6.5): Φ3 for standard maintenance.

    Parameters
    ----------
    L_phi
        Determinant length L_Φ [m].

    Returns
    -------
    float
        Φ3 [-], within its bounds.
    """
    return ruleset[R + "phi3"].formula(L_phi=L_phi)


def determinant_length(
    spans_m: Sequence[float], continuous: bool, ruleset: RuleSet, override_m: float | None = None
) -> tuple[float, str]:
    """EN 1991-2 6.4.5.3, Table 6.2: the determinant length L_Φ of the main girders.

    Parameters
    ----------
    spans_m
        Span lengths [m].
    continuous
        True for a deck continuous over the spans.
    override_m
        A determinant length given by the user [m] (cases Table 6.2 has that are not encoded).

    Returns
    -------
    (float, str)
        L_Φ [m] and how it was determined.
    """
    if override_m is not None:
        return float(override_m), f"L_Φ = {override_m:g} m given in the case (Table 6.2)"
    spans = [float(s) for s in spans_m]
    if len(spans) == 1 or not continuous:
        how = "simply supported main girder: L_Φ = span (Table 6.2)"
        return max(spans), how if len(spans) == 1 else how + "; the largest span"
    table = ruleset[R + "determinant-length"].table
    n = len(spans)
    rows = sorted(table.rows, key=lambda r: r["n_spans"])
    k = next((r["k"] for r in rows if r["n_spans"] >= n), rows[-1]["k"])
    L_m = sum(spans) / n
    L_phi = max(k * L_m, max(spans))
    how = (
        f"continuous over n = {n} spans: L_Φ = k·L_m = {k:g} × {L_m:.3g} m = {k * L_m:.3g} m"
        f", not less than max L_i = {max(spans):g} m (Table 6.2)"
    )
    return L_phi, how


def reduced_phi(
    phi: float, cover_m: float | None, construction: str, ruleset: RuleSet
) -> tuple[float, str]:
    """EN 1991-2 6.4.5.2(2), eq. (6.6): Φ reduced for a cover h > 1.00 m.

    Parameters
    ----------
    phi
        Φ2 or Φ3 [-].
    cover_m
        Cover h including ballast to the top of the sleeper [m], or None.
    construction
        The deck construction (the reduction applies to the constructions the rule lists).

    Returns
    -------
    (float, str)
        The (possibly) reduced Φ and a sentence saying whether and why it was reduced.
    """
    rule = ruleset[R + "phi-reduction"]
    h_min = rule.param("h_min")
    allowed = list(rule.applies.get("construction", []))
    if cover_m is None or cover_m <= h_min:
        return phi, "no reduction for cover (h not above h_min)"
    if construction not in allowed:
        return phi, f"no reduction for cover: eq. (6.6) is applied to {', '.join(allowed)} only"
    red = rule.formula(Phi=phi, h=cover_m)
    return red, f"reduced for cover h = {cover_m:g} m, eq. (6.6): {phi:.3f} → {red:.3f}"


@dataclass(frozen=True)
class SpanPhi:
    """The dynamic factor of one span: L_Φ, Φ before and after the cover reduction."""

    span_m: float
    L_phi_m: float
    phi_unreduced: float
    phi: float


@dataclass(frozen=True)
class DynamicFactor:
    """EN 1991-2 6.4.5: the Φ2 or Φ3 used for the static load models (``results.json``
    ``dynamic_factor``; the JSON keys are the field names, in this order)."""

    symbol: str  #: "Φ2" (careful maintenance) or "Φ3"
    maintenance: str
    phi: float  #: the largest over the spans
    L_phi_m: float  #: L_Φ of the governing span
    L_phi_method: str  #: how L_Φ was determined (Table 6.2)
    reduction: str  #: the cover reduction applied, in words
    formula: str
    clause: str
    provenance: str
    per_span: tuple[SpanPhi, ...]


def dynamic_factor(context: CheckContext, ruleset: RuleSet) -> DynamicFactor:
    """EN 1991-2 6.4.5: the dynamic factor Φ2 or Φ3 used for the static load models.

    Returns
    -------
    DynamicFactor
        Φ of the governing span (the largest over the spans), with one :class:`SpanPhi` per span.
    """
    careful = context.track_maintenance == "careful"
    key = "phi2" if careful else "phi3"
    rule = ruleset[R + key]
    fn = phi_2 if careful else phi_3
    per_span = []
    if context.l_phi_m is not None or (context.continuous and len(context.spans_m) > 1):
        L_phi, how = determinant_length(
            context.spans_m, context.continuous, ruleset, context.l_phi_m
        )
        lengths = [L_phi] * len(context.spans_m)
    else:
        how = "simply supported main girders: L_Φ = span of each span (Table 6.2)"
        lengths = [float(s) for s in context.spans_m]
    reduction = ""
    for span, L_phi in zip(context.spans_m, lengths, strict=True):
        unreduced = fn(L_phi, ruleset)
        phi, reduction = reduced_phi(
            unreduced, context.cover_depth_m, context.construction, ruleset
        )
        per_span.append(SpanPhi(float(span), L_phi, unreduced, phi))
    governing = max(per_span, key=lambda d: d.phi)
    return DynamicFactor(
        symbol="Φ2" if careful else "Φ3",
        maintenance=context.track_maintenance,
        phi=governing.phi,
        L_phi_m=governing.L_phi_m,
        L_phi_method=how,
        reduction=reduction,
        formula=rule.formula.text,
        clause=f"EN 1991-2 {rule.clause}",
        provenance=rule.provenance,
        per_span=tuple(per_span),
    )


def n0_estimate(delta_0_m: float, ruleset: RuleSet) -> float:
    """EN 1991-2 6.4.4 NOTE 8, eq. (6.3): n0 of a simply supported bridge in bending.

    Parameters
    ----------
    delta_0_m
        Mid-span deflection under permanent actions [m].

    Returns
    -------
    float
        n0 [Hz].
    """
    return ruleset[R + "n0-estimate"].formula(delta_0=delta_0_m)


def n0_limits(L_m: float, ruleset: RuleSet) -> tuple[float, float] | None:
    """EN 1991-2 6.4.4, Figure 6.10: lower and upper limits of n0 [Hz] at length L.

    Parameters
    ----------
    L_m
        Span (simply supported) or L_Φ (other structures) [m].

    Returns
    -------
    (float, float) or None
        (lower, upper) [Hz]; None outside the range of the figure.
    """
    rule = ruleset[R + "n0-limits"]
    if not rule.param("L_min") <= L_m <= rule.param("L_max"):
        return None
    return rule.formulas["lower"](L=L_m), rule.formulas["upper"](L=L_m)


@dataclass
class Decision:
    """The Figure 6.9 answer with the branch taken."""

    required: bool
    outcome: str
    path: list[str] = field(default_factory=list)
    conservative: bool = False  # True when an uncertain or unknown branch was answered 'required'

    @property
    def reason(self) -> str:
        return "; ".join(self.path)


def _within_limits(spans: Iterable[float], n0: float, ruleset: RuleSet) -> tuple[str, str]:
    """Classify n0 against Figure 6.10 for every span: 'within' / 'above' / 'below' / 'outside'."""
    worst, text = "within", []
    order = {"within": 0, "below": 1, "outside": 2, "above": 3}
    for L in spans:
        lim = n0_limits(L, ruleset)
        if lim is None:
            state = "outside"
            text.append(f"L = {L:g} m is outside the range of Figure 6.10")
        else:
            lo, hi = lim
            state = "above" if n0 > hi else "below" if n0 < lo else "within"
            text.append(f"L = {L:g} m: {lo:.3g} Hz ≤ n0 ≤ {hi:.3g} Hz, n0 = {n0:.3g} Hz ({state})")
        if order[state] > order[worst]:
            worst = state
    return worst, "; ".join(text)


def dynamic_analysis_required(context: CheckContext, ruleset: RuleSet) -> Decision:
    """EN 1991-2 6.4.4, Figure 6.9: is a dynamic analysis required?

    The known branches are encoded; the uncertain wiring (V ≤ 200 km/h, simply supported, n0
    below the lower limit) and unknown inputs are answered 'required' and marked conservative.
    Annex F is not encoded (its tables are not public), so the V > 200 km/h path ends in
    'required' unless node E is switched on by an overlay.
    """
    rule = ruleset[R + "dynamic-analysis-required"]
    v_limit = rule.param("v_limit")
    V = context.max_line_speed_ms
    n0 = context.n0_or_first_mode_hz
    fig610_lengths = (
        list(context.spans_m)
        if context.simply_supported
        else [determinant_length(context.spans_m, True, ruleset, context.l_phi_m)[0]]
    )
    path = []
    vk, vl = V * KMH, v_limit * KMH
    if V <= v_limit:
        path.append(f"A: V = {vk:g} km/h ≤ {vl:g} km/h")
        if not context.simply_supported:
            path.append(
                "B: continuous bridge → no dynamic analysis, use Φ (6.4.3), provided the bridge "
                "meets the resistance and deformation limits of EN 1990 A2.4.4 and the "
                "coach-acceleration limit of a very good comfort level (A2.4.4.3) (note 5)"
            )
            return Decision(False, "no dynamic analysis required (Φ; provisos of note 5)", path)
        path.append("B: simply supported")
        if n0 is None:
            path.append("C: n0 unknown")
            return Decision(
                True, "dynamic analysis required (conservative: n0 unknown)", path, True
            )
        state, text = _within_limits(fig610_lengths, n0, ruleset)
        path.append(f"C: {text}")
        if state == "within":
            return Decision(
                False,
                "no dynamic analysis required: use Φ with a static analysis; no acceleration "
                "or resonance fatigue check (n0 within Figure 6.10)",
                path,
            )
        if state == "above":
            path.append("note 7: n0 above the upper limit of Figure 6.10")
            return Decision(True, "dynamic analysis required (n0 above the upper limit)", path)
        if state == "outside":
            return Decision(
                True,
                "dynamic analysis required (conservative: L outside the range of Figure 6.10)",
                path,
                True,
            )
        path.append(
            "the Figure 6.9 wiring of this branch is not confirmed (recalled, uncertain); "
            "answered conservatively"
        )
        return Decision(
            True,
            "dynamic analysis required (conservative: Figure 6.9 wiring not confirmed)",
            path,
            True,
        )
    path.append(f"A: V = {vk:g} km/h > {vl:g} km/h")
    simple = context.simple_structure
    if simple is None:
        simple = False
        path.append("D: 'simple structure' not stated in the case (treated as not simple)")
        conservative = True
    else:
        path.append(f"D: simple structure: {'yes' if simple else 'no'}")
        conservative = False
    if not simple or not context.simply_supported:
        if simple and not context.simply_supported:
            path.append("D: a continuous deck is not a simply supported simple structure")
        return Decision(True, "dynamic analysis required", path, conservative)
    if n0 is None:
        path.append("n0 unknown")
        return Decision(True, "dynamic analysis required (conservative: n0 unknown)", path, True)
    state, text = _within_limits(fig610_lengths, n0, ruleset)
    L = max(fig610_lengths)
    if rule.param("apply_long_span_branch"):
        if L >= rule.param("long_span") and state == "within":
            path.append(f"E: L = {L:g} m ≥ {rule.param('long_span'):g} m and {text}")
            return Decision(False, "no dynamic analysis required (node E, set by overlay)", path)
        path.append(f"E: not met ({text})")
    else:
        path.append("E: not applied (recalled, uncertain; an overlay may switch it on)")
    nT = context.torsional_frequency_hz
    ratio = rule.param("torsion_ratio")
    if nT is None:
        path.append("F: torsional frequency unknown")
        return Decision(True, "dynamic analysis required (conservative: n_T unknown)", path, True)
    if nT <= ratio * n0:
        path.append(f"F: n_T = {nT:.3g} Hz ≤ {ratio:g}·n0 = {ratio * n0:.3g} Hz")
        return Decision(True, "dynamic analysis required", path, conservative)
    path.append(f"F: n_T = {nT:.3g} Hz > {ratio:g}·n0 = {ratio * n0:.3g} Hz")
    path.append("G: Annex F (v/n0)lim tables are not encoded (values not public)")
    return Decision(
        True,
        "dynamic analysis required (Annex F not encoded: compute the deck acceleration and "
        "φ'dyn per 6.4.6)",
        path,
        True,
    )


def phi_prime(v_ms: float, L_phi_m: float, n0_hz: float, ruleset: RuleSet) -> tuple[float, float]:
    """EN 1991-2 Annex C, eq. (C.3), (C.4): K and φ′ of a real train on smooth track.

    Parameters
    ----------
    v_ms
        Speed v [m/s].
    L_phi_m
        Determinant length L_Φ [m].
    n0_hz
        First bending frequency n0 [Hz].

    Returns
    -------
    (float, float)
        K [-] and φ′ [-].
    """
    f = ruleset[R + "annex-c-phi-prime"].formulas
    K = f["K"](v=v_ms, L_phi=L_phi_m, n0=n0_hz)
    return K, f["phi_prime"](K=K)


def phi_double_prime(v_ms: float, L_phi_m: float, n0_hz: float, ruleset: RuleSet) -> float:
    """EN 1991-2 Annex C, eq. (C.5), (C.6): φ″, the track-irregularity component (≥ 0).

    Parameters
    ----------
    v_ms
        Speed v [m/s].
    L_phi_m
        Determinant length L_Φ [m].
    n0_hz
        First bending frequency n0 [Hz].
    """
    f = ruleset[R + "annex-c-phi-double-prime"].formulas
    alpha = f["alpha"](v=v_ms)
    return f["phi_double_prime"](alpha=alpha, L_phi=L_phi_m, n0=n0_hz)


def damping_ratio(construction: str, span_m: float, ruleset: RuleSet) -> float:
    """EN 1991-2 6.4.6.3.1(2), Table 6.6: lower limit of the damping ratio ζ.

    Parameters
    ----------
    construction
        Deck construction, a key of the rule's formulas (e.g. ``"steel"``).
    span_m
        Span L [m] (the largest span of a continuous deck).

    Returns
    -------
    float
        ζ as a fraction of critical damping (0.0175 for 1.75 %).
    """
    formulas = ruleset[R + "damping"].formulas
    if construction not in formulas:
        raise KeyError(
            f"Table 6.6 has no row for construction {construction!r}; rows: {sorted(formulas)}"
        )
    return formulas[construction](L=span_m)


def additional_damping(span_m: float, ruleset: RuleSet) -> float:
    """EN 1991-2 6.4.6.3.1(3), eq. (6.13): additional damping Δζ (0 for L ≥ L_max).

    Parameters
    ----------
    span_m
        Span L [m].

    Returns
    -------
    float
        Δζ as a fraction of critical damping.
    """
    rule = ruleset[R + "additional-damping"]
    if span_m >= rule.param("L_max"):
        return 0.0
    return rule.formula(L=span_m)


def speed_range(max_line_speed_ms: float, ruleset: RuleSet) -> tuple[float, float]:
    """EN 1991-2 6.4.6.2(1): the range of speeds of the dynamic analysis.

    The range runs from v_min up to the maximum design speed, design_speed_factor × V. Where the
    maximum design speed is below v_min (slow lines), the range starts at the maximum design
    speed itself (a choice of this tool: the clause's range would be empty).

    Parameters
    ----------
    max_line_speed_ms
        Maximum line speed at the site V [m/s].

    Returns
    -------
    (float, float)
        (v_min, v_max) [m/s].
    """
    rule = ruleset[R + "speed-range"]
    v_max = rule.param("design_speed_factor") * max_line_speed_ms
    return min(rule.param("v_min"), v_max), v_max


def resonant_speeds(
    n0_hz: float, spacing_m: float, v_range: tuple[float, float], ruleset: RuleSet
) -> list[float]:
    """EN 1991-2 6.4.6.2(2), eq. (6.9): resonant speeds v_i = n0·λ_i, λ_i = d/i, in the range.

    Parameters
    ----------
    n0_hz
        First bending frequency [Hz].
    spacing_m
        Regular spacing of axle groups d [m].
    v_range
        (v_min, v_max) [m/s].

    Returns
    -------
    list of float
        The resonant speeds within the range [m/s], descending.
    """
    i_max = int(ruleset.param(R + "resonant-speeds", "i_max"))
    lo, hi = v_range
    out = [n0_hz * spacing_m / i for i in range(1, i_max + 1)]
    return [v for v in out if lo <= v <= hi]


_HSLM_A = re.compile(r"hslm[-_ ]?a[-_ ]?(\d+)\b", re.IGNORECASE)
_HSLM_B = re.compile(r"hslm[-_ ]?b\b", re.IGNORECASE)


def hslm_required(context: CheckContext, ruleset: RuleSet) -> tuple[list[str], str]:
    """EN 1991-2 6.4.6.1.1, Table 6.4: which HSLM trains the dynamic analysis must include.

    Returns
    -------
    (list of str, str)
        The required train names (``"HSLM-A1"`` … ``"HSLM-A10"``, ``"HSLM-B"``; empty where HSLM
        does not apply) and the Table 6.4 case with its reason.
    """
    rule = ruleset[R + "hslm-selection"]
    if context.max_line_speed_ms <= rule.param("v_hslm"):
        return [], (
            f"V = {context.max_line_speed_ms * KMH:g} km/h ≤ {rule.param('v_hslm') * KMH:g} km/h:"
            " HSLM is for interoperable lines above that speed; use the real trains specified"
        )
    all_a = [f"HSLM-A{i}" for i in range(1, 11)]
    short = min(context.spans_m) < rule.param("L_split")
    split = f"{rule.param('L_split'):g} m"
    if context.simply_supported:
        if short:
            return ["HSLM-B"], f"simply supported, L < {split}: HSLM-B (Table 6.4)"
        return all_a, (
            f"simply supported, L ≥ {split}: the critical HSLM-A train of Annex E; Annex E is not "
            "encoded, so all ten HSLM-A trains are required (Table 6.4)"
        )
    if short:
        return [*all_a, "HSLM-B"], f"continuous, L < {split}: HSLM-A1..A10 and HSLM-B (Table 6.4)"
    return all_a, f"continuous, L ≥ {split}: HSLM-A1..A10 (Table 6.4)"


def hslm_names(trains: Iterable[str]) -> set[str]:
    """Canonical HSLM names (``HSLM-A3``, ``HSLM-B``) among the analysed train names."""
    out = set()
    for name in trains:
        m = _HSLM_A.search(str(name))
        if m:
            out.add(f"HSLM-A{int(m.group(1))}")
        elif _HSLM_B.search(str(name)):
            out.add("HSLM-B")
    return out
