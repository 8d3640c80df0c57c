# The paper's study with the loop options this project measured as better (docs/benchmarks.md,
# docs/paper-study.md): a deep ensemble of 5 networks on z-scored targets, half of each cycle's
# re-simulations where the ensemble disagrees most, and convergence only once every metric's
# cross-validated R² is at least 0.5 as well as the paper's 35 % criterion. On the paper's own
# samples the ensemble had CV R² 0.48-0.68 against the paper MLP's -8.0-0.42 and chose a design as
# safe as the benchmark (docs/paper-study.md); on shifted DTLZ2 uncertainty infill beat random
# infill at 300 evaluations. The trust region (optimiser.trust_radius_factor) is left off: it made
# no difference beyond seed-to-seed spread there.
# The design is chosen on simulations, not predictions: the 5 best predicted front designs are
# simulated (free when the loop already did) and compete with every design simulated before
# (optimiser.decision). On shifted DTLZ2 (20 seeds, benchmarks/bench_decision.py) that gave a
# better true choice than the prediction's favourite in 17 of 20 seeds at 670 evaluations; on the
# stored real study it chose a design better than the benchmark in all five metrics, where the
# choice on prediction was worse in P (docs/paper-study.md).
# Same scenario, samples and budgets as paper.yaml; only the surrogate and the loop differ.
extends: paper.yaml
name: paper-guarded
description: >
  The paper's study (CRH380A head car, 350 km/h, 15 m/s crosswind, TB/T 3352 track) with an
  ensemble surrogate, uncertainty infill and an R² gate on convergence.
surrogate:
  kind: ensemble
  ensemble_size: 5
  standardise_outputs: true
optimiser:
  infill_strategy: uncertainty
  min_cv_r2: 0.5
  decision: {method: min_worst_ratio, confirm: 5, include_simulated: true}
