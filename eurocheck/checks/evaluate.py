"""Turn solver responses into findings: every criterion of the rule set in effect.

``evaluate_checks(context, responses, ruleset)`` returns one :class:`Finding` per check. Ids:

* a finding's id is the id of the rule it checks (``en1990-a2.vertical-deflection``);
* a check made once per model carries the model in brackets
  (``en1990-a2.deck-acceleration[moving-force]``), and the governing case names the model too;
* the eq. (6.15) comparison carries the load effect instead
  (``en1991-2.design-load-effect[deflection]``, ``[moment]``).

Statuses: ``pass``/``fail`` where a value was compared with a limit; ``info`` for facts the
report states (Φ used, the Figure 6.9 answer, the eq. 6.15 route that governs);
``not-applicable`` where the criterion does not concern this model (wheel unloading for the
moving-force model); ``not-assessed`` with the reason where it concerns the bridge but the
input is missing. ``Finding.required`` is False for checks outside the scope of a 2D model and
for informative ones, so that they do not make the verdict 'incomplete'.

Units: values and limits are in the finding's ``unit``: SI, except speeds (km/h) and damping
ratios (%).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd

from eurocheck.checks import en1990_a2, en1991_2, running_safety, track_quality
from eurocheck.checks.common import KMH, as_float, compare, governing_of, has_column, make_finding
from eurocheck.checks.context import CheckContext
from eurocheck.checks.en1990_a2 import frequency_cutoff
from eurocheck.checks.en1991_2 import (
    DynamicFactor,
    additional_damping,
    damping_ratio,
    dynamic_factor,
    speed_range,
)
from eurocheck.checks.finding import Finding, Governing
from eurocheck.checks.ruleset import RuleError, RuleSet
from eurocheck.response import Response

__all__ = [
    "CheckContext",
    "additional_damping",
    "damping_ratio",
    "dynamic_factor",
    "evaluate_checks",
    "frequency_cutoff",
    "speed_range",
    "verdict",
]

MF_MODELS = ("moving-force", "moving-force+additional-damping")


def _n0(context: CheckContext, responses: Sequence[Response]) -> float | None:
    if context.n0_or_first_mode_hz is not None:
        return context.n0_or_first_mode_hz
    for r in responses:
        if len(r.modes.frequencies_hz):
            return float(np.min(r.modes.frequencies_hz))
    return None


def alpha_factor(context: CheckContext, load_model: str, ruleset: RuleSet) -> float:
    """EN 1991-2 6.3.2(3)P: α for ``load_model`` (1.0 for the models α does not multiply)."""
    rule = ruleset.get("en1991-2.classification-factor")
    models = rule.applies.get("load_models") if rule is not None else None
    if models is None or load_model in models:
        return context.alpha
    return 1.0


# --- EN 1991-2 ---------------------------------------------------------------------------------


def check_dynamic_analysis_required(context: CheckContext, ruleset: RuleSet) -> Finding:
    """EN 1991-2 6.4.4, Figure 6.9: the decision, with the branch that led to it."""
    rule = ruleset["en1991-2.dynamic-analysis-required"]
    d = en1991_2.dynamic_analysis_required(context, ruleset)
    reason = d.reason
    if d.conservative:
        reason += (
            ". Answered conservatively: a branch of Figure 6.9 is uncertain (recalled wiring) "
            "or an input is unknown"
        )
    reason += (
        ". Note 3: a dynamic analysis is also required where the frequent operating speed of a "
        "real train equals a resonant speed (not known to the tool)"
    )
    return make_finding(
        rule,
        "info",
        value=d.outcome,
        reason=reason,
        required=False,
        details={"required": d.required, "path": d.path, "conservative": d.conservative},
    )


def check_n0_limits(
    context: CheckContext, responses: Sequence[Response], ruleset: RuleSet
) -> Finding:
    """EN 1991-2 6.4.4, Figure 6.10: n0 against its limits (informative, feeds Figure 6.9)."""
    rule = ruleset["en1991-2.n0-limits"]
    n0 = _n0(context, responses)
    if context.simply_supported:
        L, what = context.span_max_m, "span"
    else:
        L, what = (
            en1991_2.determinant_length(context.spans_m, True, ruleset, context.l_phi_m)[0],
            "L_Φ",
        )
    lim = en1991_2.n0_limits(L, ruleset)
    formula = f"upper: {rule.formulas['upper'].text}; lower: {rule.formulas['lower'].text}"
    if n0 is None:
        return make_finding(
            rule, "not-assessed", reason="n0 unknown", required=False, formula=formula
        )
    if lim is None:
        return make_finding(
            rule,
            "not-applicable",
            value=n0,
            unit="Hz",
            reason=f"{what} = {L:g} m is outside the range of Figure 6.10",
            required=False,
        )
    lo, hi = lim
    state = (
        "above the upper limit"
        if n0 > hi
        else "below the lower limit"
        if n0 < lo
        else "within the limits"
    )
    return make_finding(
        rule,
        "info",
        value=n0,
        limit=f"{lo:.4g} – {hi:.4g}",
        unit="Hz",
        reason=f"n0 = {n0:.4g} Hz at {what} = {L:g} m is {state} of Figure 6.10",
        formula=formula,
        required=False,
        details={"L_m": L, "lower_hz": lo, "upper_hz": hi, "n0_hz": n0},
    )


def check_dynamic_factor(context: CheckContext, ruleset: RuleSet) -> Finding:
    """EN 1991-2 6.4.5: the Φ2 / Φ3 used for the static load models, with L_Φ."""
    df = dynamic_factor(context, ruleset)
    rule = ruleset["en1991-2.phi2" if df.maintenance == "careful" else "en1991-2.phi3"]
    return make_finding(
        rule,
        "info",
        value=df.phi,
        unit="",
        formula=df.formula,
        reason=f"{df.symbol} at L_Φ = {df.L_phi_m:.4g} m: {df.L_phi_method}; {df.reduction}",
        required=False,
        details=dataclasses.asdict(df),
    )


def check_annex_c(
    context: CheckContext, responses: Sequence[Response], ruleset: RuleSet
) -> Finding:
    """EN 1991-2 Annex C: φ′, φ″ and 1 + φ at the maximum line speed (real trains)."""
    rule = ruleset["en1991-2.annex-c-dynamic-factor"]
    n0 = _n0(context, responses)
    df = dynamic_factor(context, ruleset)
    if n0 is None:
        return make_finding(rule, "not-assessed", reason="n0 unknown", required=False)
    v = context.max_line_speed_ms
    L_phi = df.L_phi_m
    K, p1 = en1991_2.phi_prime(v, L_phi, n0, ruleset)
    p2 = en1991_2.phi_double_prime(v, L_phi, n0, ruleset)
    form = rule.formulas[context.track_maintenance]
    value = form(phi_prime=p1, phi_double_prime=p2)
    return make_finding(
        rule,
        "info",
        value=value,
        formula=form.text,
        reason=(
            f"at V = {v * KMH:g} km/h, L_Φ = {L_phi:.4g} m, n0 = {n0:.4g} Hz: K = {K:.4g}, "
            f"φ′ = {p1:.4g}, φ″ = {p2:.4g} ({context.track_maintenance} maintenance); Annex C "
            "is for real trains at V ≤ 200 km/h with n0 within Figure 6.10 (recalled, uncertain)"
        ),
        required=False,
        details={"K": K, "phi_prime": p1, "phi_double_prime": p2, "L_phi_m": L_phi, "n0_hz": n0},
    )


def check_damping(context: CheckContext, response: Response, ruleset: RuleSet) -> Finding:
    """EN 1991-2 6.4.6.3.1, Table 6.6: the structural damping used is not above the table."""
    rule = ruleset["en1991-2.damping"]
    L = context.span_max_m
    limit = damping_ratio(context.construction, L, ruleset)
    zeta = as_float(response.damping.get("zeta"))
    formula = rule.formulas[context.construction].text
    base = f"Table 6.6, {context.construction}, L = {L:g} m (the largest span): ζ = {limit * 100:.4g} %"
    if zeta is None:
        return make_finding(
            rule,
            "not-assessed",
            response.model,
            limit=limit * 100,
            unit="%",
            reason=f"the response does not report the damping used; {base}",
            formula=formula,
        )
    status = "pass" if zeta <= limit * (1 + 1e-9) else "fail"
    reason = f"{base}; the {response.model} run used ζ = {zeta * 100:.4g} % (source: {response.damping.get('source', context.damping_source) or 'not stated'})"
    if status == "fail":
        reason += (
            "; Table 6.6 gives lower-bound values for design: a higher ζ needs justification "
            "(6.4.6.3.1) — record a justified value in an overlay"
        )
    return make_finding(
        rule,
        status,
        response.model,
        value=zeta * 100,
        limit=limit * 100,
        unit="%",
        utilisation=zeta / limit,
        reason=reason,
        formula=formula,
        governing=Governing(model=response.model),
    )


def check_additional_damping(
    context: CheckContext, response: Response, ruleset: RuleSet
) -> Finding | None:
    """EN 1991-2 6.4.6.3.1(3), eq. (6.13): Δζ only with moving forces and L < L_max.

    For several spans the largest Δζ allowed is the smallest Δζ(L_i) over the spans (0 where a
    span reaches L_max), the conservative reading the pipeline also uses. Returns None for a
    model that used no Δζ and is not the Δζ model.
    """
    rule = ruleset["en1991-2.additional-damping"]
    dz = as_float(response.damping.get("delta_zeta")) or 0.0
    L_max = rule.param("L_max")
    gov = Governing(model=response.model)
    pct = dict(unit="%", governing=gov)
    if response.model not in rule.applies.get("models", MF_MODELS):
        if dz <= 0:
            return None
        return make_finding(
            rule, "fail", response.model, value=dz * 100, limit=0.0, **pct,
            reason="Δζ is for moving-force models only; it must not be added to a "
            "vehicle–bridge interaction model (the interaction is modelled)",
        )  # fmt: skip
    if dz == 0 and response.model == "moving-force":
        return None
    per_span = {L: additional_damping(L, ruleset) for L in context.spans_m}
    allowed = min(per_span.values())
    spans = ", ".join(f"Δζ({L:g} m) = {v * 100:.3g} %" for L, v in per_span.items())
    long = [L for L in context.spans_m if L >= L_max]
    if long and dz == 0:
        return make_finding(
            rule, "not-applicable", response.model, governing=gov,
            reason=f"Δζ (eq. 6.13) applies to L < {L_max:g} m only; span(s) of "
            f"{', '.join(f'{L:g}' for L in long)} m, so the {response.model} run used none",
        )  # fmt: skip
    status = "fail" if dz > allowed * (1 + 1e-6) + 1e-12 else "pass"
    reason = (
        f"eq. (6.13): {spans}; largest allowed {allowed * 100:.3g} %; the run used {dz * 100:.3g} %"
    )
    if long:
        reason += f"; Δζ applies to L < {L_max:g} m only"
    return make_finding(
        rule, status, response.model, value=dz * 100, limit=allowed * 100, **pct,
        utilisation=dz / allowed if allowed else (math.inf if dz > 0 else 0.0),
        formula=rule.formula.text, reason=reason,
    )  # fmt: skip


def _speeds_kmh(response: Response) -> np.ndarray:
    speeds = response.info.get("speeds_kmh")
    if speeds is None and "speed_kmh" in response.envelopes.columns:
        speeds = response.envelopes["speed_kmh"].dropna().unique()
    return np.sort(np.asarray(speeds if speeds is not None else [], dtype=float))


def check_speed_range(context: CheckContext, response: Response, ruleset: RuleSet) -> Finding:
    """EN 1991-2 6.4.6.2: the speeds analysed cover v_min to 1.2 × the line speed."""
    rule = ruleset["en1991-2.speed-range"]
    v_lo, v_hi = speed_range(context.max_line_speed_ms, ruleset)
    lo_k, hi_k = v_lo * KMH, v_hi * KMH
    speeds = _speeds_kmh(response)
    gov = Governing(model=response.model)
    if speeds.size == 0:
        return make_finding(
            rule,
            "not-assessed",
            response.model,
            governing=gov,
            reason="the response lists no speeds",
        )
    tol = 1e-6
    factor = rule.param("design_speed_factor")
    # (value, limit, message) of each bound the speeds miss; the first one is shown as the
    # finding's value against its limit, so the numbers printed are those of a failing bound
    misses: list[tuple[float, float, str]] = []
    if speeds[0] > lo_k + tol:
        misses.append(
            (
                float(speeds[0]),
                lo_k,
                f"the lowest speed {speeds[0]:g} km/h is above v_min = {lo_k:g} km/h",
            )
        )
    if speeds[-1] < hi_k - tol:
        misses.append(
            (
                float(speeds[-1]),
                hi_k,
                f"the highest speed {speeds[-1]:g} km/h is below {factor:g} × V = {hi_k:g} km/h",
            )
        )
    details: dict[str, Any] = {
        "speeds_min_kmh": float(speeds[0]),
        "speeds_max_kmh": float(speeds[-1]),
        "v_min_kmh": lo_k,
        "v_max_kmh": hi_k,
    }
    if speeds.size > 1:
        details["largest_step_kmh"] = float(np.max(np.diff(speeds)))
    details["resonant_speeds"] = _resonant(context, response, (v_lo, v_hi), speeds, ruleset)
    if misses:
        value, limit, _ = misses[0]
        reason = "; ".join(m for _, _, m in misses)
    else:
        value, limit = float(speeds[-1]), hi_k
        reason = (
            f"speeds {speeds[0]:g}–{speeds[-1]:g} km/h cover {lo_k:g}–{hi_k:g} km/h "
            "(the speed step is not fixed by the CEN text)"
        )
    return make_finding(
        rule,
        "fail" if misses else "pass",
        response.model,
        value=value,
        limit=limit,
        unit="km/h",
        reason=reason,
        governing=gov,
        details=details,
    )


def _resonant(context, response, v_range, speeds_kmh, ruleset) -> list[dict[str, Any]]:
    """Resonant speeds of the HSLM-A coach lengths (eq. 6.9) and the nearest speed analysed."""
    n0 = _n0(context, [response])
    if n0 is None:
        return []
    out = []
    for row in ruleset["en1991-2.hslm-a"].table.rows:
        for v in en1991_2.resonant_speeds(n0, row["D"], v_range, ruleset):
            near = float(speeds_kmh[np.argmin(np.abs(speeds_kmh - v * KMH))])
            out.append({"train": f"HSLM-{row['train']}", "v_kmh": v * KMH, "nearest_kmh": near})
    return out


def check_hslm_selection(
    context: CheckContext, responses: Sequence[Response], ruleset: RuleSet
) -> Finding:
    """EN 1991-2 6.4.6.1.1, Table 6.4: the analysis includes the HSLM trains required."""
    rule = ruleset["en1991-2.hslm-selection"]
    required, why = en1991_2.hslm_required(context, ruleset)
    if not required:
        return make_finding(rule, "info", value="HSLM not required", reason=why, required=False)
    analysed: set[str] = set()
    for r in responses:
        if "train" in r.envelopes.columns:
            analysed |= en1991_2.hslm_names(r.envelopes["train"].dropna())
    missing = [t for t in required if t not in analysed]
    if not responses:
        return make_finding(rule, "not-assessed", reason=f"no dynamic analysis was run; {why}")
    if missing:
        return make_finding(
            rule,
            "not-assessed",
            value=float(len(required) - len(missing)),
            limit=float(len(required)),
            unit="trains",
            reason=f"{why}; not analysed: {', '.join(missing)}",
            details={"missing": missing},
        )
    return make_finding(
        rule,
        "pass",
        value=float(len(required)),
        limit=float(len(required)),
        unit="trains",
        reason=why,
        details={"required": required},
    )


def _formula_rows(rule: Any, **columns: np.ndarray) -> np.ndarray:
    """A rule's formula over whole columns at once; a formula that cannot take arrays (an
    overlay's conditional expression) is evaluated element by element."""
    try:
        out = np.asarray(rule.formula(**columns), dtype=float)
        if out.shape == next(iter(columns.values())).shape:
            return out
    except (ValueError, TypeError):  # FormulaError is a ValueError
        pass
    return np.frompyfunc(
        lambda *a: rule.formula(**dict(zip(columns, a, strict=True))), len(columns), 1
    )(*columns.values()).astype(float)


def check_design_load_effect(
    context: CheckContext, responses: Sequence[Response], ruleset: RuleSet, effect: str
) -> Finding:
    """EN 1991-2 6.4.6.5(3), eq. (6.15): the dynamic route against Φ × α × (LM71 "+" SW/0).

    Informative (status ``info``): the value is the largest (1 + φ′dyn + φ″/2) × static effect
    of an HSLM/RT train over the speeds; the limit field holds the static route. The finding
    says which governs the design of the deck for that effect.
    """
    rule = ruleset["en1991-2.design-load-effect"]
    stat_col, phi_col, loc_col, unit = {
        "deflection": ("deck_disp_static_max_m", "phi_dyn", "deck_disp_location_m", "m"),
        "moment": ("moment_static_max_nm", "phi_dyn_moment", None, "N·m"),
    }[effect]
    n0 = _n0(context, responses)
    df = dynamic_factor(context, ruleset)
    best: tuple[float, Response, pd.Series, float] | None = None
    phi2_at: dict[float, float] = {}  # φ″ per speed [km/h]
    for r in responses:
        if (
            r.model not in MF_MODELS
            or not (has_column(r, stat_col) and has_column(r, phi_col))
            or n0 is None
        ):
            continue
        env = r.envelopes
        y = pd.to_numeric(env[stat_col], errors="coerce").to_numpy(float)
        p = pd.to_numeric(env[phi_col], errors="coerce").to_numpy(float)
        v = env["speed_kmh"].to_numpy(float)
        ok = np.isfinite(y) & np.isfinite(p)
        if not ok.any():
            continue
        for speed in np.unique(v[ok]):
            if speed not in phi2_at:
                phi2_at[speed] = en1991_2.phi_double_prime(speed / KMH, df.L_phi_m, n0, ruleset)
        p2 = np.array([phi2_at.get(s, np.nan) for s in v])
        val = _formula_rows(rule, phi_dyn=p, phi_double_prime=p2, y_stat=y)
        val = np.where(ok, val, -np.inf)
        i = int(np.argmax(val))  # the first of equal maxima, as the row loop kept
        if best is None or val[i] > best[0]:
            best = (float(val[i]), r, env.iloc[i], float(p2[i]))
    static = _static_route(context, df, effect, ruleset)
    if best is None:
        why = (
            "n0 unknown"
            if n0 is None
            else f"no moving-force envelope with {stat_col} and {phi_col}"
        )
        return make_finding(
            rule,
            "not-assessed",
            effect,
            reason=why,
            required=False,
            limit=static[0] if static else None,
            unit=unit,
        )
    val, r, row, p2 = best
    details: dict[str, Any] = {
        "phi_dyn": float(row[phi_col]),
        "phi_double_prime": p2,
        "y_stat": float(row[stat_col]),
    }
    if static is None:
        return make_finding(
            rule,
            "info",
            effect,
            value=val,
            unit=unit,
            formula=rule.formula.text,
            governing=governing_of(r, row, loc_col),
            required=False,
            details=details,
            reason="dynamic route only: no LM71 static effects were supplied for the static route",
        )
    s_val, s_text = static
    gov = (
        "the dynamic route (HSLM/RT) governs"
        if val > s_val
        else "the static route Φ × α × LM71 governs"
    )
    details.update(
        {
            "static_route": s_val,
            "static_route_text": s_text,
            "ratio": val / s_val if s_val else None,
        }
    )
    return make_finding(
        rule,
        "info",
        effect,
        value=val,
        limit=s_val,
        unit=unit,
        formula=rule.formula.text,
        governing=governing_of(r, row, loc_col),
        required=False,
        details=details,
        reason=f"{gov}: (1 + φ′dyn + φ″/2) × {row['train']} = {val:.4g} {unit} vs {s_text}",
    )


def classified_models(context: CheckContext, with_sw2: bool) -> list[str]:
    """The static load models of the classified vertical load: LM71, SW/0 (continuous decks)
    and, if computed and asked for, SW/2."""
    se = context.static_effects
    models = ["LM71"] if "LM71" in se else []
    if context.continuous and "SW/0" in se:
        models.append("SW/0")
    if with_sw2 and "SW/2" in se:
        models.append("SW/2")
    return models


def classified_deflections(
    context: CheckContext, df: DynamicFactor, models: Sequence[str], ruleset: RuleSet
) -> list[dict[str, Any]]:
    """Per span and load model: δ = Φ(span) × α(model) × δ(model), downward positive [m]."""
    out = []
    for m in models:
        eff = context.static_effects[m]
        a = alpha_factor(context, m, ruleset)
        for i, (span, ps) in enumerate(zip(context.spans_m, df.per_span, strict=True)):
            if i >= len(eff.deflection_max_m):
                continue
            locs = eff.deflection_location_m
            out.append(
                {
                    "span": i + 1,
                    "L_m": float(span),
                    "load_model": m,
                    "phi": ps.phi,
                    "alpha": a,
                    "delta_m": ps.phi * a * eff.deflection_max_m[i],
                    "location_m": as_float(locs[i]) if i < len(locs) else None,
                }
            )
    return out


def _static_route(
    context: CheckContext, df: DynamicFactor, effect: str, ruleset: RuleSet
) -> tuple[float, str] | None:
    """Φ × α × (LM71 "+" SW/0) for one load effect: the more unfavourable of LM71 and SW/0."""
    models = classified_models(context, with_sw2=False)
    if not models:
        return None
    if effect == "deflection":
        vals = [
            (d["delta_m"], d["load_model"], d["alpha"])
            for d in classified_deflections(context, df, models, ruleset)
        ]
    else:
        vals = [
            (
                df.phi
                * alpha_factor(context, m, ruleset)
                * context.static_effects[m].moment_max_nm,
                m,
                alpha_factor(context, m, ruleset),
            )
            for m in models
        ]
    if not vals:
        return None
    v, m, a = max(vals)
    return v, f"{df.symbol} × α × {m} = {v:.4g} (α = {a:g})"


# --- EN 1990 A2 --------------------------------------------------------------------------------


def check_frequency_cutoff(response: Response, ruleset: RuleSet) -> Finding:
    """EN 1990 A2.4.4.2.1(4)P: the modes computed reach the cut-off max(30 Hz, 1.5 n0, n3).

    The value is the frequency up to which the modes are complete: the solver's search limit
    (``Modes.cutoff_hz``) or the highest mode, whichever is larger.
    """
    rule = ruleset["en1990-a2.frequency-cutoff"]
    f = np.asarray(response.modes.frequencies_hz, dtype=float)
    gov = Governing(model=response.model)
    if f.size == 0:
        return make_finding(
            rule, "not-assessed", response.model, governing=gov, reason="no modes reported"
        )
    cutoff, text = frequency_cutoff(f, ruleset)
    used = as_float(getattr(response.modes, "cutoff_hz", None))
    top = float(f.max())
    # the modes are complete up to the cut-off if the eigen-solve searched at least that far
    # (Modes.cutoff_hz) or a mode at or above the cut-off was computed
    problems = []
    if used is not None and used < cutoff * (1 - 1e-9) and top < cutoff:
        problems.append(
            f"the modes were searched up to {used:.4g} Hz only (highest mode {top:.4g} Hz), "
            "below the cut-off"
        )
    elif used is None and top < cutoff:
        problems.append(f"the highest mode computed, {top:.4g} Hz, is below the cut-off")
    limit_text = response.info.get("frequency_limit", "not reported by the solver")
    reason = f"{text}; frequency limitation used: {limit_text}"
    if problems:
        reason = "; ".join(problems) + "; " + reason
    return make_finding(
        rule,
        "fail" if problems else "pass",
        response.model,
        value=max(top, used or 0.0),
        limit=cutoff,
        unit="Hz",
        reason=reason,
        governing=gov,
        details={"cutoff_hz": cutoff, "solver_cutoff_hz": used},
    )


def check_deck_acceleration(context: CheckContext, response: Response, ruleset: RuleSet) -> Finding:
    """EN 1990 A2.4.4.2.1(4)P: peak deck acceleration ≤ γbt (ballasted) or γdf (direct fastening).

    Checked on the unfactored HSLM/RT result, frequency-limited as the solver reports.
    """
    rule = ruleset["en1990-a2.deck-acceleration"]
    key = "gamma_bt" if context.track == "ballasted" else "gamma_df"
    limit = rule.param(key)
    cutoff, text = frequency_cutoff(response.modes.frequencies_hz, ruleset)
    how = response.info.get("frequency_limit")
    if not how:
        how = (
            "low-pass filter (cut-off not reported by the solver)"
            if response.model == "ttbi"
            else "mode truncation (cut-off not reported by the solver)"
        )
    details = {
        "limit_symbol": key,
        "cutoff_hz": cutoff,
        "cutoff_rule": text,
        "frequency_limit": how,
    }
    if not has_column(response, "deck_acc_max_ms2"):
        return make_finding(
            rule,
            "not-assessed",
            response.model,
            limit=limit,
            unit="m/s²",
            governing=Governing(model=response.model),
            details=details,
            reason="the response has no deck accelerations",
        )
    row = response.governing("deck_acc_max_ms2")
    value = float(row["deck_acc_max_ms2"])
    status, util = compare(value, limit)
    reason = (
        f"{context.track} track: {key} = {limit:g} m/s²; unfactored HSLM/RT result "
        f"(no α, Φ or φ″/2); frequencies limited by {how}; required cut-off {text}"
    )
    decision = en1991_2.dynamic_analysis_required(context, ruleset)
    required = decision.required
    if not required:
        # Figure 6.9 (a confirmed branch) needs no acceleration check: report, do not judge
        details["status_if_required"] = status
        status = "info"
        reason = (
            f"not required: {decision.outcome} (Figure 6.9); the result is reported for "
            f"information ({details['status_if_required']} against the limit); " + reason
        )
    return make_finding(
        rule,
        status,
        response.model,
        value=value,
        limit=limit,
        unit="m/s²",
        utilisation=util,
        governing=governing_of(response, row, "deck_acc_location_m"),
        details=details,
        reason=reason,
        required=required,
    )


def check_vertical_deflection(context: CheckContext, ruleset: RuleSet) -> Finding:
    """EN 1990 A2.4.4.2.3(1): δ ≤ L / span_ratio under LM71 ("+" SW/0, SW/2) × Φ × α, per span."""
    rule = ruleset["en1990-a2.vertical-deflection"]
    ratio = rule.param("span_ratio")
    if "LM71" not in context.static_effects:
        return make_finding(
            rule,
            "not-assessed",
            reason="no LM71 static effects were computed (static_effects is empty)",
        )
    df = dynamic_factor(context, ruleset)
    models = classified_models(context, with_sw2=True)
    per_span = classified_deflections(context, df, models, ruleset)
    if not per_span:
        return make_finding(
            rule, "not-assessed", reason="the static effects have no per-span deflections"
        )
    for d in per_span:
        d["limit_m"] = d["L_m"] / ratio
        d["utilisation"] = d["delta_m"] / d["limit_m"]
    w = max(per_span, key=lambda d: d["utilisation"])
    return make_finding(
        rule,
        compare(w["delta_m"], w["limit_m"])[0],
        value=w["delta_m"],
        limit=w["limit_m"],
        unit="m",
        utilisation=w["utilisation"],
        formula=f"δ ≤ L / {ratio:g}",
        governing=Governing(model="static", train=w["load_model"], location_m=w["location_m"]),
        reason=(
            f"span {w['span']} (L = {w['L_m']:g} m): {df.symbol} = {w['phi']:.4g} × "
            f"α = {w['alpha']:g} × δ({w['load_model']}) = {w['delta_m'] * 1000:.4g} mm; "
            f"limit L/{ratio:g} = {w['limit_m'] * 1000:.4g} mm; load models: {', '.join(models)}"
        ),
        details={"per_span": per_span},
    )


def check_comfort(
    context: CheckContext, responses: Sequence[Response], ruleset: RuleSet
) -> list[Finding]:
    """EN 1990 A2.4.4.3: car-body acceleration (Table A2.9, TTBI) and the Figure A2.3 route."""
    levels = ruleset["en1990-a2.comfort-levels"]
    level = str(levels.param("required_level"))
    known = [str(r["level"]) for r in levels.table.rows]
    if level not in known:
        raise RuleError(
            f"en1990-a2.comfort-levels: required_level {level!r} is not a level of the table "
            f"({', '.join(known)})"
        )
    b_v = levels.table.row(level=level)["b_v"]
    out = []
    ttbi = [r for r in responses if has_column(r, "car_body_acc_max_ms2")]
    for r in ttbi:
        row = r.governing("car_body_acc_max_ms2")
        val = float(row["car_body_acc_max_ms2"])
        status, util = compare(val, b_v)
        reached = en1990_a2.comfort_level(val, ruleset) or "below 'acceptable'"
        out.append(
            make_finding(
                levels,
                status,
                r.model,
                value=val,
                limit=b_v,
                unit="m/s²",
                utilisation=util,
                governing=governing_of(r, row, None),
                reason=f"required level '{level}' (b_v = {b_v:g} m/s²); level reached: {reached}",
                details={"required_level": level, "level_reached": reached},
            )
        )
    if not ttbi:
        out.append(
            make_finding(
                levels,
                "not-applicable",
                required=False,
                reason="no vehicle–bridge interaction (TTBI) response: the moving-force model has no "
                "car body; comfort is assessed by the Figure A2.3 deflection route (A2.4.4.3.2) or a "
                "TTBI run (A2.4.4.3.3)",
            )
        )
    out.append(check_comfort_deflection(context, ruleset, b_v, level, required=not ttbi))
    return out


def check_comfort_deflection(
    context: CheckContext, ruleset: RuleSet, b_v: float, level: str, required: bool
) -> Finding:
    """EN 1990 A2.4.4.3.2, Figure A2.3: L/δ under LM71 × Φ (α = 1) against the user's table."""
    rule = ruleset["en1990-a2.comfort-deflection"]
    if context.figure_a23_table is None:
        return make_finding(
            rule,
            "not-assessed",
            required=required,
            reason="the Figure A2.3 curve values are not encoded (not found in any public "
            "source); supply a digitised table in the case to use this route",
        )
    se = context.static_effects
    if "LM71" not in se:
        return make_finding(
            rule, "not-assessed", required=required, reason="no LM71 static effects were computed"
        )
    df = dynamic_factor(context, ruleset)
    V = context.max_line_speed_ms * KMH
    worst = None
    for i, (span, ps) in enumerate(zip(context.spans_m, df.per_span, strict=True)):
        delta = ps.phi * se["LM71"].deflection_max_m[i]  # α = 1.0 for this check
        need, how = en1990_a2.comfort_deflection_limit(
            context.figure_a23_table,
            span,
            V,
            len(context.spans_m),
            context.continuous,
            b_v,
            ruleset,
        )
        if need is None:
            return make_finding(
                rule, "not-assessed", required=required, reason=f"span {i + 1}: {how}"
            )
        actual = span / delta if delta > 0 else math.inf
        util = need / actual
        if worst is None or util > worst[0]:
            worst = (util, actual, need, i, how)
    util, actual, need, i, how = worst
    return make_finding(
        rule,
        "pass" if actual >= need else "fail",
        value=actual,
        limit=need,
        unit="",
        utilisation=util,
        provenance="user",
        required=required,
        formula="L/δ ≥ (L/δ)Figure A2.3 / b_v × factor",
        governing=Governing(model="static", train="LM71"),
        reason=f"span {i + 1}: L/δ = {actual:.4g} with δ from LM71 × {df.symbol}, α = 1.0; required {how} (comfort level '{level}')",
        details={"figure_source": context.figure_a23_table.source},
    )


def check_out_of_scope(ruleset: RuleSet) -> list[Finding]:
    """EN 1990 A2.4.4.2.2 and A2.4.4.2.4: twist and transverse checks need a 3D model."""
    why = {
        "en1990-a2.deck-twist": "deck twist needs the transverse distribution of the deck "
        "deformation; the 2D beam model has none: assess with a 3D/grillage model",
        "en1990-a2.transverse-deformation": "horizontal rotation and change of radius need "
        "lateral loads and a lateral model; the 2D vertical model has none",
        "en1990-a2.lateral-frequency": "the 2D vertical model computes no lateral modes",
    }
    return [
        make_finding(ruleset[k], "not-assessed", reason=v, required=False) for k, v in why.items()
    ]


# --- entry points ------------------------------------------------------------------------------


def evaluate_checks(
    context: CheckContext, responses: Sequence[Response], ruleset: RuleSet
) -> list[Finding]:
    """Evaluate every criterion of ``ruleset`` against the responses.

    Parameters
    ----------
    context
        Facts about the bridge and line (SI).
    responses
        One :class:`~eurocheck.response.Response` per model run (may be empty for a static-only
        case).
    ruleset
        The rules in effect (shipped files with the annex and the user's overlays applied).

    Returns
    -------
    list of Finding
        In report order: EN 1991-2 decisions and factors, per-model analysis checks, EN 1990 A2
        limits, comfort, out-of-scope checks, running safety, track quality.
    """
    out: list[Finding] = [
        check_dynamic_analysis_required(context, ruleset),
        check_n0_limits(context, responses, ruleset),
        check_dynamic_factor(context, ruleset),
        check_annex_c(context, responses, ruleset),
        check_hslm_selection(context, responses, ruleset),
    ]
    for r in responses:
        out.append(check_damping(context, r, ruleset))
        extra = check_additional_damping(context, r, ruleset)
        if extra is not None:
            out.append(extra)
        out.append(check_speed_range(context, r, ruleset))
        out.append(check_frequency_cutoff(r, ruleset))
        out.append(check_deck_acceleration(context, r, ruleset))
    out.append(check_vertical_deflection(context, ruleset))
    if responses:
        out += [
            check_design_load_effect(context, responses, ruleset, e)
            for e in ("deflection", "moment")
        ]
    out += check_comfort(context, responses, ruleset)
    out += check_out_of_scope(ruleset)
    out += running_safety.check_running_safety(responses, ruleset)
    out += track_quality.check_track_quality(context, responses, ruleset)
    return out


def verdict(findings: Sequence[Finding]) -> str:
    """The run's verdict: ``fail`` if any finding fails; ``incomplete`` if none fails but a
    required check is not assessed; else ``pass``."""
    if any(f.status == "fail" for f in findings):
        return "fail"
    if any(f.status == "not-assessed" and getattr(f, "required", True) for f in findings):
        return "incomplete"
    return "pass"
