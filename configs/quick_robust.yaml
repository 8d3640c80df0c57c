# The recommended method at the size of a first try (README's main command): the quick study's
# vehicle, track and budgets, with
# - robust objectives: every design on the same three realisations of the TB/T 3352 track
#   (seeds 1-3), each metric the mean over them, read as the 99.85 % percentile instead of the raw
#   maximum (docs/benchmarks.md, "Which statistic to optimise": the statistic whose values belong
#   most to the design rather than to the track sample);
# - the guarded loop of paper_guarded.yaml (ensemble surrogate, uncertainty infill, the design
#   chosen on simulations);
# - verification: the chosen design and the benchmark on eight unseen track seeds (101-108),
#   compared pairwise; the report's verdict is that comparison, not the training track.
extends: quick.yaml
name: quick-robust
description: >
  Quick study, recommended method: CRH380A-type head car at 350 km/h, 15 m/s crosswind, 4 s
  simulated, each design judged on three TB/T 3352 track realisations (99.85 % percentile, mean
  over seeds), verified on eight unseen ones; small sample and optimiser budgets.
scenario:
  postprocess: {method: percentile, percentile: 99.85}
robust:
  track_seeds: [1, 2, 3]
  aggregate: mean
  verify_seeds: [101, 102, 103, 104, 105, 106, 107, 108]
surrogate:
  kind: ensemble
  ensemble_size: 5
  standardise_outputs: true
optimiser:
  infill_strategy: uncertainty
  decision: {method: min_worst_ratio, confirm: 5, include_simulated: true}
