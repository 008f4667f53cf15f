#!/usr/bin/env bash
# Every run and sweep docs/results.md is generated from, into OUT (default out/results-all):
#   OUT/runs/<scenario>/                        holotrack run of each thesis scenario
#   OUT/sweeps/<study>/                         the alpha and gain sweeps, under the strict and the thesis rule
#   OUT/solvers/<plant>_<tight|pyopt>/<scenario>/  the thesis' SQP blocks with the tight and the thesis-like solver
# then: /usr/bin/python3 scripts/results_tables.py --runs OUT/runs --sweeps OUT/sweeps --solvers OUT/solvers
#         --update docs/results.md
# Takes about a minute on two cores. HOLOTRACK (default build/holotrack) is the CLI.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/results-all}
cli=${HOLOTRACK:-build/holotrack}
quiet() { "$@" --no-report > /dev/null 2> >(grep -v "singular for this constraint" >&2); }
for s in preliminary scleronomic_simulation scleronomic_experiment rheonomic; do
  quiet "$cli" run examples/thesis/$s.yaml --out "$out/runs/$s"
done
sweep() { local name=$1; shift; quiet "$cli" sweep "$@" --out "$out/sweeps/$name"; }
sweep 4.4_sqp examples/thesis/scleronomic_simulation.yaml --method sqp_a077 --alpha 0:0.01:1
sweep 4.4_kc examples/thesis/scleronomic_simulation.yaml --method kc_kb5_kr10 --kb 0:50:1000 --kr 0,5,10,20
sweep 4.4_qp examples/thesis/scleronomic_simulation.yaml --method qp_ab2_ar02 --alpha-b 0:2:10 --alpha-r 0:0.2:1
sweep 4.5_kc examples/thesis/scleronomic_experiment.yaml --method kc_kb5_kr10 --kb 0:5:1000 --kr 0,5,10
# KC's W_b against k_b (Figure 4.21) with the thesis' curve-fitted gradients, and pushed through the task null space.
sweep 4.5_kc_fit examples/thesis/scleronomic_experiment.yaml --method kc_kb5_kr10 \
  --set methods.kc_kb5_kr10.gradients=thesis_fit --kb 0:50:1000 --kr 0,5,10
sweep 4.5_kc_task_null_space examples/thesis/scleronomic_experiment.yaml --method kc_kb5_kr10 \
  --set methods.kc_kb5_kr10.wb_push=task_null_space --kb 0:50:1000 --kr 0,5,10
sweep 4.5_kc_fit_task_null_space examples/thesis/scleronomic_experiment.yaml --method kc_kb5_kr10 \
  --set methods.kc_kb5_kr10.gradients=thesis_fit --set methods.kc_kb5_kr10.wb_push=task_null_space --kb 0:50:1000 --kr 0,5,10
for rule in strict thesis; do
  suffix=$([ $rule = strict ] && echo "" || echo "_thesis_rule")
  sweep 4.5_sqp$suffix examples/thesis/scleronomic_experiment.yaml --method sqp_a090 --alpha 0:0.01:1 --feasible $rule
  sweep 4.6_sqp$suffix examples/thesis/rheonomic.yaml --method sqp_a033 --alpha 0:0.01:1 --feasible $rule
done
# The thesis' sweeps with its solver as run (pyopt_slsqp) and its rule.
sweep 4.5_sqp_pyopt_thesis_rule examples/thesis/scleronomic_experiment.yaml --method sqp_a090 \
  --set methods.sqp_a090.backend=pyopt_slsqp --alpha 0:0.01:1 --feasible thesis
sweep 4.6_sqp_pyopt_thesis_rule examples/thesis/rheonomic.yaml --method sqp_a033 \
  --set methods.sqp_a033.backend=pyopt_slsqp --alpha 0:0.01:1 --feasible thesis
sweep 4.5_sqp_recommended examples/thesis/scleronomic_experiment.yaml --method sqp_recommended --alpha 0:0.01:1
sweep 4.6_sqp_recommended examples/thesis/rheonomic.yaml --method sqp_recommended --alpha 0:0.01:1
# The thesis' SQP blocks, tight (the blocks as written: own solver, 1e-10) and thesis-like (backend pyopt_slsqp), on
# the scenario's plant and on the ideal plant.
solvers() {  # scenario plant blocks...
  local s=$1 plant=$2; shift 2
  local methods=() sets=()
  for b in "$@"; do methods+=(--method "$b"); sets+=(--set "methods.$b.backend=pyopt_slsqp"); done
  quiet "$cli" run examples/thesis/$s.yaml "${methods[@]}" --plant "$plant" --out "$out/solvers/${plant}_tight/$s"
  quiet "$cli" run examples/thesis/$s.yaml "${methods[@]}" "${sets[@]}" --plant "$plant" --out "$out/solvers/${plant}_pyopt/$s"
}
solvers scleronomic_simulation ideal sqp_a000 sqp_a077
for plant in kinematic ideal; do
  solvers scleronomic_experiment $plant sqp_a089 sqp_a090
  solvers rheonomic $plant sqp_a033 sqp_a036
done
echo "wrote $out"
