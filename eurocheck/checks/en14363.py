"""EN 14363 (with EN 14067-6): running safety from a vehicle–bridge interaction (TTBI) run.

The indices of a 2D vertical model (EN 14363 / UIC 518 as known): the wheel-unloading ratio
ΔQ/Q0 from the low-pass filtered wheel–rail force (against the EN 14363 limit, with the EN 14363
transient and EN 14067-6 crosswind reference levels), the maximum wheel force against Q_lim,
and contact loss. :func:`wheel_force_indices` computes them from a force time history (for a
TTBI solver to fill its envelope columns); :func:`check_running_safety` turns envelope columns
into findings.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from eurocheck.checks.common import (
    finding_against_limit,
    governing_of,
    has_column,
    make_finding,
    realisation_statistic,
    statistic_note,
)
from eurocheck.checks.finding import Finding
from eurocheck.checks.ruleset import RuleSet
from eurocheck.response import Response
from eurocheck.signals import lowpass

__all__ = ["check_running_safety", "lowpass", "wheel_force_indices"]

#: Envelope columns read beyond the contract's TTBI columns (optional; a TTBI solver adds them).
OPTIONAL_COLUMNS = ("wheel_force_max_n", "contact_loss_count", "contact_loss_total_s")


def wheel_force_indices(
    t_s: np.ndarray, Q_n: np.ndarray, Q0_n: float | np.ndarray, ruleset: RuleSet
) -> dict[str, float] | dict[str, np.ndarray]:
    """EN 14363 wheel-force indices of one wheel, or of several, from its vertical contact
    force history.

    Parameters
    ----------
    t_s
        Time [s], uniformly spaced.
    Q_n
        Vertical wheel–rail contact force Q of the wheel [N], compressive positive (0 while in
        contact loss): per wheel, as EN 14363 limits it (the TTBI sweep passes half the 2D
        model's wheelset force, :func:`eurocheck.solvers.ttbi_sweep.wheel_forces_n`).
        ``(n_t,)``, or ``(n_t, n)`` for ``n`` wheels (filtered in one call, each column as
        alone).
    Q0_n
        Static wheel load Q0 of the same wheel [N] (``(n,)`` for ``n`` wheels).

    Returns
    -------
    dict
        ``wheel_unloading_max`` ΔQ/Q0 = (Q0 − min Q_f)/Q0 of the filtered force [-],
        ``wheel_force_max_n`` max Q_f [N], and from the unfiltered force ``contact_loss_count``,
        ``contact_loss_max_s`` (longest) and ``contact_loss_total_s`` [s]: floats for one
        wheel, ``(n,)`` arrays for ``n`` wheels.
    """
    f_c = ruleset.param("en14363.wheel-unloading", "f_lowpass")
    t = np.asarray(t_s, dtype=float)
    Q = np.asarray(Q_n, dtype=float)
    Q0 = np.asarray(Q0_n, dtype=float)
    Qf = lowpass(t, Q, f_c)
    dt = float(np.mean(np.diff(t)))
    Qc = Q.reshape(Q.shape[0], -1)
    loss = np.zeros((3, Qc.shape[1]))  # count, longest, total
    for i in np.nonzero((Qc <= 0.0).any(axis=0))[0]:
        edges = np.diff(np.concatenate(([0], (Qc[:, i] <= 0.0).astype(int), [0])))
        starts, ends = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]
        durations = (ends - starts) * dt
        loss[:, i] = len(durations), durations.max(), durations.sum()
    out = {
        "wheel_unloading_max": (Q0 - Qf.min(axis=0)) / Q0,
        "wheel_force_max_n": Qf.max(axis=0),
        "contact_loss_count": loss[0],
        "contact_loss_max_s": loss[1],
        "contact_loss_total_s": loss[2],
    }
    if Q.ndim == 1:
        return {k: float(np.reshape(v, -1)[0]) for k, v in out.items()}
    return out


def check_running_safety(responses: Sequence[Response], ruleset: RuleSet) -> list[Finding]:
    """EN 14363 (EN 14067-6 reference levels): wheel unloading, wheel force, contact loss.

    One finding per criterion and TTBI response.

    Responses without wheel–rail forces (the moving-force model) give one not-applicable
    finding per criterion.
    """
    unl = ruleset["en14363.wheel-unloading"]
    fmax = ruleset["en14363.wheel-force-max"]
    loss = ruleset["en14363.contact-loss"]
    ref09 = ruleset.param("en14067-6.wheel-unloading", "reference")
    ttbi = [
        r
        for r in responses
        if has_column(r, "wheel_unloading_max") or has_column(r, "contact_loss_max_s")
    ]
    if not ttbi:
        why = (
            "no response has wheel–rail forces: the moving-force model has no wheels in contact "
            "with the rail (a TTBI run is needed)"
        )
        return [
            make_finding(rule, "not-applicable", reason=why, required=False)
            for rule in (unl, fmax, loss)
        ]
    out = []
    for r in ttbi:
        if has_column(r, "wheel_unloading_max"):
            ru, taken = realisation_statistic(r, unl, "wheel_unloading_max")
            row = ru.governing("wheel_unloading_max")
            val = float(row["wheel_unloading_max"])
            lim = unl.param("limit")
            refs = {
                "limit": lim,
                "reference_transient": unl.param("reference_transient"),
                "reference_crosswind_en14067_6": ref09,
            }
            out.append(
                finding_against_limit(
                    unl,
                    r.model,
                    val,
                    lim,
                    "",
                    governing=governing_of(r, row),
                    details={"levels": refs, **{k: val <= v for k, v in refs.items()}},
                    reason=(
                        f"ΔQ/Q0 from the {unl.param('f_lowpass'):g} Hz low-pass filtered wheel–rail "
                        f"force; limit {lim:g} (recalled literature value, user to confirm); "
                        f"reference levels {refs['reference_transient']:g} (transient practice) and "
                        f"{ref09:g} (EN 14067-6 crosswind)" + statistic_note(taken, unl)
                    ),
                )
            )
        else:
            out.append(
                make_finding(
                    unl, "not-assessed", r.model, reason="the response has no wheel_unloading_max"
                )
            )
        q_lim = fmax.param("Q_lim")
        if not has_column(r, "wheel_force_max_n"):
            out.append(
                make_finding(
                    fmax,
                    "not-assessed",
                    r.model,
                    required=False,
                    reason="the response has no wheel_force_max_n column",
                )
            )
        else:
            rf, taken = realisation_statistic(r, fmax, "wheel_force_max_n")
            row = rf.governing("wheel_force_max_n")
            val = float(row["wheel_force_max_n"])
            out.append(
                finding_against_limit(
                    fmax,
                    r.model,
                    val,
                    q_lim,
                    "N",
                    governing=governing_of(r, row),
                    reason="20 Hz filtered maximum wheel force Q, per wheel (half the 2D "
                    "model's wheelset force), against the user's Q_lim (per wheel)"
                    + statistic_note(taken, fmax),
                    reason_if_unknown="Q_lim is not encoded (recalled [R]); "
                    "give it in an overlay to make this a pass/fail check"
                    + statistic_note(taken, fmax),
                )
            )
        if has_column(r, "contact_loss_max_s"):
            rc, taken = realisation_statistic(r, loss, "contact_loss_max_s")
            row = rc.governing("contact_loss_max_s")
            val = float(row["contact_loss_max_s"])
            details = {"longest_s": val}
            for col in ("contact_loss_count", "contact_loss_total_s"):
                if col in rc.envelopes.columns and rc.envelopes[col].notna().any():
                    details[col.removeprefix("contact_loss_")] = float(rc.envelopes[col].max())
            limit = loss.param("max_duration")
            text = (
                f"longest contact loss {val:g} s"
                + (f", {details['count']:g} events" if "count" in details else "")
                + (f", {details['total_s']:g} s in total" if "total_s" in details else "")
                + " (Q <= 0 of the unfiltered wheel–rail force, which keeps the wheel bouncing "
                "on its contact spring at hundreds of Hz that the low-pass filter of ΔQ/Q0 "
                "removes: many short losses with a small ΔQ/Q0 are impacts, e.g. where a wheel "
                "runs from the deck onto the rigid ground of ttbi.track.type none)"
                + statistic_note(taken, loss)
            )
            out.append(
                finding_against_limit(
                    loss,
                    r.model,
                    val,
                    limit,
                    "s",
                    governing=governing_of(r, row),
                    details=details,
                    reason=text + " against the user's max_duration",
                    reason_if_unknown=text
                    + "; no limit is known ([X]); an overlay may set max_duration",
                )
            )
        else:
            out.append(
                make_finding(
                    loss,
                    "not-assessed",
                    r.model,
                    required=False,
                    reason="the response has no contact_loss_max_s",
                )
            )
    return out
