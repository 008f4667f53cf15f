# Full pose tracking: the tip follows eq 4.9 in position while its orientation follows a slow sinusoid on roll
# and yaw about the start orientation. Orientation error: the wrapped Z-Y-X RPY difference (eq 2.8) with the
# analytic Jacobian (eq 2.29); docs/methods.md, "Full pose".
name: full_pose
description: "Full pose: eq 4.9 in position, roll and yaw sinusoids of 0.1 and 0.15 rad about the start orientation; KC, QP, SQP."
model:
  urdf: ../models/baxter/baxter_right_arm_thesis.urdf
  base_link: base
  tip_link: thesis_end_effector
start:
  q_rad: [pi/6, -pi/6, pi/3, pi/4, -pi/3, pi/4, 0]   # Table 4.2
task:
  period_s: 0.05
  duration_s: 20
  position_only: false           # 6 task rows: position and RPY
  trajectory:
    type: thesis_4_9
  orientation:
    type: sinusoids              # about the start RPY phi(0)
    roll: [{amplitude_rad: 0.1, omega_radps: 2*pi/20}]
    yaw: [{amplitude_rad: 0.15, omega_radps: 2*pi/10}]
plant:
  type: ideal
methods:
  - name: kc
    type: kc
    kp_per_s: [2.5, 3.0, 3.75, 3, 3, 3]   # K_p: the thesis' position gains, 3 /s on roll, pitch, yaw
  - name: qp
    type: qp
    k1_per_s: 6.0
  - name: sqp
    type: sqp
    alpha: 0.5
    epsilon_radps: 0.5
    # Without it the per-step optimum is bang-bang and joint 3 runs into its upper limit at t = 1.05 s faster
    # than the trust box lets it brake: 6 infeasible steps, 10.6 mm and 0.046 rad of error (docs/methods.md).
    smoothing_weight: 0.1
  # The receding-horizon SQP tracks the full pose at every stage; its braking rows keep every step feasible even
  # without the smoothing weight (docs/methods.md, "Receding-horizon SQP"):
  # - name: sqp_horizon10
  #   type: sqp
  #   alpha: 0.5
  #   epsilon_radps: 0.5
  #   horizon: 10
