# The arm's link-length errors against the controller's model (docs/results.md, "Link-length errors"):
# thesis 4.5's kc_kb5_kr10 block on the scenario's kinematic plant (10 ms latency, +-5 mm accuracy offset)
# whose arm has each joint origin off by N(0, s^2) per axis, s = 0, 0.5, 1 and 2 mm (plant.link_error_m),
# 20 arms each. The arm of seed k is drawn from its plant seed, the same in every variant (common_plants):
# the variants scale the same errors.
# Run it:  holotrack study examples/study/link_errors_kc.yaml --out out/link_errors_kc
scenario: ../thesis/scleronomic_experiment.yaml
method: kc_kb5_kr10
variants:
  - name: s0mm
  - name: s05mm
    set: [plant.link_error_m=0.0005]
  - name: s1mm
    set: [plant.link_error_m=0.001]
  - name: s2mm
    set: [plant.link_error_m=0.002]
seeds: 20
chunk_runs: 5
