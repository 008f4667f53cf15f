# A remote centre of motion (the minimally invasive surgery of thesis Fig. 1.1) on the 7-DoF Baxter arm: a 250 mm
# tool shaft along z of the hand; the tool tip draws a 20 mm circle and moves 15 mm deeper and back, while the shaft
# keeps passing through a trocar fixed in space, 100 mm behind the tip at the start. The RCM error (distance of
# the trocar from the shaft) is logged per step as rcm_error_m; summary.json gives max_rcm_error_m, rms_rcm_error_m.
# Run it:  holotrack run examples/rcm_trocar.yaml
name: rcm_trocar
description: "A 250 mm tool through a trocar on Baxter: tip circle of 20 mm and 15 mm insertion; KC, QP and SQP."
model:
  urdf: ../models/baxter/baxter_right_arm_thesis.urdf
  base_link: base
  tip_link: right_hand
  tool_offset_m: [0, 0, 0.25]        # the tool tip, 250 mm along z of the hand
start:
  q_rad: [0, -pi/4, 0, pi/2, 0, pi/4, 0]             # elbow bent, wrist straight: far from the joint limits
task:
  period_s: 0.05
  duration_s: 20
  position_only: true
  trajectory:
    type: sinusoids                  # about the start tip position: a 20 mm circle in x-y, 15 mm down and back in z
    offset_mm: [0, -10, -7.5]
    x: [{amplitude_mm: 10, omega_radps: 2*pi/10}]
    y: [{amplitude_mm: 10, omega_radps: 2*pi/10, phase_rad: pi/2}]
    z: [{amplitude_mm: 7.5, omega_radps: 2*pi/20, phase_rad: pi/2}]
  remote_centre:
    name: trocar
    link: right_hand
    shaft_start_m: [0, 0, 0]         # the tool's flange
    shaft_end_m: [0, 0, 0.25]        # the tool tip
    trocar_along_shaft_m: 0.15       # fixed where the shaft is 150 mm from the flange at the start
plant:
  type: kinematic                    # the realistic arm of the thesis studies, without the tip accuracy offset
  bandwidth_hz: 10
  substeps: 10
  latency_s: 0.01
  encoder_resolution_rad: 3.835e-4
  angle_noise_rad: 0
  position_disturbance_m: 0
  seed: 1
methods:
  - name: kc
    type: kc
    kp_per_s: [2.5, 3.0, 3.75]
    k_joint_limits: 0.5
  - name: qp
    type: qp
    k1_per_s: 3.0
  - name: sqp
    type: sqp
    alpha: 0.5
    epsilon_radps: 0.5
  # The receding-horizon SQP takes the remote centre at every stage (docs/methods.md, "Receding-horizon SQP"):
  # - name: sqp_horizon10
  #   type: sqp
  #   alpha: 0.5
  #   epsilon_radps: 0.5
  #   horizon: 10
