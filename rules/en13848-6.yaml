# EN 13848-6 - Railway applications - Track - Track geometry quality - Part 6: characterisation
# of track geometry quality (track quality index, quality classes A-E).
# The class boundaries were NOT found in any public source; none is encoded.
standard: EN 13848-6
edition: "2014"
title: Railway applications - Track - Track geometry quality - Characterisation of track geometry quality
rules:
  quality-classes:
    clause: "quality classes A-E of the standard deviation of the longitudinal level"
    title: Track quality class from the standard deviation of the longitudinal level D1
    provenance: user
    evidence: X
    source: >-
      The class boundaries were not found in any public source. Supply rows (class, v_max, sd_max, the
      largest standard deviation of the class, ascending) in an overlay; until then the class is
      not assessed. The window is that of rule en13848-5.standard-deviation-recalled unless the
      overlay sets 'window'.
    params:
      window: 200 m
    table:
      columns: {class: "", v_max: km/h, sd_max: mm}
      rows: []
