# Constraint feedback (docs/methods.md, "Constraint feedback"): the thesis 4.5 study on the kinematic plant with
# 1 mrad of white noise on the measured angles. Every method meets D V_c = v_d at the algorithm level only, so on
# this arm the constrained point drifts; with task.constraint_feedback_per_s unset each method feeds the integrated
# drift back at the default gain k_c = 0.2 / T (4 1/s here). The log's drift_1 column and summary.json's
# max_abs_drift, final_abs_drift, rms_drift say how far the point is from its reference.
# Run it:           holotrack run examples/constraint_feedback.yaml
# Without feedback: holotrack run examples/constraint_feedback.yaml --set task.constraint_feedback_per_s=0
name: constraint_feedback
description: "Thesis 4.5 on the noisy kinematic plant with the constraint feedback at its default gain: KC, QP, SQP and the receding-horizon SQP."
model:
  urdf: ../models/baxter/baxter_right_arm_thesis.urdf
  base_link: base
  tip_link: thesis_end_effector
start:
  q_rad: [pi/6, -pi/6, pi/3, pi/4, -pi/3, pi/4, 0]         # Table 4.2
task:
  period_s: 0.05
  duration_s: 20
  position_only: true
  trajectory:
    type: thesis_4_9
  constraints:
    - name: elbow_plane          # thesis 4.3: b = 4, L_c = 50 mm from F4 towards F5
      link: right_lower_elbow
      offset_m: [0.05, 0, 0]
      rows: [[1, 0, 0, 0, 0, 0]] # eq 4.10; v_d = 0 (scleronomic)
plant:
  type: kinematic
  bandwidth_hz: 10
  substeps: 10
  latency_s: 0.01
  encoder_resolution_rad: 3.835e-4
  angle_noise_rad: 0.001         # 1 mrad of white noise on the measured angles
  position_disturbance_m: 0.005
  seed: 1
methods:
  - name: kc
    type: kc
    kp_per_s: [2.5, 3.0, 3.75]
    k_b: 5
    k_r: 10
  - name: qp
    type: qp
    period_s: 0.012              # the QP's own period (thesis 4.2); k_c = 0.2 / T = 16.7 1/s
  - name: sqp
    type: sqp
    alpha: 0.90
    epsilon_radps: 0.5
  - name: sqp_horizon
    type: sqp
    alpha: 0.90
    epsilon_radps: 0.5
    horizon: 5                   # the feedback's reference moves with v_d over the plan (docs/methods.md)
    smoothing_weight: 0.01
    tolerance: 1.0e-6
