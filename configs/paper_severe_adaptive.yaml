# paper_severe_robust.yaml with its designs raced over the realisations (successive halving,
# Jamieson & Talwalkar, AISTATS 2016), the realisations as the resource:
#   sample (120 Latin-hypercube designs): every design on the first training realisation, the best
#   third of them (constraints met, then non-dominated rank of the five metrics / limits, then the
#   worst ratio) on the first two, the best third of those on all three;
#   infill (the loop's 20 re-simulations a cycle): every design on the first realisation, the best
#   third on all three; the paper's 35 % criterion is judged on the designs on all three.
# The rungs before the last run at a 2 ms step, the last at the study's 1 ms: over 16 designs on
# one realisation the 2 ms step ranks the designs as 1 ms does (correlation 0.98-0.99, offset
# -0.3 to -2.6 %, per-design scatter 5-7 % against the benchmark's between-realisation CV of
# 10-25 %) at 0.57 of the cost (benchmarks/bench_fidelity.py, docs/benchmarks.md); a 10 s run of
# the same statistic does not (correlation 0.01-0.48) and is not used. A design left on fewer
# realisations stays in the surrogate's data as an estimate of its mean, weighted by its share of
# the realisations (1/3, 2/3). The decision's candidates, the benchmark and the verification run on
# every realisation at 1 ms as before.
extends: paper_severe_robust.yaml
name: paper-severe-adaptive
description: >
  The robust study on the paper-severity track (CRH380A head car, 350 km/h, 15 m/s) with its
  designs raced over the track realisations: every design on one, the best third on two, the best
  third of those on all three; the screening rungs at a 2 ms step.
robust:
  rungs: [1, 2, 3]
  infill_rungs: [1, 3]
  keep_fraction: 0.334
  screening_fidelity: {step: 2 ms}
