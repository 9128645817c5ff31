# EXAMPLE overlay - NOT a real national annex.
# It shows how a national annex changes nationally determined parameters of EN 1990 A2 and
# EN 1991-2. The values below are illustrative only and come from no national annex: no copy of
# a national annex was available (which clauses are NDPs is known from the public clause list of
# the Finnish NA to EN 1990-A2, scribd mirror, without values). Do not use it for design. Select it with
# `rules: {annex: example-na}` in a case, or `eurocheck rules --annex example-na`.
overlay: "EXAMPLE national annex (illustrative, not a real NA)"
provenance: user
evidence: example
source: illustrative values of the eurocheck example overlay, not from any national annex
changes:
  en1990-a2.deck-acceleration:
    params: {gamma_bt: 3.0 m/s**2}
    note: "Example NDP A2.4.4.2.1(4): a stricter ballasted-deck limit."
  en1990-a2.comfort-levels:
    params: {required_level: good}
    note: "Example NDP A2.4.4.3.1: the client requires the 'good' comfort level."
  en1991-2.speed-range:
    params: {design_speed_factor: 1.1}
    note: >-
      Example of 6.4.6.2(1) NOTE: a lower margin on the maximum line speed for the assessment of
      an existing bridge, as national annexes or the client may allow.
