# A robustness study of thesis 4.5 (docs/results.md, "Robustness of the 4.5 Pareto claims"): the thesis' SQP law
# (sqp_a090: eq 3.83-3.85, the block of Table 4.8) at the weights alpha = 0, 0.1, ..., 1, each under 50 draws of the
# kinematic plant's latency and tip accuracy offset. Seed s draws the same plant at every weight (common_plants),
# so weights can be compared run by run.
# Run it:  holotrack study examples/study/scleronomic_latency_offset.yaml --out out/study_4_5
scenario: ../thesis/scleronomic_experiment.yaml
method: sqp_a090
alpha: 0:0.1:1
seeds: 50
chunk_runs: 10
plant:
  latency_s: {uniform: [0, 0.02]}                   # the file's assumed 10 ms, +-10 ms
  position_disturbance_m: {uniform: [0.0025, 0.0075]}  # Baxter's +-5 mm (thesis 4.2), +-50 %
bootstrap: {resamples: 1000, seed: 1}
