# EN 13848-5 - Railway applications - Track - Track geometry quality - Part 5: geometric quality
# levels (plain line). The wavelength bands are as known from the standard, not confirmed against
# its licensed text; the limit values (AL, IL, IAL and the standard-deviation ranges) are
# RECALLED (uncertain) and are NOT encoded as limits. The
# recalled ranges are kept as orientation tables only (never used for a classification); the
# classification uses the limits the user supplies in an overlay (rule longitudinal-level-limits).
standard: EN 13848-5
edition: "2008+A1:2010"
title: Railway applications - Track - Track geometry quality - Geometric quality levels
rules:
  wavelength-bands:
    clause: "wavelength ranges D1, D2, D3 (EN 13848-1 definitions)"
    title: Wavelength bands of the longitudinal level
    provenance: recommended
    evidence: S
    source: >-
      Recommended value as known from EN 13848-5 (EN 13848-1 definitions), not confirmed against
      the licensed text: D1 = 3-25 m, D2 = 25-70 m, D3 = 70-150 m (D3 for V > 230 km/h).
    params:
      D1: [3 m, 25 m]
      D2: [25 m, 70 m]
      D3: [70 m, 150 m]
  longitudinal-level-limits:
    clause: "isolated defects, longitudinal level, mean-to-peak (AL / IL / IAL by speed)"
    title: Alert, intervention and immediate-action limits of the longitudinal level
    provenance: user
    evidence: R
    source: >-
      Not encoded: only recalled, uncertain ranges are known (see longitudinal-level-recalled);
      D2/D3 values were not found in any public source. Supply the rows from the licensed EN 13848-5 (or the infrastructure
      manager's rules) in an overlay; until then the classification is not assessed.
    table:
      columns: {band: "", v_max: km/h, AL: mm, IL: mm, IAL: mm}
      rows: []
  longitudinal-level-recalled:
    clause: "isolated defects, longitudinal level D1 (orientation only)"
    title: Recalled ranges of AL / IL and IAL, longitudinal level D1 (NOT VERIFIED)
    provenance: recommended
    evidence: R
    source: >-
      Recalled, uncertain: ranges as recalled for EN 13848-5:2008+A1:2010, D1, mean-to-peak; NOT
      verified against the licensed text. Range as recalled, user must confirm. Shown in findings for orientation only;
      never used as a limit.
    table:
      columns: {v_max: km/h, AL_low: mm, AL_high: mm, IL_low: mm, IL_high: mm, IAL: mm}
      rows:
        - [80, 12, 18, 17, 21, 28]
        - [120, 8, 12, 13, 17, 26]
        - [160, 6, 10, 10, 14, 23]
        - [230, 5, 9, 7, 11, 20]
        - [300, 4, 8, 6, 10, 16]
  standard-deviation-recalled:
    clause: "standard deviation of the longitudinal level D1, alert-limit ranges (informative annex)"
    title: Recalled alert-limit ranges of the standard deviation, D1 (NOT VERIFIED)
    provenance: recommended
    evidence: R
    source: >-
      Recalled, uncertain: standard deviation over a 200 m window, ranges as recalled for the
      informative annex of EN 13848-5; NOT verified against the licensed text.
      Range as recalled, user must confirm. Orientation only; never used as a limit.
    params:
      window: 200 m
    table:
      columns: {v_max: km/h, sd_low: mm, sd_high: mm}
      rows:
        - [80, 2.3, 3.0]
        - [120, 1.8, 2.7]
        - [160, 1.4, 2.4]
        - [230, 1.2, 1.9]
        - [300, 1.0, 1.5]
