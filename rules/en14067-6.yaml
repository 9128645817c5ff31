# EN 14067-6 - Railway applications - Aerodynamics - Part 6: cross wind assessment.
# Only the wheel-unloading reference level is used here, shown beside the EN 14363 limit.
standard: EN 14067-6
edition: "2018"
title: Railway applications - Aerodynamics - Requirements and test procedures for cross wind assessment
rules:
  wheel-unloading:
    clause: "characteristic wind curves, wheel-unloading criterion"
    title: Reference level of the wheel-unloading ratio (crosswind)
    provenance: recommended
    evidence: R
    source: >-
      Recalled, uncertain (not confirmed against the licensed EN 14067-6): characteristic wind
      curves are defined at dQ/Q0 = 0.90, the mean over the wheels of the most critical running
      gear; the filter and averaging details were not found. Shown as a
      reference level only, never used as the limit. Range as recalled: the user must confirm.
    params:
      reference: 0.9
