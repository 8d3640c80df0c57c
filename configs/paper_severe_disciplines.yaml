# The severe robust study (paper_severe_robust.yaml) judged across disciplines, its designs raced as
# in paper_severe_adaptive.yaml: the five crosswind safety metrics stay the objectives, measured in
# the crosswind case on three track realisations; short cases of other disciplines, each without
# wind, measure running stability, ride comfort and curving, and the crosswind case the
# kinematic-gauge inputs. Their metrics are constraints:
# - running stability as EN 14363 judges it, over the conicity range the vehicle meets in service,
#   with a margin on the speed:
#   * the nonlinear critical speed (a run-down from 450 to 250 km/h on ideal track after a 6 mm
#     kick, sim/params/scenario.py RunDown) at least 1.1 x the design speed, 385 km/h, both with the new
#     S1002/UIC60 pair (tan γe 0.18 at 3 mm, EN 15302) and at the worn-wheel end of service
#     (tan γe 0.32 at 3 mm: the same pair on a gauge narrowed to 1431 mm). The critical speed moves
#     smoothly with the design where the (ΣY)rms of a limit cycle jumps, so it is what keeps the
#     surrogate and the race off the cliff;
#   * EN 14363's track-force criterion at 1.1 x the design speed on the irregular track with a
#     kick, at both conicities, on three realisations, held on the worst: (ΣY)rms / limit <= 0.5
#     (a margin: a limit cycle settles at 0.9-1.0 of the limit, just under a bare "<= 1"), the
#     bogie-frame acceleration criteria <= 1, and in the same runs the safety limits Q/P and H;
# - ride comfort (GB/T 5599 Sperling index, lateral and vertical): <= 2.5, the standard's
#   "excellent" grade, which the benchmark meets on this track;
# - curving in EN 14363's test zone 4 (R 400 m at its cant-deficiency speed): the wear number and
#   the wheelset guiding force sum_Y = H at most 10 % above the benchmark's (no standard limit for
#   the wear number; 10 % is the margin a design office would accept, an ASSUMPTION);
# - gauge: the car body's quasi-static roll and lateral displacement in the crosswind case at most
#   10 % above the benchmark's (the CRH380A's kinematic gauge allowance is not published; the
#   benchmark's is taken as what the gauge was checked for, an ASSUMPTION).
# The short cases run at a 2 ms step (docs/benchmarks.md, "The wind's axes and the step": 2 ms reads
# percentiles 3-5 % low with a near-constant offset, so the benchmark-relative constraints compare
# like with like); ride and the R 7000 m curve on the first training realisation only, the R 400 m
# curve on all three (its guiding force scatters between realisations by more than the 10 % margin);
# verification runs every case on every unseen realisation, and the decision recommends only a design
# that meets every constraint on all of them.
# The race screens on the crosswind case alone (race: promoted): every design's first rung is the
# crosswind case on one realisation; the other disciplines' cases run on the designs promoted past it
# (the best third), so they are measured where a design can still be chosen, at about a third of
# their cost when every design ran them. A constraint not measured yet breaks nothing at the first
# rung's promotion; the surrogate learns each constrained metric from the designs it was measured on.
extends: paper_severe_adaptive.yaml
name: paper-severe-disciplines
description: >
  The severe robust crosswind study (CRH380A head car, 350 km/h, 15 m/s, three realisations, raced)
  with running stability (critical speed >= 385 km/h and EN 14363 at 385 km/h, new and worn-wheel
  conicity), ride comfort (350 km/h), curving (R 400 m at 100 km/h; R 7000 m at 350 km/h) and gauge
  as constraints, verified per discipline on ten unseen realisations.
load_cases:
  - name: crosswind
  - name: stability           # EN 14363: 1.1 x the design speed, no wind, the track irregularity and a kick
    safety: false
    race: promoted
    realisations: 3
    aggregate: max
    set:
      scenario.speed: 385 km/h
      scenario.wind.scale: 0
      scenario.solver.step: 2 ms
      scenario.solver.end_time: 4 s
      scenario.track.lateral_kick: {amplitude: 6 mm, length: 20 m, position: 20 m}   # ASSUMED single excitation
      scenario.track.conicity_claim: {min: 0.15, max: 0.22}
  - name: stability_worn      # the same at the worn-wheel end of service: the gauge narrowed to 1431 mm
    safety: false
    race: promoted
    realisations: 3
    aggregate: max
    set:
      scenario.speed: 385 km/h
      scenario.wind.scale: 0
      scenario.solver.step: 2 ms
      scenario.solver.end_time: 4 s
      scenario.track.lateral_kick: {amplitude: 6 mm, length: 20 m, position: 20 m}
      scenario.track.track_gauge: 1431 mm
      scenario.track.conicity_claim: {min: 0.30, max: 0.40}
  - name: critical            # nonlinear critical speed: a run-down 450 -> 250 km/h after a kick, ideal track
    safety: false
    race: promoted
    set:
      scenario.speed: 450 km/h
      scenario.run_down: {end_speed: 250 km/h, start_time: 2 s}
      scenario.wind.scale: 0
      scenario.track.irregularity: {kind: none}
      scenario.track.fade_in_length: 0 m
      scenario.track.lateral_kick: {amplitude: 6 mm, length: 20 m, position: 20 m}
      scenario.track.conicity_claim: {min: 0.15, max: 0.22}
      scenario.solver.step: 2 ms
      scenario.solver.end_time: 10 s
  - name: critical_worn       # the same on the gauge narrowed to 1431 mm
    safety: false
    race: promoted
    set:
      scenario.speed: 450 km/h
      scenario.run_down: {end_speed: 250 km/h, start_time: 2 s}
      scenario.wind.scale: 0
      scenario.track.irregularity: {kind: none}
      scenario.track.fade_in_length: 0 m
      scenario.track.lateral_kick: {amplitude: 6 mm, length: 20 m, position: 20 m}
      scenario.track.track_gauge: 1431 mm
      scenario.track.conicity_claim: {min: 0.30, max: 0.40}
      scenario.solver.step: 2 ms
      scenario.solver.end_time: 10 s
  - name: ride                # GB/T 5599 Sperling W at the design speed, no wind
    safety: false
    race: promoted
    realisations: 1
    set:
      scenario.wind.scale: 0
      scenario.solver.step: 2 ms
      scenario.solver.end_time: 8 s
  - name: curve400            # EN 14363 test zone 4: R 400 m, cant 150 mm, 100 km/h (cant deficiency 145 mm)
    safety: false
    race: promoted
    realisations: 3           # one realisation misjudged the guiding force by a factor the unseen seeds did not bear out
    set:
      scenario.track: tracks/curve_r400_tbt3352.yaml
      scenario.speed: 100 km/h
      scenario.wind.scale: 0
      scenario.solver.step: 2 ms
      scenario.solver.end_time: 8 s
  - name: curve7000           # the high-speed curve at the design speed (its balance speed), no wind
    safety: false
    race: promoted
    realisations: 1
    set:
      scenario.track: tracks/curve_r7000_tbt3352.yaml
      scenario.wind.scale: 0
      scenario.solver.step: 2 ms
      scenario.solver.end_time: 9 s
constraints:
  critical.critical_speed_kmh: ">= 1.1 * 350 km/h"
  critical_worn.critical_speed_kmh: ">= 1.1 * 350 km/h"
  stability.stability_sum_y_rms_ratio: "<= 0.5"
  stability.bogie_acc_rms_ratio: "<= 1"
  stability.bogie_acc_peak_ratio: "<= 1"
  stability.derailment_coefficient: "<= limit"
  stability.wheelset_lateral_force_kN: "<= limit"
  stability_worn.stability_sum_y_rms_ratio: "<= 0.5"
  stability_worn.bogie_acc_rms_ratio: "<= 1"
  stability_worn.bogie_acc_peak_ratio: "<= 1"
  stability_worn.derailment_coefficient: "<= limit"
  stability_worn.wheelset_lateral_force_kN: "<= limit"
  ride.sperling_lateral: "<= 2.5"
  ride.sperling_vertical: "<= 2.5"
  curve400.wear_number_N: "<= 1.1 * benchmark"
  curve400.wheelset_lateral_force_kN: "<= 1.1 * benchmark"
  crosswind.gauge_roll_deg: "<= 1.1 * benchmark"
  crosswind.gauge_lateral_mm: "<= 1.1 * benchmark"
