# Is the additional damping Δζ of EN 1991-2 6.4.6.3.1(3), eq. (6.13), conservative? Δζ stands
# for the reduction of the bridge response by train–bridge interaction in a moving-force
# analysis; Arvidsson (2018, KTH, doctoral thesis, Part A and Papers I–II) finds it
# "non-conservative for many train–bridge systems". For every cell this study runs the moving-
# force model (with and without Δζ) and the train–bridge interaction model (TTBI) with the same
# trains and speeds, and searches the equivalent additional damping: the Δζ that brings the
# moving-force peak deck acceleration down to the TTBI peak (column
# equivalent_additional_damping, beside eq. 6.13's additional_damping_eq_6_13). The summary
# states the share of cells where eq. 6.13 gives more than the equivalent Δζ (non-conservative).
#
# Bridges: simply supported spans of 5–30 m, each at the lower and at the upper limit of n0 of
# EN 1991-2 6.4.4 Figure 6.10 (lower 80/L for L ≤ 20 m, 23.58 L^-0.592 above; upper
# 94.76 L^-0.748; values rounded to 0.1 Hz), each with a light and a heavy deck. The masses,
# 10 and 20 t/m (deck, ballast and track of a single-track concrete bridge), are an ASSUMPTION
# chosen to bracket such decks, not values from a source. Structural damping from EN 1991-2
# Table 6.6 (prestressed concrete), as a design would use it; bridge.track stays ballasted (the
# 3.5 m/s² limit of EN 1990 A2.4.4.2.1).
#
# Track in the TTBI model: none — the wheels run on the deck beam. The thesis' Δζ comparison
# (Paper II, "a model omitting the track system and with a simplified wheel–bogie vehicle
# model", Part A §2) left the track out; the ballasted and slab tracks of Papers III–V were used
# for the running-safety questions. Vehicles: eurocheck's HSLM-A vehicle model (car bodies,
# bogies, wheelsets; Paper V's assumed HSLM-A vehicle, see trains/library/vehicles/hslm-a.yaml),
# rigid contact, smooth rails (eq. 6.13 concerns interaction, not irregularities).
#
# Cost (measured, see docs/studies.md §6): the full grid ran once in 38.5 min wall, 58 core-
# minutes (24 cells × 10 trains × 23 speeds = 5 520 TTBI passages, the moving-force runs and the
# equivalent-damping searches) with --jobs 2 on a 2-core machine. The 10 km/h grid is not
# refined, so a resonance between two speeds is not sampled (docs/studies.md §6: on the 5 m deck
# the moving-force peak is 15 % higher at 1 km/h steps); step: 2 km/h costs about five times as
# much. Run it on every core:
#   eurocheck study examples/studies/additional-damping-vs-ttbi.yaml --jobs 8
# The reduced grid (two cells, one train, two speeds) is additional-damping-vs-ttbi-reduced.yaml.
study: Additional damping against TTBI
description: >
  The equivalent additional damping (the Δζ of the moving-force model that gives the TTBI peak
  deck acceleration) beside EN 1991-2 eq. (6.13), for simply supported spans of 5–30 m at the
  lower and upper first-frequency limits of EN 1991-2 Figure 6.10, two deck masses, all ten
  HSLM-A trains from 140 to 360 km/h.
base: ../simply-supported-20m.yaml
combine: zip                       # the i-th span with the i-th frequency and mass
vary:
  bridge.spans: [[5 m], [5 m], [5 m], [5 m], [10 m], [10 m], [10 m], [10 m],
                 [15 m], [15 m], [15 m], [15 m], [20 m], [20 m], [20 m], [20 m],
                 [25 m], [25 m], [25 m], [25 m], [30 m], [30 m], [30 m], [30 m]]
  derive.bridge.bending_stiffness.first_frequency: [
                 16 Hz, 16 Hz, 28.4 Hz, 28.4 Hz, 8 Hz, 8 Hz, 16.9 Hz, 16.9 Hz,
                 5.3 Hz, 5.3 Hz, 12.5 Hz, 12.5 Hz, 4 Hz, 4 Hz, 10.1 Hz, 10.1 Hz,
                 3.5 Hz, 3.5 Hz, 8.5 Hz, 8.5 Hz, 3.1 Hz, 3.1 Hz, 7.4 Hz, 7.4 Hz]
  bridge.mass: [10 t/m, 20 t/m, 10 t/m, 20 t/m, 10 t/m, 20 t/m, 10 t/m, 20 t/m,
                10 t/m, 20 t/m, 10 t/m, 20 t/m, 10 t/m, 20 t/m, 10 t/m, 20 t/m,
                10 t/m, 20 t/m, 10 t/m, 20 t/m, 10 t/m, 20 t/m, 10 t/m, 20 t/m]
set:
  bridge.damping: table              # EN 1991-2 Table 6.6
  analysis.trains: [HSLM-A]          # all ten (TTBI has vehicle data for each)
  analysis.speeds: {min: 140 km/h, max: 360 km/h, step: 10 km/h, refine: false}
  analysis.models: [moving-force, moving-force+additional-damping, ttbi]
  ttbi: {vehicle_model: full, contact: rigid, track: {type: none}, irregularity: none}
outputs: [equivalent_additional_damping]
